"""Exports of a plan record to the formats robot and GIS tools read.

Each function takes the plan record (docs/contract.md, section 4) (``Plan.to_dict()``
or a line of ``nav-chat batch``) and returns the file's text, so the same code
serves the API and ``nav-chat export``. The path starts at the record's
``start`` and visits its ``waypoints`` in order.

Examples
--------
>>> record = {"status": "ok", "start": {"lat": 41.8, "lon": -71.4},
...           "waypoints": [{"lat": 41.9, "lon": -71.3, "name": "Pawtucket"}]}
>>> route_points(record)
[(41.8, -71.4, 'start'), (41.9, -71.3, 'Pawtucket')]
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from typing import Any
from xml.sax.saxutils import escape

from navchat.errors import BadInputError
from navchat.output.records import check_plan_record, checked_points, printable, route_points

__all__ = [
    "EXPORT_FORMATS",
    "MISSION_FORMATS",
    "export_plan",
    "geojson_dict",
    "route_points",
    "to_geojson",
    "to_gpx",
    "to_kml",
    "to_qgc_plan",
    "to_waypoints",
]


def geojson_dict(record: Mapping[str, Any]) -> dict[str, Any]:
    """The plan as a GeoJSON FeatureCollection (lon/lat order).

    The first feature is the route (a LineString from the start through every
    waypoint, or a Point when the start already satisfies the task; its
    ``clearance_m`` and ``min_clearance_m`` are the record's); then the
    start (``role: start``) and each waypoint (``role: waypoint``, ``order`` from
    1) with its name, OSM reference, level and labels.
    """
    record = check_plan_record(record)
    points = checked_points(record)
    coords = [[lon, lat] for lat, lon, _ in points]
    route = (
        {"type": "LineString", "coordinates": coords}
        if len(coords) > 1
        else {"type": "Point", "coordinates": coords[0]}
    )
    features: list[dict[str, Any]] = [
        {
            "type": "Feature",
            "geometry": route,
            "properties": {
                "utterance": record.get("utterance"),
                "lifted": record.get("lifted"),
                "length_m": record.get("length_m"),
                "planner": record.get("planner"),
                # What the route keeps from the avoided places, and what it came to.
                "clearance_m": record.get("clearance_m"),
                "min_clearance_m": record.get("min_clearance_m"),
            },
        },
        {
            "type": "Feature",
            "geometry": {"type": "Point", "coordinates": [points[0][1], points[0][0]]},
            "properties": {"role": "start"},
        },
    ]
    for order, wp in enumerate(record["waypoints"], start=1):
        _, _, name = points[order]
        props = {k: v for k, v in wp.items() if k not in {"lat", "lon"}}
        features.append(
            {
                "type": "Feature",
                "geometry": {"type": "Point", "coordinates": [points[order][1], points[order][0]]},
                "properties": {"role": "waypoint", "order": order, **props, "name": name},
            }
        )
    return {"type": "FeatureCollection", "features": features}


def to_geojson(record: Mapping[str, Any]) -> str:
    """:func:`geojson_dict` as GeoJSON text."""
    return json.dumps(geojson_dict(record), ensure_ascii=False, indent=1)


def to_gpx(record: Mapping[str, Any]) -> str:
    """A GPX 1.1 route (``rte``) with one ``rtept`` per point."""
    name = escape(printable(record.get("utterance") or record.get("lifted") or "nav-chat plan"))
    pts = "\n".join(
        f'    <rtept lat="{lat:.7f}" lon="{lon:.7f}"><name>{escape(n)}</name></rtept>'
        for lat, lon, n in route_points(record)
    )
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<gpx version="1.1" creator="nav-chat" xmlns="http://www.topografix.com/GPX/1/1">\n'
        f"  <rte>\n    <name>{name}</name>\n{pts}\n  </rte>\n</gpx>\n"
    )


def to_kml(record: Mapping[str, Any]) -> str:
    """A KML document: the route as a LineString placemark plus waypoint placemarks."""
    points = route_points(record)
    name = escape(printable(record.get("utterance") or record.get("lifted") or "nav-chat plan"))
    coords = " ".join(f"{lon:.7f},{lat:.7f},0" for lat, lon, _ in points)
    # A route of one position (the start satisfies the task) is a Point, not a line.
    shape = (
        f"<LineString><tessellate>1</tessellate><coordinates>{coords}</coordinates></LineString>"
        if len(points) > 1
        else f"<Point><coordinates>{coords}</coordinates></Point>"
    )
    marks = "\n".join(
        f"    <Placemark><name>{escape(n)}</name><Point><coordinates>{lon:.7f},{lat:.7f},0"
        "</coordinates></Point></Placemark>"
        for lat, lon, n in points
    )
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<kml xmlns="http://www.opengis.net/kml/2.2">\n  <Document>\n'
        f"    <name>{name}</name>\n"
        f"    <Placemark><name>route</name>{shape}</Placemark>\n"
        f"{marks}\n  </Document>\n</kml>\n"
    )


def to_qgc_plan(record: Mapping[str, Any], altitude_m: float = 50.0, **options: Any) -> str:
    """A QGroundControl ``.plan`` mission with its geofence (see :mod:`navchat.output.missions`).

    ``options`` are the other fields of :class:`navchat.output.missions.MissionOptions`
    (``firmware``, ``vehicle``, ``speed_ms``, ``end``, ``fence``, ``fence_vertices``).

    Raises
    ------
    BadInputError
        When an option is bad, or the record is not a plan.
    """
    from navchat.output.missions import MissionOptions
    from navchat.output.missions import to_qgc_plan as qgc

    return qgc(record, MissionOptions(altitude_m=altitude_m, **options))


def to_waypoints(record: Mapping[str, Any], altitude_m: float = 50.0, **options: Any) -> str:
    """An ArduPilot ``.waypoints`` mission (QGC WPL 110, see :mod:`navchat.output.missions`).

    Raises
    ------
    BadInputError
        When an option is bad, or the record is not a plan.
    """
    from navchat.output.missions import MissionOptions
    from navchat.output.missions import to_waypoints as wpl

    options.setdefault("firmware", "ardupilot")
    return wpl(record, MissionOptions(altitude_m=altitude_m, **options))


EXPORT_FORMATS: dict[str, Callable[..., str]] = {
    "geojson": to_geojson,
    "gpx": to_gpx,
    "kml": to_kml,
    "qgc": to_qgc_plan,
    "waypoints": to_waypoints,
}
# The formats that take mission options (firmware, vehicle, altitude, ...).
MISSION_FORMATS = ("qgc", "waypoints")


def export_plan(record: Mapping[str, Any], fmt: str, **options: Any) -> str:
    """Export ``record`` in format ``fmt`` (one of :data:`EXPORT_FORMATS`).

    ``options`` (mission options, :class:`navchat.output.missions.MissionOptions`)
    apply to the mission formats (:data:`MISSION_FORMATS`) only.

    Raises
    ------
    BadInputError
        For an unknown format or a record that is not a plan.
    """
    try:
        writer = EXPORT_FORMATS[fmt.lower()]
    except KeyError:
        msg = f"unknown export format {fmt!r}: choose one of {', '.join(EXPORT_FORMATS)}"
        raise BadInputError(msg) from None
    if fmt.lower() in MISSION_FORMATS:
        return writer(record, **options)
    return writer(record)
