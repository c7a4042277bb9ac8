"""A small hand-made map of namesake towns in two states, with hospitals (shared by tests).

Scituate, RI (near the start) and Scituate, MA (far), as the Providence twin
has them; Lincoln in both states with their populations; two hospitals
(``amenity=hospital``) and an animal hospital that is a veterinary clinic.
"""

from __future__ import annotations

import numpy as np
import shapely

from navchat.maps.build import build_map
from navchat.maps.hmap import HierarchicalMap, MapFeature

START = (41.82, -71.40)
# (name, state, lon0, lat0, lon1, lat1)
_TOWNS = [
    ("Foster", "RI", -71.52, 41.78, -71.46, 41.86),
    ("Scituate", "RI", -71.64, 41.78, -71.52, 41.86),
    ("Cranston", "RI", -71.46, 41.76, -71.34, 41.88),
    ("Scituate", "MA", -70.86, 42.16, -70.72, 42.24),
    ("Hull", "MA", -70.99, 42.16, -70.86, 42.24),
    ("Lincoln", "RI", -71.46, 41.88, -71.38, 41.94),
    ("Lincoln", "MA", -71.34, 42.40, -71.28, 42.45),
]
# Real populations (2020 census, rounded): a farther namesake that is larger makes a person ask.
_POPULATION = {("Scituate", "RI"): 10_300, ("Scituate", "MA"): 19_100,
               ("Lincoln", "RI"): 22_500, ("Lincoln", "MA"): 7_000}  # fmt: skip


def twostates_map() -> HierarchicalMap:
    """The map (built in memory; a second of work)."""
    rng = np.random.default_rng(0)
    feats = []
    for k, (name, state, x0, y0, x1, y1) in enumerate(_TOWNS):
        poly = shapely.box(x0, y0, x1, y1)
        tags = {"boundary": "administrative", "admin_level": "8", "is_in:state": state}
        if (name, state) in _POPULATION:
            tags["population"] = str(_POPULATION[name, state])
        c = poly.centroid
        feats.append(MapFeature("city", "relation", 9000 + k, name, tags, poly, c.y, c.x))
        for i in range(12):
            lon, lat = rng.uniform(x0, x1), rng.uniform(y0, y1)
            feats.append(
                MapFeature(
                    "landmark",
                    "node",
                    1000 + 20 * k + i,
                    f"{name} Spot {i}",
                    {"amenity": "bench"},
                    shapely.Point(lon, lat),
                    lat,
                    lon,
                )
            )
    places = [
        ("Kent Hospital", {"amenity": "hospital", "healthcare": "hospital"}, -71.40, 41.80),
        ("Hull Hospital", {"amenity": "hospital", "healthcare": "hospital"}, -70.90, 42.20),
        ("Foster Animal Hospital", {"amenity": "veterinary"}, -71.49, 41.82),
    ]
    for j, (name, tags, lon, lat) in enumerate(places):
        feats.append(
            MapFeature("landmark", "node", 5000 + j, name, tags, shapely.Point(lon, lat), lat, lon)
        )
    return build_map(feats, center=START, source={"path": "two states"})
