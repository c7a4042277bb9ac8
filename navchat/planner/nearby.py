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

__all__ = ["nearest", "nearest_to_location", "smallest"]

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
