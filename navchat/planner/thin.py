"""Waypoint thinning ("string pulling") of a checked-to-be route: the shortest one.

A graph path lists every landmark it passes; a drone needs only the corners.
A straight segment from waypoint ``i`` to a later waypoint ``j`` may replace
the sub-path between them when it reads the *same collapsed sequence of
letters* (proposition sets) as that sub-path; the flight's trace, and so
whether it satisfies the formula, is then unchanged. Among all chains of
such segments from the start to the last waypoint, thinning returns the
shortest (dynamic programming over the waypoints in order, fewest waypoints
among equally short chains): never longer than the graph path, nor than any
other choice of shortcuts over its waypoints, such as the greedy one.
Letters are read on the planner's regions, so avoided places dilated by the
clearance stay avoided with it.

Every candidate segment is labelled by the compiled reader of
:mod:`navchat.planner.seglabels`, and only when it would shorten the best
chain found so far for its end. The planner still hands the thinned route to
the independent checker; see :func:`navchat.planner.core.finish`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from navchat.planner.kernels.segments import shortest_shortcuts
from navchat.planner.labels import Region, point_mask, segment_sequences
from navchat.planner.seglabels import letter_arrays, pack

__all__ = ["collapse", "from_start", "route_sequence", "thin_route"]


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
    """Indices of the waypoints of the shortest route with the same trace.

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
    plat, plon, node = from_start(regions, start, lat, lon)
    packed = pack(regions)
    out, count = letter_arrays(packed, plat[:-1], plon[:-1], plat[1:], plon[1:], node[:-1],
                               node[1:])  # fmt: skip
    route, first, last = _positions(out, count)
    pred = shortest_shortcuts(plon, plat, node, route, first, last, *packed.arrays())
    keep = []
    k = n
    while k > 0:
        keep.append(k - 1)
        k = int(pred[k])
    return keep[::-1]


def from_start(
    regions: Sequence[Sequence[Region]],
    start: tuple[float, float],
    lat: NDArray[np.float64],
    lon: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64]]:
    """The flight's points, the start first, and each point's letter."""
    plat = np.concatenate([[start[0]], np.asarray(lat, np.float64)])
    plon = np.concatenate([[start[1]], np.asarray(lon, np.float64)])
    return plat, plon, point_mask(regions, plat, plon).astype(np.int64)


def _positions(
    out: NDArray[np.int64], count: NDArray[np.int64]
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]:
    """The route's collapsed letters, and where each segment's first and last letter fall in it.

    ``out[k, :count[k]]`` are segment ``k``'s letters (:func:`letter_arrays`).
    """
    flat = out[np.arange(out.shape[1]) < count[:, None]]  # segment after segment
    change = np.empty(flat.shape[0], bool)
    change[:1] = True
    np.not_equal(flat[1:], flat[:-1], out=change[1:])
    at = np.cumsum(change) - 1  # each letter's place in the collapsed route
    ends = np.cumsum(count)
    return flat[change].astype(np.int64), at[ends - count], at[ends - 1]
