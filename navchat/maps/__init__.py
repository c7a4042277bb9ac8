"""Hierarchical maps built from real OpenStreetMap files (paper section III-B).

The data model lives in :mod:`navchat.maps.hmap`; :func:`open_map` resolves
``--map`` specs (bundle, OSM file, built-in or twin name), :func:`read_osm`
and :func:`build_map` make a map from an OSM file, and :func:`save_bundle` /
:func:`load_bundle` store it. The heavier entry points are imported lazily so
that ``import navchat.maps`` stays cheap for code that only needs the types.
"""

from __future__ import annotations

from typing import Any

from navchat.maps.hmap import (
    LEVEL_NAMES,
    Feature,
    HierarchicalMap,
    Level,
    MapFeature,
    haversine_m,
)

FORMAT_VERSION = 2

__all__ = [
    "FORMAT_VERSION",
    "LEVEL_NAMES",
    "Feature",
    "HierarchicalMap",
    "Level",
    "MapFeature",
    "build_bundle",
    "build_map",
    "haversine_m",
    "load_bundle",
    "open_map",
    "read_osm",
    "save_bundle",
]

_LAZY = {
    "build_map": "navchat.maps.build",
    "read_osm": "navchat.maps.osm",
    "load_bundle": "navchat.maps.bundle",
    "save_bundle": "navchat.maps.bundle",
    "open_map": "navchat.maps.store",
    "build_bundle": "navchat.maps.store",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    msg = f"module 'navchat.maps' has no attribute {name!r}"
    raise AttributeError(msg)
