"""Nearest landmarks without a Ball Tree: a window over the longitude-sorted points.

Planning asks for the few landmarks nearest to a point (start candidates,
corner candidates). :meth:`navchat.maps.hmap.Level.nearest` answers from a
scikit-learn Ball Tree, which a fresh process must first import and build
over every landmark (about a second on the 80 km twin); this module answers
exactly from the points inside a growing lon/lat window, using the
longitude order that labelling already caches.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from navchat.maps.derived import KeptValues
from navchat.maps.hmap import EARTH_RADIUS_M, Level, haversine_m
from navchat.planner.labels import lon_order

__all__ = ["nearest", "nearest_many", "nearest_to_location", "smallest"]

_DEG_M = np.pi / 180.0 * EARTH_RADIUS_M


def nearest(
    level: Level, lat: float, lon: float, k: int
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """The ``k`` locations of ``level`` nearest to a point and their distances (m), nearest first.

    Exact: the window grows until the ``k``-th distance is within the circle
    the window holds.
    """
    n = len(level)
    k = min(k, n)
    if k == 0:
        return np.zeros(0, np.int64), np.zeros(0)
    order, lon_sorted = lon_order(level)
    half = 0.01  # degrees of latitude
    c = max(float(np.cos(np.radians(lat))), 1e-6)
    while True:
        lo = np.searchsorted(lon_sorted, lon - half / c)
        hi = np.searchsorted(lon_sorted, lon + half / c, "right")
        strip = order[lo:hi]
        sel = strip[np.abs(level.lat[strip] - lat) <= half]
        if sel.size >= k or hi - lo >= n:
            d = np.asarray(haversine_m(lat, lon, level.lat[sel], level.lon[sel]), dtype=float)
            part = np.argsort(d, kind="stable")[:k]
            # points outside the window are at least this far (the inscribed circle)
            if d[part[-1]] <= half * _DEG_M * 0.999 or hi - lo >= n:
                return sel[part].astype(np.int64), d[part]
        half *= 2


_HUDDLE_DEG = 0.01  # points closer together than this share one window (nearest_many)


def nearest_many(
    level: Level, lat: NDArray[np.float64], lon: NDArray[np.float64], k: int
) -> list[NDArray[np.int64]]:
    """:func:`nearest` of each point (indices only), points huddled together read from one window.

    The corners of a small place (a school's outline) lie within metres of
    each other: their windows are nearly the same, so one window round them
    all is read once, and each point ranks its points by the same rule as
    :func:`nearest`. A point whose ``k``-th is not within the window's
    margin, and points spread wider than ``_HUDDLE_DEG``, ask :func:`nearest`.
    """
    lat, lon = np.asarray(lat, float), np.asarray(lon, float)
    if lat.size == 0:
        return []
    spread = max(float(np.ptp(lat)), float(np.ptp(lon)))
    k = min(k, len(level))
    if spread > _HUDDLE_DEG or k == 0 or lat.size == 1:
        return [nearest(level, float(a), float(b), k)[0] for a, b in zip(lat, lon, strict=True)]
    order, lon_sorted = lon_order(level)
    half = 0.01  # degrees of latitude, as nearest's first window
    c = max(float(np.cos(np.radians(np.abs(lat).max()))), 1e-6)
    lo = np.searchsorted(lon_sorted, lon.min() - half / c)
    hi = np.searchsorted(lon_sorted, lon.max() + half / c, "right")
    strip = order[lo:hi]
    sel = strip[(level.lat[strip] >= lat.min() - half) & (level.lat[strip] <= lat.max() + half)]
    if sel.size < k:
        return [nearest(level, float(a), float(b), k)[0] for a, b in zip(lat, lon, strict=True)]
    d = np.asarray(haversine_m(lat[:, None], lon[:, None], level.lat[sel][None, :],
                               level.lon[sel][None, :]), dtype=float)  # fmt: skip
    part = np.argsort(d, axis=1, kind="stable")[:, :k]
    kth = np.take_along_axis(d, part[:, -1:], axis=1)[:, 0]
    out = []
    for i, (a, b) in enumerate(zip(lat, lon, strict=True)):
        # every point outside the window is farther than ``half`` from each of these
        if kth[i] <= half * _DEG_M * 0.999:
            out.append(sel[part[i]].astype(np.int64))
        else:
            out.append(nearest(level, float(a), float(b), k)[0])
    return out


_KEPT = 1 << 16  # (location, k) pairs whose neighbours are kept at most (96 of them: 50 MB)


def nearest_to_location(level: Level, index: int, k: int) -> NDArray[np.int64]:
    """:func:`nearest` of location ``index`` itself: its ``k`` nearest locations (itself first,
    or a location at the same point), kept on the level.

    A map's neighbourhoods never change, and routes bend at the same landmarks
    again and again (every plan to a place turns round its outline).
    """
    kept: KeptValues[tuple[int, int], NDArray[np.int64]]
    kept = level.derived.get("planner.nearest", lambda: KeptValues(_KEPT))

    def make() -> NDArray[np.int64]:
        hit = nearest(level, float(level.lat[index]), float(level.lon[index]), k)[0]
        hit.flags.writeable = False  # shared by every later ask
        return hit

    return kept.get((int(index), int(k)), make)


def smallest(d: NDArray[np.float64], k: int) -> NDArray[np.int64]:
    """Indices of the ``k`` smallest of ``d``, smallest first, ties by index.

    ``np.argsort(d, kind="stable")[:k]`` without sorting all of ``d``.

    >>> smallest(np.array([3.0, 1.0, 2.0, 1.0]), 3).tolist()
    [1, 3, 2]
    """
    part = np.flatnonzero(d <= np.partition(d, k - 1)[k - 1]) if d.size > k else np.arange(d.size)
    return part[np.lexsort((part, d[part]))][:k]
