"""Great-circle distance on radians, for the planner's search kernels.

:func:`navchat.maps.hmap.haversine_m` takes degrees and serves everything
else; the A* kernels keep coordinates in radians and need a scalar form that
numba can inline, so both forms live here once.

>>> lat, lon = np.radians([41.0, 42.0]), np.radians([-71.0, -71.0])
>>> round(float(spread_m(lat[0], lon[0], lat[1:], lon[1:])[0]))
111195
>>> round(distance_m(lat[0], lon[0], lat[1], lon[1]))
111195
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.typing import NDArray

from navchat.maps.hmap import EARTH_RADIUS_M

__all__ = ["distance_m", "spread_m"]


@numba.njit(cache=True, inline="always")
def distance_m(lat1: float, lon1: float, lat2: float, lon2: float) -> float:
    """Metres between two points given in radians (scalar; callable from numba code)."""
    a = np.sin((lat2 - lat1) / 2) ** 2
    a += np.cos(lat1) * np.cos(lat2) * np.sin((lon2 - lon1) / 2) ** 2
    return float(2 * EARTH_RADIUS_M * np.arcsin(np.sqrt(min(max(a, 0.0), 1.0))))


def spread_m(
    lat: float, lon: float, lats: NDArray[np.float64], lons: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Metres from one point to many, all in radians (numpy)."""
    a = np.sin((lats - lat) / 2) ** 2 + np.cos(lat) * np.cos(lats) * np.sin((lons - lon) / 2) ** 2
    return np.asarray(2 * EARTH_RADIUS_M * np.arcsin(np.sqrt(np.clip(a, 0.0, 1.0))))
