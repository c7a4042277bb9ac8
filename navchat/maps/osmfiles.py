"""The file names nav-chat reads as OpenStreetMap data (kept apart from the reader's imports).

>>> ".osm.pbf" in OSM_SUFFIXES
True
"""

from __future__ import annotations

__all__ = ["OSM_SUFFIXES"]

OSM_SUFFIXES: tuple[str, ...] = (".osm.pbf", ".pbf", ".osm", ".osm.bz2", ".osm.gz", ".xml")
