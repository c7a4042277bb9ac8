"""The areas a plan must keep out of, or stay within, for the whole task.

A ground station can only enforce what it is told. The formula says which
places are forbidden for the whole flight (a top-level ``G(!b)``) and which
must hold the whole flight (a top-level ``G(b)``, "stay within b"); the plan
record carries those places' shapes under ``areas`` so that an export can
write them as geofences without the map. A place avoided only on the way
(``!b U a``) is not a whole-task area: after the goal the robot may cross it,
so fencing it would be a stricter rule than the command.

Each area is ``{"role": "avoid" | "stay_within", "letter", "name", "level",
"osm_type", "osm_id", "geometry"}`` with a GeoJSON ``geometry`` (lon/lat):
the feature's polygon, or its point with ``radius_m`` (the accept radius)
for a feature without an area, the same region the planner and checker use.

Examples
--------
>>> from navchat.ltl.formula import parse
>>> whole_task_letters(parse("F(a) & G(!b)"))
(['b'], [])
>>> whole_task_letters(parse("G(c) & (!b U a) & G(!d & !e)"))
(['d', 'e'], ['c'])
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import shapely

from navchat.ltl.ast import Always, And, Not, Or, Prop
from navchat.ltl.formula import Formula, parse
from navchat.maps.hmap import OSM_TYPES, HierarchicalMap

__all__ = ["feature_geometry", "plan_areas", "whole_task_letters"]

# 1e-7 degrees is about 1 cm: finer digits only make the record longer.
_DIGITS = 7


def _conjuncts(f: Formula) -> tuple[Formula, ...]:
    return f.args if isinstance(f, And) else (f,)


def _literals(f: Formula) -> tuple[list[str], list[str]]:
    """Letters forced false and forced true by ``f`` (a conjunction of literals)."""
    avoid: list[str] = []
    stay: list[str] = []
    for part in _conjuncts(f):
        if isinstance(part, Prop):
            stay.append(part.name)
        elif isinstance(part, Not) and isinstance(part.arg, Prop):
            avoid.append(part.arg.name)
        elif isinstance(part, Not) and isinstance(part.arg, Or):
            # !(b | c) forbids each of them.
            avoid.extend(x.name for x in part.arg.args if isinstance(x, Prop))
    return avoid, stay


def whole_task_letters(f: Formula) -> tuple[list[str], list[str]]:
    """``(avoid, stay_within)``: letters false, and letters true, for the whole task.

    Only top-level ``G(...)`` conjuncts count: anything weaker (``!b U a``,
    ``G(a -> !b)``) does not forbid or require a place at every moment.
    """
    avoid: list[str] = []
    stay: list[str] = []
    for part in _conjuncts(f):
        if isinstance(part, Always):
            a, s = _literals(part.arg)
            avoid += [x for x in a if x not in avoid]
            stay += [x for x in s if x not in stay]
    return avoid, stay


def feature_geometry(hmap: HierarchicalMap, feature: Mapping[str, Any]) -> Any | None:
    """The map geometry of a record's feature object (None when it is not on this map)."""
    level = hmap.levels.get(str(feature.get("level")))
    if level is None or feature.get("osm_type") not in OSM_TYPES:
        return None
    code = OSM_TYPES.index(str(feature["osm_type"]))
    hits = np.flatnonzero((level.osm_id == int(feature["osm_id"])) & (level.osm_type == code))
    return level.geometry_at(int(hits[0])) if hits.size else None


def _geojson(geom: Any) -> dict[str, Any]:
    rounded = shapely.set_precision(geom, 10.0**-_DIGITS)
    mapping: dict[str, Any] = shapely.geometry.mapping(rounded)
    return {"type": mapping["type"], "coordinates": _lists(mapping["coordinates"])}


def _lists(value: Any) -> Any:
    if isinstance(value, list | tuple) and value and isinstance(value[0], float | int):
        return [round(float(v), _DIGITS) for v in value]
    return [_lists(v) for v in value]


def plan_areas(
    hmap: HierarchicalMap,
    lifted: str,
    propositions: Mapping[str, Mapping[str, Any]],
    accept_m: float,
) -> list[dict[str, Any]]:
    """The whole-task areas of a plan, for its record's ``areas``.

    Parameters
    ----------
    hmap : HierarchicalMap
        The map the plan was made on.
    lifted : str
        The plan's lifted formula.
    propositions : mapping
        The record's ``propositions`` (each with its ``features``).
    accept_m : float
        The accept radius of features without an area.
    """
    avoid, stay = whole_task_letters(parse(lifted))
    areas: list[dict[str, Any]] = []
    for role, letters in (("avoid", avoid), ("stay_within", stay)):
        for letter in letters:
            for feat in propositions.get(letter, {}).get("features", []):
                areas.append(_area(hmap, role, letter, feat, accept_m))
    return areas


def _area(
    hmap: HierarchicalMap, role: str, letter: str, feat: Mapping[str, Any], accept_m: float
) -> dict[str, Any]:
    geom = feature_geometry(hmap, feat)
    area: dict[str, Any] = {
        "role": role,
        "letter": letter,
        "name": feat.get("name"),
        "level": feat.get("level"),
        "osm_type": feat.get("osm_type"),
        "osm_id": feat.get("osm_id"),
    }
    if geom is not None and shapely.get_dimensions(geom) == 2:
        area["geometry"] = _geojson(geom)
    else:
        # The planner's region of a feature without an area: a disk at its point.
        point = [round(float(feat["lon"]), _DIGITS), round(float(feat["lat"]), _DIGITS)]
        area["geometry"] = {"type": "Point", "coordinates": point}
        area["radius_m"] = float(accept_m)
    return area
