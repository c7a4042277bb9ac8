"""Great-circle distances on radians, and point clusters, for the planner's searches.

:func:`navchat.maps.hmap.haversine_m` takes degrees and serves everything
else; the searches keep coordinates in radians. The scalar form, which the
compiled kernels inline, is :func:`navchat.planner.kernels.greatcircle.distance_m`.

>>> lat, lon = np.radians([41.0, 42.0]), np.radians([-71.0, -71.0])
>>> round(float(spread_m(lat[0], lon[0], lat[1:], lon[1:])[0]))
111195
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from navchat.maps.hmap import EARTH_RADIUS_M

__all__ = ["cluster_points", "spread_m", "unit_m"]


def spread_m(
    lat: float | NDArray[np.float64],
    lon: float | NDArray[np.float64],
    lats: NDArray[np.float64],
    lons: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Metres from one point to many (or pairwise from as many points), in radians (numpy)."""
    a = np.sin((lats - lat) / 2) ** 2 + np.cos(lat) * np.cos(lats) * np.sin((lons - lon) / 2) ** 2
    return np.asarray(2 * EARTH_RADIUS_M * np.arcsin(np.sqrt(np.clip(a, 0.0, 1.0))))


def unit_m(lat: NDArray[np.float64], lon: NDArray[np.float64]) -> NDArray[np.float64]:
    """Points (radians) on the sphere of the Earth's radius, as (n, 3) metres."""
    c = np.cos(lat)
    return np.ascontiguousarray(
        np.stack([c * np.cos(lon), c * np.sin(lon), np.sin(lat)], axis=1) * EARTH_RADIUS_M
    )


def cluster_points(
    lat: NDArray[np.float64], lon: NDArray[np.float64]
) -> tuple[list[float], list[float], list[float]]:
    """Grid clusters (fewer than 96) of points in radians: centres and radii (m) holding them."""
    cell = np.radians(0.02)
    while True:
        # cells numbered row by row (latitude, then longitude): the order of the cells'
        # (row, column) pairs, as a sort of the pairs would give, at a 1-D sort's cost
        row, col = np.floor(lat / cell), np.floor(lon / cell)
        col -= col.min()
        key = (row - row.min()) * (col.max() + 1) + col
        _, inv = np.unique(key, return_inverse=True)
        inv = inv.ravel()
        if inv.max() < 96:
            break
        cell *= 2
    n = int(inv.max()) + 1
    count = np.bincount(inv, minlength=n)
    clat = np.bincount(inv, lat, n) / count
    clon = np.bincount(inv, lon, n) / count
    d = spread_m(clat[inv], clon[inv], lat, lon)
    r = np.zeros(n)
    np.maximum.at(r, inv, d)
    out_lat, out_lon = clat.tolist(), clon.tolist()
    out_rad = (r * (1 + 1e-9) + 1e-6).tolist()
    return out_lat, out_lon, out_rad
