"""Missions an autopilot flies: QGC .plan and ArduPilot .waypoints, with their geofences."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
import shapely
import shapely.geometry

from navchat.api import Navigator
from navchat.errors import BadInputError
from navchat.output.exports import to_qgc_plan, to_waypoints
from navchat.output.missions import MissionOptions, to_waypoints_fence

START = {"lat": 41.80, "lon": -71.40}
GOAL = {"lat": 41.90, "lon": -71.40, "name": "Goal", "labels": ["a"]}


def _ring(lat: float, lon: float, r_deg: float, n: int) -> list[list[float]]:
    pts = [
        [lon + r_deg * math.cos(2 * math.pi * i / n), lat + r_deg * math.sin(2 * math.pi * i / n)]
        for i in range(n)
    ]
    return [*pts, pts[0]]


def _record(areas: list[dict]) -> dict:
    """A plan from START north to GOAL with a 500-vertex town 3 km east of the route."""
    return {
        "status": "ok",
        "lifted": "F(a) & G(!b)",
        "start": START,
        "waypoints": [{"lat": 41.85, "lon": -71.42, "name": "Turn"}, GOAL],
        "accept_radius_m": 30,
        "areas": areas,
    }


TOWN = {
    "role": "avoid",
    "letter": "b",
    "name": "Town",
    "geometry": {"type": "Polygon", "coordinates": [_ring(41.85, -71.36, 0.02, 500)]},
}

# QGroundControl's documented Plan file fields (docs.qgroundcontrol.com, "Plan File Format").
PLAN_KEYS = {"fileType", "geoFence", "groundStation", "mission", "rallyPoints", "version"}
MISSION_KEYS = {
    "cruiseSpeed", "firmwareType", "globalPlanAltitudeMode", "hoverSpeed", "items",
    "plannedHomePosition", "vehicleType", "version",
}  # fmt: skip
ITEM_KEYS = {"autoContinue", "command", "doJumpId", "frame", "params", "type"}


def _check_plan_fields(plan: dict) -> None:
    assert set(plan) == PLAN_KEYS and plan["fileType"] == "Plan" and plan["version"] == 1
    assert set(plan["mission"]) >= MISSION_KEYS and plan["mission"]["version"] == 2
    for jump, item in enumerate(plan["mission"]["items"], start=1):
        assert set(item) >= ITEM_KEYS and item["type"] == "SimpleItem"
        assert item["doJumpId"] == jump and len(item["params"]) == 7
    fence = plan["geoFence"]
    assert fence["version"] == 2 and set(fence) == {"circles", "polygons", "version"}
    for poly in fence["polygons"]:
        assert set(poly) == {"inclusion", "polygon", "version"} and len(poly["polygon"]) >= 3
        assert all(len(v) == 2 and -90 <= v[0] <= 90 for v in poly["polygon"])  # [lat, lon]
    for circle in fence["circles"]:
        assert set(circle["circle"]) == {"center", "radius"} and isinstance(
            circle["inclusion"], bool
        )
    assert plan["rallyPoints"] == {"points": [], "version": 2}


def _fence_shape(poly: dict) -> shapely.Polygon:
    return shapely.Polygon([(lon, lat) for lat, lon in poly["polygon"]])


def _route(record: dict) -> shapely.LineString:
    pts = [record["start"], *record["waypoints"]]
    return shapely.LineString([(p["lon"], p["lat"]) for p in pts])


def test_px4_multirotor_takes_off_flies_at_altitude_and_returns() -> None:
    record = _record([TOWN])
    plan = json.loads(
        to_qgc_plan(record, altitude_m=60, firmware="px4", vehicle="multirotor", end="rtl")
    )
    _check_plan_fields(plan)
    mission = plan["mission"]
    assert mission["firmwareType"] == 12 and mission["vehicleType"] == 2
    commands = [i["command"] for i in mission["items"]]
    assert commands == [22, 16, 16, 20]  # takeoff, two waypoints, return to launch
    assert all(i["params"][6] == 60 and i["frame"] == 3 for i in mission["items"][:3])
    assert mission["items"][2]["params"][4:6] == [GOAL["lat"], GOAL["lon"]]
    assert mission["items"][1]["params"][1] == 30  # acceptance radius from the record
    assert mission["items"][1]["Altitude"] == 60 and mission["items"][1]["AltitudeMode"] == 1
    assert "Altitude" not in mission["items"][3]  # RTL has no position, as QGC writes it


def test_avoided_town_is_an_exclusion_fence_that_covers_it_within_px4s_budget() -> None:
    record = _record([TOWN])
    plan = json.loads(to_qgc_plan(record, firmware="px4"))
    (poly,) = plan["geoFence"]["polygons"]
    assert poly["inclusion"] is False
    fence = _fence_shape(poly)
    town = shapely.geometry.shape(TOWN["geometry"])
    assert len(poly["polygon"]) <= 64 < 500  # simplified to the autopilot's budget
    assert fence.buffer(1e-7).covers(town)  # grown before simplifying: still all of the town
    assert fence.area < town.area * 1.05  # and not much more
    assert not fence.intersects(_route(record))


def test_stay_within_area_is_an_inclusion_fence_inside_the_area() -> None:
    region = {
        "role": "stay_within",
        "letter": "c",
        "name": "County",
        "geometry": {"type": "Polygon", "coordinates": [_ring(41.85, -71.41, 0.09, 300)]},
    }
    record = _record([region])
    plan = json.loads(to_qgc_plan(record, firmware="ardupilot", fence_vertices=40))
    (poly,) = plan["geoFence"]["polygons"]
    fence = _fence_shape(poly)
    assert poly["inclusion"] is True and len(poly["polygon"]) <= 40
    assert shapely.geometry.shape(region["geometry"]).buffer(1e-7).covers(fence)
    assert fence.covers(_route(record))


def test_point_feature_is_a_circle_and_old_records_have_no_fence() -> None:
    shop = {"role": "avoid", "letter": "b", "name": "Shop", "radius_m": 30.0,
            "geometry": {"type": "Point", "coordinates": [-71.30, 41.85]}}  # fmt: skip
    plan = json.loads(to_qgc_plan(_record([shop])))
    assert plan["geoFence"]["circles"] == [
        {"circle": {"center": [41.85, -71.30], "radius": 30.0}, "inclusion": False, "version": 1}
    ]
    old = {k: v for k, v in _record([]).items() if k != "areas"}
    assert json.loads(to_qgc_plan(old))["geoFence"]["polygons"] == []
    assert json.loads(to_qgc_plan(_record([TOWN]), fence=False))["geoFence"]["polygons"] == []


def test_a_fence_the_route_would_breach_is_refused() -> None:
    # The town reaches to 20 m of the route: a 3-vertex fence must grow over it.
    near = {
        **TOWN,
        "geometry": {"type": "Polygon", "coordinates": [_ring(41.85, -71.4198, 0.0198, 500)]},
    }
    with pytest.raises(BadInputError, match="breaching"):
        to_qgc_plan(_record([near]), fence_vertices=3)


def test_vehicles_speed_and_bad_options() -> None:
    rover = json.loads(to_qgc_plan(_record([]), vehicle="rover", speed_ms=3, end="rtl"))
    mission = rover["mission"]
    assert mission["vehicleType"] == 10 and mission["cruiseSpeed"] == 3
    assert [i["command"] for i in mission["items"]] == [178, 16, 16, 20]  # no takeoff
    assert mission["items"][0]["params"][:2] == [1, 3]  # ground speed, 3 m/s
    assert all(i["params"][6] == 0 for i in mission["items"])
    plane = json.loads(to_qgc_plan(_record([]), vehicle="fixedwing", altitude_m=120))
    takeoff = plane["mission"]["items"][0]
    assert plane["mission"]["vehicleType"] == 1 and takeoff["command"] == 22
    assert takeoff["params"][0] == 15 and takeoff["params"][6] == 120  # climb-out pitch
    copter = json.loads(to_qgc_plan(_record([]), speed_ms=8, end="land"))
    assert copter["mission"]["hoverSpeed"] == 8
    land = copter["mission"]["items"][-1]
    assert land["command"] == 21 and land["params"][4:6] == [GOAL["lat"], GOAL["lon"]]
    for bad, needle in [
        ({"firmware": "betaflight"}, "--firmware"),
        ({"vehicle": "fixedwing", "end": "land"}, "landing pattern"),
        ({"speed_ms": -1}, "--speed-ms"),
        ({"end": "home"}, "--end"),
    ]:
        with pytest.raises(BadInputError, match=needle):
            MissionOptions(**bad)


def test_waypoints_file_reads_back_in_pymavlink(tmp_path: Path) -> None:
    mavwp = pytest.importorskip("pymavlink.mavwp")
    record = _record([TOWN])
    path = tmp_path / "m.waypoints"
    path.write_text(to_waypoints(record, altitude_m=60, end="rtl"), encoding="utf-8")
    assert path.read_text().startswith("QGC WPL 110\n")
    loader = mavwp.MAVWPLoader()
    assert loader.load(str(path)) == 5  # home, takeoff, two waypoints, RTL
    wps = [loader.wp(i) for i in range(loader.count())]
    assert [w.command for w in wps] == [16, 22, 16, 16, 20]
    assert (wps[0].x, wps[0].y) == (START["lat"], START["lon"])  # line 0: home
    assert [w.z for w in wps[1:4]] == [60, 60, 60] and all(w.frame == 3 for w in wps[1:4])
    assert (wps[3].x, wps[3].y) == pytest.approx((GOAL["lat"], GOAL["lon"]))
    # The fence file, read as a fence by pymavlink (MAVLink 2 fence items: its own process,
    # as pymavlink picks the MAVLink version once, at import).
    fence_path = tmp_path / "m.fence.waypoints"
    fence_path.write_text(to_waypoints_fence(record, MissionOptions(firmware="ardupilot")) or "")
    script = (
        "import json, sys; from pymavlink import mavwp; f = mavwp.MissionItemProtocol_Fence(); "
        "n = f.load(sys.argv[1]); items = [f.item(i) for i in range(n)]; "
        "print(json.dumps([[i.command, i.param1, i.x, i.y] for i in items]))"
    )
    env = {**os.environ, "MAVLINK20": "1"}
    done = subprocess.run(
        [sys.executable, "-c", script, str(fence_path)], env=env, capture_output=True, text=True
    )
    items = json.loads(done.stdout)
    n = len(items)
    assert 3 <= n <= 70 and {it[0] for it in items} == {5002}  # exclusion vertices
    assert all(int(it[1]) == n for it in items)  # each vertex carries the polygon's size
    town = shapely.geometry.shape(TOWN["geometry"])
    assert shapely.Polygon([(it[3], it[2]) for it in items]).buffer(1e-7).covers(town)


def test_plan_record_carries_the_always_avoided_town(tmp_path: Path) -> None:
    nav = Navigator.open("liechtenstein")
    plan = nav.plan_ltl("F(a) & G(!b)", {"a": "Schaan", "b": "Vaduz"}, start=(47.06, 9.52))
    record = plan.to_dict()
    (area,) = record["areas"]
    assert (area["role"], area["name"], area["letter"]) == ("avoid", "Vaduz", "b")
    vaduz = shapely.geometry.shape(area["geometry"])
    assert vaduz.area > 1e-4  # the municipality's polygon, not a point
    qgc = json.loads(to_qgc_plan(record, firmware="px4", end="rtl"))
    fences = [_fence_shape(p) for p in qgc["geoFence"]["polygons"]]
    assert all(not p["inclusion"] for p in qgc["geoFence"]["polygons"])
    assert sum(len(p["polygon"]) for p in qgc["geoFence"]["polygons"]) <= 64
    assert shapely.union_all(fences).buffer(1e-7).covers(vaduz)
    # Avoided only on the way: no whole-task area, so no fence.
    on_the_way = nav.plan_ltl("!b U a", {"a": "Schaan", "b": "Vaduz"}, start=(47.06, 9.52))
    assert on_the_way.to_dict()["areas"] == []


def test_straight_way_home_across_an_avoided_town_is_reported() -> None:
    from navchat.output.missions import return_crossings

    # Start south-west of the town, goal north-east of it: home lies across it.
    record = {**_record([TOWN]), "waypoints": [{"lat": 41.90, "lon": -71.30, "name": "Far"}]}
    record["start"] = {"lat": 41.80, "lon": -71.42}
    assert return_crossings(record) == ["Town"]
    assert return_crossings(_record([TOWN])) == []


def test_a_way_home_inside_the_clearance_is_reported(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from navchat.cli import main
    from navchat.output.missions import return_close_passes

    # The town's west edge is at lon -71.38; home runs north-south along lon -71.3812,
    # about 100 m from it, inside a 250 m clearance but outside the town.
    record = {**_record([TOWN]), "start": {"lat": 41.80, "lon": -71.3812}, "clearance_m": 250.0}
    record["waypoints"] = [{"lat": 41.85, "lon": -71.45, "name": "West"},
                           {"lat": 41.90, "lon": -71.3812, "name": "North"}]  # fmt: skip
    (passed,) = return_close_passes(record)
    assert passed[0] == "Town" and 80 < passed[1] < 120
    assert return_close_passes({**record, "clearance_m": 50.0}) == []
    assert return_close_passes({**record, "clearance_m": 0.0}) == []
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(record), encoding="utf-8")
    assert main(["export", str(path), "--format", "qgc", "--end", "rtl", "--no-fence",
                 "-o", str(tmp_path / "m.plan")]) == 0  # fmt: skip
    err = capsys.readouterr().err
    assert "return to launch flies straight home" in err
    assert "m from Town, within the plan's 250 m clearance" in err
