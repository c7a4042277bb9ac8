"""What nav-chat reads as an OpenStreetMap file, checked without importing the reader (osmium).

>>> ".osm.pbf" in OSM_SUFFIXES
True
"""

from __future__ import annotations

import os
from pathlib import Path

from navchat.errors import MapError

__all__ = ["OSM_SUFFIXES", "check_osm_path"]

OSM_SUFFIXES: tuple[str, ...] = (".osm.pbf", ".pbf", ".osm", ".osm.bz2", ".osm.gz", ".xml")


def check_osm_path(path: str | os.PathLike[str]) -> Path:
    """Return ``path`` as a Path if it names a readable, non-empty OSM file.

    Raises
    ------
    MapError
        When the file is missing, empty or has no OSM suffix.
    """
    p = Path(path)
    if not p.is_file():
        msg = f"OSM file not found: {p} (give a .osm, .osm.pbf or .osm.bz2 path or a map name)"
        raise MapError(msg)
    if not p.name.lower().endswith(OSM_SUFFIXES):
        msg = f"not an OSM file name: {p.name} (expected .osm, .osm.pbf or .osm.bz2)"
        raise MapError(msg)
    if p.stat().st_size == 0:
        msg = f"OSM file is empty: {p}"
        raise MapError(msg)
    return p
