"""Where the robot is, said the way a person says it: "Boston (Mann's Famous Wieners)".

A waypoint is a landmark, often a shop or a street: alone its name tells an
operator little. The town it lies in (the city level's area containing it,
else the nearest town) comes first, the landmark after it in brackets.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import shapely

from navchat.maps.hmap import EARTH_RADIUS_M, HierarchicalMap
from navchat.planner.areas import feature_geometry

__all__ = ["holding_feature", "place_name"]


def place_name(hmap: HierarchicalMap, lat: float, lon: float, landmark: str = "") -> str:
    """``"Town (landmark)"`` for a point; ``"near Town (...)"`` outside every town.

    Examples
    --------
    >>> from navchat.maps.store import open_map
    >>> li = open_map("liechtenstein", progress=False)
    >>> place_name(li, 47.1415, 9.5215, "Rathaus")
    'Vaduz (Rathaus)'
    """
    cities = hmap.level("city")
    town, near = "", False
    if len(cities):
        hits = cities.geometry_tree.query(shapely.Point(lon, lat), predicate="intersects")
        if hits.size:
            town = cities.names[int(np.min(hits))]
        else:
            idx, _ = cities.nearest(lat, lon, k=1)
            town, near = cities.names[int(np.asarray(idx).ravel()[0])], True
    landmark = landmark.strip()
    if not town:
        return landmark or f"{lat:.5f}, {lon:.5f}"
    head = f"near {town}" if near else town
    if not landmark or landmark.lower() == town.lower():
        return head
    return f"{head} ({landmark})"


def holding_feature(
    hmap: HierarchicalMap, prop: Mapping[str, Any], lat: float, lon: float, accept_m: float
) -> str | None:
    """The name of the feature of ``prop`` that holds at a point (inside it, or within
    ``accept_m`` of a feature without an area), or None.

    An ambiguous proposition ("the state forest", five of them) is true in
    any of its features; the milestone names the one the robot is in.
    """
    point = shapely.Point(lon, lat)
    for feat in prop.get("features", []):
        if not isinstance(feat, Mapping):
            continue
        geom = feature_geometry(hmap, feat)
        if geom is not None and shapely.get_dimensions(geom) == 2:
            if geom.covers(point):
                return str(feat.get("name"))
            continue
        dlat = np.radians(lat - float(feat["lat"]))
        dlon = np.radians(lon - float(feat["lon"])) * np.cos(np.radians(lat))
        if EARTH_RADIUS_M * float(np.hypot(dlat, dlon)) <= accept_m:
            return str(feat.get("name"))
    return None
