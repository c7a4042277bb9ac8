"""Great-circle metres between points given in radians, for kernels and for Python alike."""

from __future__ import annotations

import numpy as np

from navchat.planner.kernels.compiled import kernel

__all__ = ["EARTH_RADIUS_M", "arc_of_chord_m", "distance_m"]

# The mean radius (IUGG), as navchat.maps.hmap's: a test holds them equal. Kept here because
# kernels import only numpy and each other (they compile without the rest of nav-chat).
EARTH_RADIUS_M = 6_371_008.8


@kernel("f8(f8, f8, f8, f8)", inline=True)
def distance_m(lat1: float, lon1: float, lat2: float, lon2: float) -> float:
    """Metres between two points given in radians (scalar)."""
    a = np.sin((lat2 - lat1) / 2) ** 2
    a += np.cos(lat1) * np.cos(lat2) * np.sin((lon2 - lon1) / 2) ** 2
    return float(2 * EARTH_RADIUS_M * np.arcsin(np.sqrt(min(max(a, 0.0), 1.0))))


@kernel(inline=True)
def arc_of_chord_m(c2: float) -> float:
    """Great-circle metres of a squared chord between unit vectors: 2R asin(chord / 2).

    With the unit vectors made once, a distance costs one square root and one
    arcsine, where :func:`distance_m` takes four more sines and cosines.
    """
    return float(2 * EARTH_RADIUS_M * np.arcsin(min(np.sqrt(c2) / 2, 1.0)))
