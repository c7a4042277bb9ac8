"""Water areas of a map: lakes, ponds, bays, the sea, drawn under plans.

Water is read from the OSM file's own tags, named or not (an unnamed bay is
still water an operator must see), and kept beside the three levels as one
WKB geometry collection in the bundle (``water.wkb``). It takes no part in
planning or grounding: a named lake is also a landmark, as before.

Examples
--------
>>> is_water({"natural": "bay"}), is_water({"natural": "wood"}), is_water({"water": "pond"})
(True, False, True)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import shapely

__all__ = ["WATER_FILE", "clip_water", "is_water", "water_from_wkb", "water_to_wkb"]

WATER_FILE = "water.wkb"
_WATER_TAGS = {
    "natural": {"water", "bay", "strait", "sea"},
    "waterway": {"riverbank", "dock"},
    "landuse": {"reservoir", "basin"},
    "place": {"sea", "ocean"},
}
# Water is only drawn: a 5 m tolerance is invisible at a plan's scale and keeps bundles small.
_SIMPLIFY_DEG = 5e-5


def is_water(tags: Mapping[str, str]) -> bool:
    """Whether an element's tags describe a water area."""
    return "water" in tags or any(tags.get(k) in v for k, v in _WATER_TAGS.items())


def clip_water(geoms: Sequence[Any], bbox: tuple[float, float, float, float]) -> list[Any]:
    """Valid, lightly simplified water polygons inside ``bbox`` (minlon, minlat, maxlon, maxlat)."""
    box = shapely.box(*bbox)
    out: list[Any] = []
    for g in geoms:
        if g is None or shapely.get_dimensions(g) != 2:
            continue
        g = g if g.is_valid else shapely.make_valid(g)
        g = shapely.simplify(shapely.intersection(g, box), _SIMPLIFY_DEG, preserve_topology=True)
        out.extend(p for p in shapely.get_parts(g) if p.geom_type == "Polygon" and not p.is_empty)
    return out


def water_to_wkb(geoms: Sequence[Any]) -> bytes:
    """The water polygons as one WKB geometry collection."""
    return bytes(shapely.to_wkb(shapely.GeometryCollection(list(geoms))))


def water_from_wkb(data: bytes) -> tuple[Any, ...]:
    """The polygons of :func:`water_to_wkb`'s bytes."""
    return tuple(shapely.get_parts(shapely.from_wkb(data)))
