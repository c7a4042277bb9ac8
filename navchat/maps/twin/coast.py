"""A rough sea polygon of southern New England, so twin towns stop at the coast.

Hand-traced from public maps at about 1-2 km accuracy (CC0): Long Island and
Block Island Sounds, Narragansett Bay with the Providence River, Mount Hope
Bay and the Sakonnet River, Buzzards Bay, Vineyard and Nantucket Sounds,
Cape Cod Bay, Massachusetts Bay and Boston Harbor. Islands with towns
(Aquidneck is part of the mainland trace; Conanicut, Prudence, Block Island,
Martha's Vineyard and the Elizabeth Islands) are cut back out. This is what
makes the twin's town pattern look like the region rather than a disc.
"""

from __future__ import annotations

import numpy as np
import shapely

from navchat.maps.geo import LocalProjection

__all__ = ["sea_polygon"]

# (lon, lat) along the coast, sea on the right, starting west of New London.
_COAST = (
    (-72.40, 41.27), (-72.20, 41.30), (-72.10, 41.32), (-72.03, 41.31), (-71.97, 41.33),
    (-71.91, 41.32), (-71.86, 41.30), (-71.78, 41.32), (-71.70, 41.34), (-71.62, 41.355),
    (-71.53, 41.37), (-71.49, 41.36), (-71.46, 41.40), (-71.44, 41.44), (-71.43, 41.50),
    (-71.43, 41.56), (-71.42, 41.60), (-71.41, 41.64), (-71.40, 41.67), (-71.39, 41.70),
    (-71.38, 41.73), (-71.385, 41.77), (-71.395, 41.80), (-71.400, 41.812), (-71.388, 41.812),
    (-71.375, 41.79), (-71.36, 41.76), (-71.33, 41.73), (-71.30, 41.70), (-71.29, 41.66),
    (-71.27, 41.63), (-71.29, 41.60), (-71.31, 41.55), (-71.33, 41.50), (-71.32, 41.465),
    (-71.27, 41.47), (-71.24, 41.48), (-71.235, 41.52), (-71.23, 41.58), (-71.235, 41.63),
    (-71.24, 41.65), (-71.25, 41.68), (-71.23, 41.72), (-71.19, 41.72), (-71.165, 41.70),
    (-71.19, 41.66), (-71.212, 41.64), (-71.215, 41.62), (-71.205, 41.58), (-71.19, 41.52),
    (-71.19, 41.47),
    (-71.12, 41.49), (-71.05, 41.50), (-70.98, 41.51), (-70.94, 41.54), (-70.92, 41.59),
    (-70.91, 41.63), (-70.89, 41.62), (-70.83, 41.63), (-70.79, 41.66), (-70.75, 41.69),
    (-70.71, 41.74), (-70.63, 41.74), (-70.63, 41.70), (-70.66, 41.63), (-70.67, 41.56),
    (-70.67, 41.525), (-70.60, 41.545), (-70.50, 41.56), (-70.40, 41.60), (-70.30, 41.63),
    (-70.10, 41.65), (-69.95, 41.67), (-69.94, 41.76), (-70.10, 41.76), (-70.30, 41.72),
    (-70.45, 41.76), (-70.52, 41.77), (-70.57, 41.78), (-70.53, 41.84), (-70.56, 41.92),
    (-70.64, 41.96), (-70.66, 42.00), (-70.64, 42.05), (-70.65, 42.10), (-70.70, 42.18),
    (-70.78, 42.25),
    (-70.87, 42.27), (-70.93, 42.27), (-70.98, 42.27), (-71.02, 42.30), (-71.04, 42.34),
    (-71.05, 42.355), (-71.04, 42.37), (-71.00, 42.36), (-70.97, 42.38), (-70.98, 42.41),
    (-70.93, 42.43), (-70.93, 42.46), (-70.89, 42.47), (-70.84, 42.50), (-70.80, 42.56),
    (-69.50, 42.60), (-69.50, 40.80), (-72.40, 40.80),
)  # fmt: skip
_ISLANDS = (
    # Conanicut (Jamestown)
    ((-71.41, 41.45), (-71.37, 41.45), (-71.36, 41.50), (-71.37, 41.58), (-71.39, 41.58),
     (-71.40, 41.50)),
    # Prudence
    ((-71.34, 41.58), (-71.31, 41.58), (-71.31, 41.65), (-71.33, 41.65)),
    # Block Island (New Shoreham)
    ((-71.62, 41.14), (-71.54, 41.14), (-71.54, 41.23), (-71.60, 41.23)),
    # Martha's Vineyard
    ((-70.85, 41.33), (-70.72, 41.325), (-70.60, 41.34), (-70.45, 41.35), (-70.45, 41.42),
     (-70.60, 41.48), (-70.70, 41.45), (-70.80, 41.40)),
    # Hull and Nahant peninsulas
    ((-70.93, 42.265), (-70.87, 42.265), (-70.87, 42.31), (-70.92, 42.31)),
    ((-70.95, 42.415), (-70.90, 42.415), (-70.90, 42.44), (-70.95, 42.44)),
    # Elizabeth Islands (Gosnold)
    ((-70.68, 41.53), (-70.95, 41.43), (-70.95, 41.41), (-70.68, 41.51)),
)  # fmt: skip


def sea_polygon(proj: LocalProjection, keep: np.ndarray, keep_radius_m: float) -> shapely.Geometry:
    """The sea in ``proj``'s metres, minus discs of ``keep_radius_m`` around ``keep`` points.

    The discs guarantee that no real place centre (``keep``, an ``(n, 2)`` array
    of metres) ends up at sea where the hand trace is coarser than the place.
    """

    def metric(ring: tuple[tuple[float, float], ...]) -> shapely.Polygon:
        lonlat = np.asarray(ring)
        x, y = proj.forward(lonlat[:, 0], lonlat[:, 1])
        return shapely.Polygon(np.column_stack([x, y]))

    sea = shapely.make_valid(metric(_COAST))
    land = [metric(r) for r in _ISLANDS]
    land.extend(shapely.buffer(shapely.points(keep), keep_radius_m, quad_segs=8))
    return shapely.difference(sea, shapely.union_all(land))
