"""Plain-English descriptions of map features, read off their OSM tags.

A referring expression names a place ("Boston", "Douglas State Forest") or a
kind of place ("the state forest", "a school"). The name is in the ``name``
tag; the kind is spread over tags such as ``amenity=school`` or
``boundary=protected_area``. :func:`feature_kind` turns the tags into a short
kind phrase that the resolver can match a kind-of-place expression against.

Examples
--------
>>> feature_kind({"amenity": "place_of_worship", "religion": "christian"}, "landmark")
'church'
>>> feature_kind({"boundary": "protected_area", "leisure": "nature_reserve"}, "landmark")
'nature reserve'
>>> feature_kind({"leisure": "nature_reserve", "name": "Douglas State Forest"}, "landmark")
'state forest'
>>> feature_kind({"highway": "footway", "name": "Forest Trail"}, "landmark")
'path'
>>> feature_kind({}, "city")
'city'
>>> normalize_name("  The   North  Smithfield ")
'north smithfield'
"""

from __future__ import annotations

from collections.abc import Mapping

from navchat.maps.normalize import normalize_name

__all__ = ["COMMON_KINDS", "feature_kind", "normalize_name"]

# Keys in the order that best says what a thing is; the first present wins.
_KIND_KEYS = (
    "leisure",
    "amenity",
    "shop",
    "tourism",
    "historic",
    "natural",
    "waterway",
    "railway",
    "aeroway",
    "public_transport",
    "office",
    "man_made",
    "landuse",
    "boundary",
    "highway",
    "building",
    "place",
)

_VALUE_WORDS = {
    ("amenity", "place_of_worship"): "place of worship",
    ("amenity", "fast_food"): "fast food restaurant",
    ("amenity", "fuel"): "gas station",
    ("amenity", "hospital"): "hospital",
    ("amenity", "veterinary"): "veterinary clinic",
    ("amenity", "townhall"): "town hall",
    ("amenity", "doctors"): "doctor's office",
    ("aeroway", "aerodrome"): "airport",
    ("aeroway", "terminal"): "airport terminal",
    ("railway", "station"): "railway station",
    ("railway", "halt"): "railway station",
    ("public_transport", "station"): "station",
    ("leisure", "nature_reserve"): "nature reserve",
    ("leisure", "park"): "park",
    ("historic", "castle"): "castle",
    ("tourism", "artwork"): "artwork",
    ("boundary", "protected_area"): "protected area",
    ("highway", "bus_stop"): "bus stop",
    ("highway", "traffic_signals"): "traffic light",
    ("natural", "water"): "pond",
    ("natural", "wood"): "woods",
    ("landuse", "forest"): "forest",
    ("leisure", "pitch"): "sports field",
    ("shop", "yes"): "shop",
    ("building", "yes"): "building",
    ("shop", "doityourself"): "hardware store",
}
_STREETS = {
    "residential", "primary", "secondary", "tertiary", "unclassified", "living_street",
    "trunk", "motorway", "service", "pedestrian",
}  # fmt: skip
_PATHS = {"footway", "path", "track", "bridleway", "cycleway", "steps"}
_RELIGION_BUILDINGS = {"christian": "church", "jewish": "synagogue", "muslim": "mosque"}
# What a protected area is called, from its title or name, most specific first.
_PROTECTED_TITLES = (
    "state forest", "state park", "state reservation", "national wildlife refuge",
    "wildlife management area", "national park", "state beach", "town forest",
)  # fmt: skip


# Kinds people name whether or not a map has them ("the hospital", "the airport").
COMMON_KINDS = frozenset(
    {*_VALUE_WORDS.values(), *_PROTECTED_TITLES, "path", "street", "church", "synagogue"}
    | {"mosque", "school", "college", "university", "library", "museum", "park", "pond"}
    | {"lake", "river", "bridge", "castle", "station", "stadium", "beach", "harbour"}
)


def feature_kind(tags: Mapping[str, str], level: str) -> str:
    """Return a short English phrase for what kind of place the tags describe.

    Parameters
    ----------
    tags : Mapping[str, str]
        OSM tags of the feature.
    level : str
        Its map level; neighbourhoods and cities are named by their level.
    """
    if level in {"city", "neighbourhood"}:
        return level
    if tags.get("boundary") == "protected_area" or tags.get("leisure") == "nature_reserve":
        title = f"{tags.get('protection_title', '')} {tags.get('name', '')}".casefold()
        for kind in _PROTECTED_TITLES:
            if kind in title:
                return kind
    for key in _KIND_KEYS:
        value = tags.get(key)
        if not value:
            continue
        if key == "amenity" and value == "place_of_worship":
            return _RELIGION_BUILDINGS.get(tags.get("religion", ""), "place of worship")
        if key == "highway" and value in _STREETS:
            return "street"
        if key == "highway" and value in _PATHS:
            return "path"
        if key == "boundary" and value == "protected_area" and tags.get("leisure"):
            continue  # leisure=nature_reserve says it better
        return _VALUE_WORDS.get((key, value), value.replace("_", " "))
    return "place"
