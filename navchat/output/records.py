"""Plan records read back from files: checked before anything is drawn or exported.

A record may come from anyone (a file edited by hand, another tool, a
truncated batch run), so every number that reaches a file format or a picture
is checked to be finite and in range, every name is made printable, and a
failure names the field and what to do.

>>> rec = {"status": "ok", "start": {"lat": 41.8, "lon": -71.4},
...        "waypoints": [{"lat": 41.9, "lon": -71.3, "name": "Paw\\x07tucket"}]}
>>> checked = check_plan_record(rec)
>>> checked["waypoints"][0]["name"]
'Paw tucket'
>>> check_plan_record({**rec, "waypoints": [{"lat": 999, "lon": 0}]})
Traceback (most recent call last):
...
navchat.errors.BadInputError: waypoint 1 has latitude 999 outside -90..90: ...
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Mapping
from typing import Any

from navchat.errors import BadInputError

__all__ = ["check_on_map", "check_plan_record", "checked_points", "printable", "route_points"]

_CONTROL = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f]")
_AGAIN = "the plan record is malformed; make it again with 'nav-chat plan --json'"


def printable(text: Any) -> str:
    """``text`` as a string with control characters replaced by spaces (XML-safe)."""
    return _CONTROL.sub(" ", str(text))


def _number(value: Any, what: str, low: float, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        msg = f"{what} {value!r}, which is not a number: {_AGAIN}"  # what: "'length_m' is"
        raise BadInputError(msg)
    x = float(value)
    if not math.isfinite(x) or not low <= x <= high:
        shown = f"{value:g}" if math.isfinite(x) else str(value)
        msg = f"{what} {shown} outside {low:g}..{high:g}: {_AGAIN}"
        raise BadInputError(msg)
    return x


def _point(value: Any, what: str) -> tuple[float, float]:
    if not isinstance(value, Mapping):
        msg = f"{what} is {type(value).__name__}, not an object with 'lat' and 'lon': {_AGAIN}"
        raise BadInputError(msg)
    if "lat" not in value or "lon" not in value:
        msg = f"{what} has no 'lat' and 'lon': {_AGAIN}"
        raise BadInputError(msg)
    return (
        _number(value["lat"], f"{what} has latitude", -90.0, 90.0),
        _number(value["lon"], f"{what} has longitude", -180.0, 180.0),
    )


def check_plan_record(record: Any, areas: bool = True) -> dict[str, Any]:
    """A checked copy of a successful plan record, names made printable.

    ``areas=False`` leaves the ``areas`` unchecked, for a caller that reads only
    the route (:func:`route_points`): a picture asks for the route once per
    feature it draws, and "avoid the schools" has 9,275.

    Raises
    ------
    BadInputError
        When ``record`` is not an object, is a failed plan, or has a missing,
        mistyped, non-finite or out-of-range start, waypoint, length or clearance,
        or an area whose shape cannot be read.
    """
    if not isinstance(record, Mapping):
        msg = f"a plan record is a JSON object, not {type(record).__name__}"
        raise BadInputError(msg)
    if record.get("status") != "ok":
        code = (record.get("error") or {}).get("code") if record.get("status") == "error" else None
        why = f" (it records the error {code!r})" if code else ""
        msg = f"this record is not a successful plan{why}: nothing to draw or export"
        raise BadInputError(msg)
    out = dict(record)
    lat, lon = _point(record.get("start"), "the start")
    out["start"] = {**record["start"], "lat": lat, "lon": lon}
    waypoints = record.get("waypoints")
    if not isinstance(waypoints, list):
        msg = f"'waypoints' is {type(waypoints).__name__}, not a list: {_AGAIN}"
        raise BadInputError(msg)
    checked = []
    for i, wp in enumerate(waypoints, start=1):
        lat, lon = _point(wp, f"waypoint {i}")
        labels = wp.get("labels", [])
        if not isinstance(labels, list):
            msg = f"waypoint {i} has labels {labels!r}, not a list: {_AGAIN}"
            raise BadInputError(msg)
        name = printable(wp.get("name") or "")
        checked.append({**wp, "lat": lat, "lon": lon, "name": name, "labels": labels})
    out["waypoints"] = checked
    if "length_m" in record and record["length_m"] is not None:
        out["length_m"] = _number(record["length_m"], "'length_m' is", 0.0, 4.1e7)
    for key in ("clearance_m", "min_clearance_m"):  # drawn as a band, said in warnings
        if record.get(key) is not None:
            out[key] = _number(record[key], f"'{key}' is", 0.0, 4.1e7)
    if "accept_radius_m" in record:
        out["accept_radius_m"] = _number(
            record["accept_radius_m"], "'accept_radius_m' is", 1e-9, 1e6
        )
    for key in ("utterance", "lifted", "planner"):
        if record.get(key) is not None:
            out[key] = printable(record[key])
    if areas and record.get("areas") is not None:
        out["areas"] = _checked_areas(record["areas"])
    return out


def _checked_areas(areas: Any) -> list[dict[str, Any]]:
    """The record's ``areas``, each with a role and a readable shape of finite coordinates.

    Raises
    ------
    BadInputError
        When ``areas`` is not a list, or an area is not an object with a
        GeoJSON ``geometry`` shapely can read (an edited file's broken ring).
    """
    import shapely
    import shapely.geometry

    if not isinstance(areas, list):
        msg = f"'areas' is {type(areas).__name__}, not a list: {_AGAIN}"
        raise BadInputError(msg)
    out = []
    for i, area in enumerate(areas, start=1):
        if not isinstance(area, Mapping):
            msg = f"area {i} is {type(area).__name__}, not an object with a 'geometry': {_AGAIN}"
            raise BadInputError(msg)
        what = f"area {i} ({printable(area['name'])})" if area.get("name") else f"area {i}"
        try:
            with warnings.catch_warnings():  # a NaN is refused below, in words
                warnings.simplefilter("ignore", RuntimeWarning)
                geom = shapely.geometry.shape(area["geometry"])
            coords = shapely.get_coordinates(geom)
        except (KeyError, TypeError, ValueError, AttributeError, IndexError,
                shapely.errors.GEOSException) as err:  # fmt: skip
            msg = f"{what} has no usable geometry ({err}): {_AGAIN}"
            raise BadInputError(msg) from None
        if geom.is_empty or not all(math.isfinite(float(c)) for c in coords.ravel()):
            msg = f"{what} has an empty geometry or coordinates that are not numbers: {_AGAIN}"
            raise BadInputError(msg)
        out.append({**area, "name": printable(area.get("name") or "")})
    return out


def check_on_map(
    record: Mapping[str, Any], bbox: tuple[float, float, float, float], map_name: str | None
) -> None:
    """Refuse to draw a plan on a map it was not planned on.

    Raises
    ------
    BadInputError
        When the start or a waypoint lies well outside ``bbox``
        (``minlon, minlat, maxlon, maxlat``; 0.05° of slack).
    """
    x0, y0, x1, y1 = bbox
    d = 0.05
    points = [record["start"], *record["waypoints"]]
    off = [p for p in points if not (x0 - d <= p["lon"] <= x1 + d and y0 - d <= p["lat"] <= y1 + d)]
    if off:
        planned = record.get("map")
        hint = f" (its record says it was planned on {planned!r})" if planned else ""
        msg = (
            f"{len(off)} of the plan's {len(points)} points lie outside the map "
            f"{map_name or ''}{hint}: give --map with the map it was planned on"
        )
        raise BadInputError(msg)


def route_points(record: Mapping[str, Any]) -> list[tuple[float, float, str]]:
    """``(lat, lon, name)`` of the start and every waypoint, in flying order.

    Raises
    ------
    BadInputError
        When the record is not a successful plan (no ``start`` or waypoints).
    """
    return checked_points(check_plan_record(record, areas=False))


def checked_points(checked: Mapping[str, Any]) -> list[tuple[float, float, str]]:
    """:func:`route_points` of a record that :func:`check_plan_record` already returned."""
    start = checked["start"]
    points = [(start["lat"], start["lon"], "start")]
    for i, wp in enumerate(checked["waypoints"]):
        points.append((wp["lat"], wp["lon"], wp["name"] or f"waypoint {i + 1}"))
    return points
