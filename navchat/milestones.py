"""Where the robot is, said the way a person says it: "Boston (Mann's Famous Wieners)".

A waypoint is a landmark, often a shop or a street: alone its name tells an
operator little. The town it lies in (the city level's area containing it,
else the nearest town) comes first, the landmark after it in brackets.
"""

from __future__ import annotations

import numpy as np
import shapely

from navchat.maps.hmap import HierarchicalMap

__all__ = ["place_name"]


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
