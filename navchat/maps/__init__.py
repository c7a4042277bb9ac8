"""Hierarchical maps built from real OpenStreetMap files (paper section III-B)."""

from navchat.maps.hmap import (
    LEVEL_NAMES,
    Feature,
    HierarchicalMap,
    Level,
    MapFeature,
    haversine_m,
)

FORMAT_VERSION = 1

__all__ = [
    "FORMAT_VERSION",
    "LEVEL_NAMES",
    "Feature",
    "HierarchicalMap",
    "Level",
    "MapFeature",
    "haversine_m",
]
