"""Missions an autopilot flies: QGroundControl ``.plan`` and ArduPilot ``.waypoints``.

Both take the plan record and :class:`MissionOptions` (firmware, vehicle,
altitude above home, speed, what to do at the end). An air vehicle takes off
first, at its home (the record's start); a rover drives off. The whole-task
areas of the record become the geofence (:mod:`navchat.output.geofence`); the
``.waypoints`` format carries no fence, so its fence goes to a second QGC WPL
file of fence items (Mission Planner's fence file form).

Command numbers are MAVLink's ``MAV_CMD``; firmware and vehicle numbers are
``MAV_AUTOPILOT`` (generic 0, ArduPilot 3, PX4 12) and ``MAV_TYPE`` (fixed
wing 1, quadrotor 2, ground rover 10), as QGroundControl writes them.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from navchat.errors import BadInputError
from navchat.output.geofence import FENCE_VERTEX_LIMITS, Fence, plan_fences
from navchat.output.records import check_plan_record, checked_points, route_points

__all__ = [
    "ENDS",
    "FIRMWARES",
    "VEHICLES",
    "MissionOptions",
    "mission_items",
    "return_close_passes",
    "return_crossings",
    "to_qgc_plan",
    "to_waypoints",
    "to_waypoints_fence",
]

FIRMWARES = {"generic": 0, "ardupilot": 3, "px4": 12}
VEHICLES = {"fixedwing": 1, "multirotor": 2, "rover": 10}
ENDS = ("rtl", "land", "none")

_WAYPOINT, _RTL, _LAND, _TAKEOFF, _CHANGE_SPEED = 16, 20, 21, 22, 178
_FENCE_INCLUSION, _FENCE_EXCLUSION = 5001, 5002
_CIRCLE_INCLUSION, _CIRCLE_EXCLUSION = 5003, 5004
_FRAME_GLOBAL, _FRAME_MISSION, _FRAME_RELATIVE = 0, 2, 3
# QGroundControl's speeds when none is chosen (cruise for planes and rovers, hover for copters).
_QGC_CRUISE, _QGC_HOVER = 15.0, 5.0
_FIXEDWING_TAKEOFF_PITCH = 15.0


@dataclass(frozen=True)
class MissionOptions:
    """How the mission is flown.

    Attributes
    ----------
    firmware : str
        ``px4``, ``ardupilot`` or ``generic``.
    vehicle : str
        ``multirotor``, ``fixedwing`` or ``rover``.
    altitude_m : float
        Height above home of every waypoint (air vehicles).
    speed_ms : float or None
        Speed set at the start of the mission; the firmware's own when None.
    end : str
        ``rtl`` (return to launch), ``land`` (at the last waypoint) or ``none``.
    fence : bool
        Write the whole-task areas as geofences.
    fence_vertices : int or None
        Fence items allowed in all; the firmware's budget when None.
    """

    firmware: str = "generic"
    vehicle: str = "multirotor"
    altitude_m: float = 50.0
    speed_ms: float | None = None
    end: str = "none"
    fence: bool = True
    fence_vertices: int | None = None

    def __post_init__(self) -> None:
        for value, known, what in (
            (self.firmware, FIRMWARES, "--firmware"),
            (self.vehicle, VEHICLES, "--vehicle"),
            (self.end, ENDS, "--end"),
        ):
            if value not in known:
                msg = f"{what} {value!r} is not known: choose one of {', '.join(known)}"
                raise BadInputError(msg)
        if not self.altitude_m > 0:
            msg = f"the mission altitude must be positive, got {self.altitude_m}"
            raise BadInputError(msg)
        if self.speed_ms is not None and not 0 < self.speed_ms <= 100:
            msg = f"--speed-ms must be between 0 and 100 m/s, got {self.speed_ms}"
            raise BadInputError(msg)
        if self.end == "land" and self.vehicle != "multirotor":
            msg = (
                f"--end land is for multirotors: a {self.vehicle} needs a landing pattern "
                "(plan it in the ground station) or use --end rtl / none"
            )
            raise BadInputError(msg)
        if self.fence_vertices is not None and self.fence_vertices < 3:
            msg = f"--fence-vertices must be at least 3, got {self.fence_vertices}"
            raise BadInputError(msg)

    @property
    def air(self) -> bool:
        """Whether the vehicle flies (takes off, holds an altitude)."""
        return self.vehicle != "rover"


def mission_items(record: Mapping[str, Any], options: MissionOptions) -> list[dict[str, Any]]:
    """The mission as ``{"command", "frame", "params"}`` items (7 params each), in order.

    Raises
    ------
    BadInputError
        When the record is not a plan.
    """
    points = route_points(record)
    accept = float(record.get("accept_radius_m", 50))
    alt = options.altitude_m if options.air else 0.0
    (home_lat, home_lon, _), rest = points[0], points[1:]
    items: list[dict[str, Any]] = []

    def add(command: int, frame: int, params: list[float]) -> None:
        items.append({"command": command, "frame": frame, "params": params})

    if options.vehicle == "multirotor":
        add(_TAKEOFF, _FRAME_RELATIVE, [0, 0, 0, 0, home_lat, home_lon, alt])
    elif options.vehicle == "fixedwing":
        # A plane climbs out towards its takeoff position: the first waypoint.
        lat, lon = (rest[0][0], rest[0][1]) if rest else (home_lat, home_lon)
        add(_TAKEOFF, _FRAME_RELATIVE, [_FIXEDWING_TAKEOFF_PITCH, 0, 0, 0, lat, lon, alt])
    if options.speed_ms is not None:
        # MAVLink speed type: 0 airspeed (planes), 1 ground speed.
        kind = 0 if options.vehicle == "fixedwing" else 1
        add(_CHANGE_SPEED, _FRAME_MISSION, [kind, options.speed_ms, -1, 0, 0, 0, 0])
    for lat, lon, _ in rest:
        add(_WAYPOINT, _FRAME_RELATIVE, [0, accept, 0, 0, lat, lon, alt])
    if options.end == "rtl":
        add(_RTL, _FRAME_MISSION, [0, 0, 0, 0, 0, 0, 0])
    elif options.end == "land":
        lat, lon = (rest[-1][0], rest[-1][1]) if rest else (home_lat, home_lon)
        add(_LAND, _FRAME_RELATIVE, [0, 0, 0, 0, lat, lon, 0])
    return items


def fences(record: Mapping[str, Any], options: MissionOptions) -> list[Fence]:
    """The record's whole-task areas as fences within the firmware's budget.

    Raises
    ------
    BadInputError
        When they cannot be fenced within the budget without breaching the route,
        or the record (its areas included) is malformed.
    """
    checked = check_plan_record(record)  # the areas too: a hand-edited ring is bad input
    if not options.fence:
        return []
    budget = options.fence_vertices or FENCE_VERTEX_LIMITS[options.firmware]
    route = [(lat, lon) for lat, lon, _ in checked_points(checked)]
    return plan_fences(checked.get("areas") or [], route, budget)


def to_qgc_plan(record: Mapping[str, Any], options: MissionOptions | None = None) -> str:
    """A QGroundControl ``.plan`` file (JSON) with the mission and its geofence.

    Raises
    ------
    BadInputError
        When the record is not a plan or its fences cannot be made.
    """
    opts = options or MissionOptions()
    points = route_points(record)
    home_lat, home_lon, _ = points[0]
    items = []
    for jump, item in enumerate(mission_items(record, opts), start=1):
        params = list(item["params"])
        relative = item["frame"] == _FRAME_RELATIVE
        if item["command"] in (_WAYPOINT, _TAKEOFF, _LAND):
            params[3] = None  # yaw: QGC writes NaN (keep heading) as null
        entry: dict[str, Any] = {
            "autoContinue": True,
            "command": item["command"],
            "doJumpId": jump,
            "frame": item["frame"],
            "params": params,
            "type": "SimpleItem",
        }
        if relative:  # QGC writes its altitude fields only for items with a position
            entry = {"AMSLAltAboveTerrain": None, "Altitude": params[6], "AltitudeMode": 1, **entry}
        items.append(entry)
    speed = opts.speed_ms
    polygons, circles = [], []
    for f in fences(record, opts):
        if f.polygon:
            polygons.append(
                {"inclusion": f.inclusion, "polygon": [list(p) for p in f.polygon], "version": 1}
            )
        else:
            circle = {"center": list(f.center or (0, 0)), "radius": f.radius_m}
            circles.append({"circle": circle, "inclusion": f.inclusion, "version": 1})
    plan = {
        "fileType": "Plan",
        "geoFence": {"circles": circles, "polygons": polygons, "version": 2},
        "groundStation": "QGroundControl",
        "mission": {
            "cruiseSpeed": speed
            if speed is not None and opts.vehicle != "multirotor"
            else _QGC_CRUISE,
            "firmwareType": FIRMWARES[opts.firmware],
            "globalPlanAltitudeMode": 1,
            "hoverSpeed": speed
            if speed is not None and opts.vehicle == "multirotor"
            else _QGC_HOVER,
            "items": items,
            "plannedHomePosition": [home_lat, home_lon, 0],
            "vehicleType": VEHICLES[opts.vehicle],
            "version": 2,
        },
        "rallyPoints": {"points": [], "version": 2},
        "version": 1,
    }
    return json.dumps(plan, indent=1)


def _wpl_line(index: int, current: int, frame: int, command: int, params: list[float]) -> str:
    cells = [str(index), str(current), str(frame), str(command)]
    cells += [f"{float(p):.8f}" for p in params] + ["1"]
    return "\t".join(cells)


def to_waypoints(record: Mapping[str, Any], options: MissionOptions | None = None) -> str:
    """An ArduPilot / Mission Planner ``.waypoints`` file (QGC WPL 110).

    Line 0 is home (the start, altitude 0 as home's own height is not known);
    the mission items follow, altitudes relative to home.

    Raises
    ------
    BadInputError
        When the record is not a plan.
    """
    opts = options or MissionOptions(firmware="ardupilot")
    home_lat, home_lon, _ = route_points(record)[0]
    lines = [
        "QGC WPL 110",
        _wpl_line(0, 1, _FRAME_GLOBAL, _WAYPOINT, [0, 0, 0, 0, home_lat, home_lon, 0]),
    ]
    for i, item in enumerate(mission_items(record, opts), start=1):
        lines.append(_wpl_line(i, 0, item["frame"], item["command"], item["params"]))
    return "\n".join(lines) + "\n"


def to_waypoints_fence(
    record: Mapping[str, Any], options: MissionOptions | None = None
) -> str | None:
    """The geofence as a QGC WPL 110 file of fence items, or None when there is none.

    Each polygon vertex is a ``MAV_CMD_NAV_FENCE_POLYGON_VERTEX_*`` item whose
    first parameter is the polygon's vertex count; a circle is a
    ``MAV_CMD_NAV_FENCE_CIRCLE_*`` item with its radius.

    Raises
    ------
    BadInputError
        When the fences cannot be made.
    """
    opts = options or MissionOptions(firmware="ardupilot")
    found = fences(record, opts)
    if not found:
        return None
    lines = ["QGC WPL 110"]
    for f in found:
        if f.polygon:
            cmd = _FENCE_INCLUSION if f.inclusion else _FENCE_EXCLUSION
            for lat, lon in f.polygon:
                params = [len(f.polygon), 0, 0, 0, lat, lon, 0]
                lines.append(_wpl_line(len(lines) - 1, 0, _FRAME_GLOBAL, cmd, params))
        else:
            cmd = _CIRCLE_INCLUSION if f.inclusion else _CIRCLE_EXCLUSION
            lat, lon = f.center or (0.0, 0.0)
            params = [f.radius_m, 0, 0, 0, lat, lon, 0]
            lines.append(_wpl_line(len(lines) - 1, 0, _FRAME_GLOBAL, cmd, params))
    return "\n".join(lines) + "\n"


def return_crossings(record: Mapping[str, Any]) -> list[str]:
    """Names of the avoided areas that the straight flight home from the last waypoint crosses.

    Return to launch flies straight home: the plan was checked up to its last
    waypoint, not back, so an operator must know when the way home is not clear.
    """
    import shapely
    import shapely.geometry

    points = route_points(record)
    if len(points) < 2:
        return []
    home = shapely.LineString([(points[-1][1], points[-1][0]), (points[0][1], points[0][0])])
    names = []
    for area in record.get("areas") or []:
        if area.get("role") != "avoid":
            continue
        geom = shapely.geometry.shape(area["geometry"])
        if geom.geom_type == "Point":
            # Degrees to metres is close enough for a warning.
            geom = geom.buffer(float(area.get("radius_m", 50)) / 111_195.0)
        if geom.intersects(home) and area.get("name") not in names:
            names.append(str(area.get("name")))
    return names


def return_close_passes(record: Mapping[str, Any]) -> list[tuple[str, float]]:
    """(name, metres) of the avoided areas the flight home passes nearer than the clearance.

    The plan keeps the record's ``clearance_m`` from every avoided area; the
    straight flight home from the last waypoint is not planned, so an
    operator must know when it comes closer (crossing is
    :func:`return_crossings`' warning).
    """
    import numpy as np
    import shapely
    import shapely.geometry

    record = check_plan_record(record)
    clearance = float(record.get("clearance_m") or 0.0)
    points = checked_points(record)
    if clearance <= 0 or len(points) < 2:
        return []
    lat0 = points[0][0]
    to_m = np.array([111_195.0 * np.cos(np.radians(lat0)), 111_195.0])  # near enough to warn
    home = shapely.LineString([(p[1], p[0]) for p in (points[-1], points[0])])
    out: list[tuple[str, float]] = []
    for area in record.get("areas") or []:
        if area.get("role") != "avoid":
            continue
        geom = shapely.geometry.shape(area["geometry"])
        near = shapely.transform(geom, lambda c: c * to_m)
        metres = float(shapely.distance(near, shapely.transform(home, lambda c: c * to_m)))
        if geom.geom_type == "Point":
            metres -= float(area.get("radius_m", 50))
        if 0 < metres < clearance and area.get("name") not in [n for n, _ in out]:
            out.append((str(area.get("name")), metres))
    return out
