"""Waypoint thinning ("string pulling") of a checked-to-be route.

A graph path lists every landmark it passes; a drone needs only the corners.
From an anchor waypoint, a run of following waypoints is replaced by one
straight segment when that segment reads the *same collapsed sequence of
letters* (proposition sets) as the sub-path it replaces, computed with the
crossing-aware :func:`~navchat.planner.labels.segment_sequences`. The flight's
trace, and so whether it satisfies the formula, is then unchanged, while the
route can only get shorter (the great-circle distance is a metric).

Every waypoint whose letter differs from the previous one (entering the goal,
entering ``b``) is kept, so the explanation still names it; thinning happens
only between two such waypoints. The farthest acceptable segment end is found
by galloping (ends 1, 2, 4, 8, ... waypoints ahead, tested in one vectorised
call) and then a binary search between the last success and the first
failure: a few calls of ``segment_sequences`` per kept waypoint.

The planner still hands the thinned route to the independent checker; see
:func:`navchat.planner.core.finish`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from navchat.planner.labels import Region, point_mask, segment_sequences

__all__ = ["collapse", "route_sequence", "thin_route"]


def collapse(seq: Sequence[int]) -> list[int]:
    """Drop consecutive repeats: ``[0, 0, 1, 1, 0]`` → ``[0, 1, 0]``."""
    return [int(m) for i, m in enumerate(seq) if i == 0 or m != seq[i - 1]]


def route_sequence(
    regions: Sequence[Sequence[Region]], lat: NDArray[np.float64], lon: NDArray[np.float64]
) -> list[int]:
    """The collapsed letter sequence of the polyline through ``(lat, lon)``."""
    if len(lat) < 2:
        return [int(m) for m in point_mask(regions, lat, lon)]
    seqs = segment_sequences(regions, lat[:-1], lon[:-1], lat[1:], lon[1:])
    return collapse([m for s in seqs for m in s])


def thin_route(
    regions: Sequence[Sequence[Region]],
    start: tuple[float, float],
    lat: NDArray[np.float64],
    lon: NDArray[np.float64],
) -> list[int]:
    """Indices of the waypoints to keep so that the trace stays the same.

    Parameters
    ----------
    regions : sequence of sequence of Region
        ``regions[i]`` makes bit ``i`` of a letter true.
    start : (lat, lon)
        Where the flight begins (always kept, not a waypoint).
    lat, lon : ndarray
        The waypoints after the start.

    Returns
    -------
    list of int
        Increasing indices into ``lat``/``lon``; the last waypoint is always kept.
    """
    n = len(lat)
    if n <= 1:
        return list(range(n))
    plat = np.concatenate([[start[0]], np.asarray(lat, float)])
    plon = np.concatenate([[start[1]], np.asarray(lon, float)])
    node = point_mask(regions, plat, plon)
    # the letters along each original segment, ends included
    seg = segment_sequences(regions, plat[:-1], plon[:-1], plat[1:], plon[1:])
    # a point index k (0 = start) must stay when its letter differs from its predecessor's
    must = [k for k in range(1, n + 1) if node[k] != node[k - 1]]
    if not must or must[-1] != n:
        must.append(n)
    keep: list[int] = []
    i = 0
    for stop in must:
        while i < stop:
            j = _farthest(regions, plat, plon, seg, i, stop)
            keep.append(j)
            i = j
    return [k - 1 for k in keep]


def _farthest(
    regions: Sequence[Sequence[Region]],
    plat: NDArray[np.float64],
    plon: NDArray[np.float64],
    seg: list[list[int]],
    i: int,
    stop: int,
) -> int:
    """The farthest ``j`` in ``(i, stop]`` reachable from ``i`` by one equivalent segment."""
    if stop == i + 1:
        return stop

    def same(js: Sequence[int]) -> list[bool]:
        arr = np.asarray(js, dtype=np.int64)
        got = segment_sequences(
            regions, np.full(len(arr), plat[i]), np.full(len(arr), plon[i]), plat[arr], plon[arr]
        )
        out = []
        for j, s in zip(js, got, strict=True):
            want = collapse([m for k in range(i, j) for m in seg[k]])
            out.append(collapse(s) == want)
        return out

    # gallop: 2, 4, 8, ... ahead (1 ahead is the original segment, always fine)
    probes = []
    step = 2
    while i + step < stop:
        probes.append(i + step)
        step *= 2
    probes.append(stop)
    ok = same(probes)
    good = i + 1
    bad = None
    for j, fine in zip(probes, ok, strict=True):
        if not fine:
            bad = j
            break
        good = j
    if bad is None:
        return good
    # binary search between the last success and the first failure
    lo, hi = good, bad
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if same([mid])[0]:
            lo = mid
        else:
            hi = mid
    return lo
