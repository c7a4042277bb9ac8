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

from navchat.maps.hmap import EARTH_RADIUS_M, Level, haversine_m
from navchat.planner.labels import lon_order

__all__ = ["nearest"]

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
