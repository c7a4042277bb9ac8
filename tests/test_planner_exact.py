"""The exact planner: verified plans, shortest among brute-force routes, records."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from planner_toy import POINTS, TOWNS, town_boxes, toy_map, unit

from navchat.cli import main
from navchat.errors import UnreachableError
from navchat.ltl.formula import PAPER_TEMPLATES, parse, propositions
from navchat.maps.hmap import haversine_m
from navchat.output.exports import geojson_dict
from navchat.planner.check import Area, check_route
from navchat.planner.core import plan_ltl

TEMPLATES = list(PAPER_TEMPLATES)
CITIES = (
    ("Westville", (0.0, 0.0, 0.45, 1.0)),
    ("Middleton", (0.45, 0.3, 0.6, 0.7)),
    ("Eastham", (0.6, 0.0, 1.0, 1.0)),
    ("Northby", (0.2, 0.75, 0.8, 0.95)),
)


def _areas(hmap, plan):  # type: ignore[no-untyped-def]
    out = {}
    for p, info in plan.propositions.items():
        out[p] = []
        for f in info["features"]:
            lv = hmap.levels[f["level"]]
            i = int(np.flatnonzero(lv.osm_id == f["osm_id"])[0])
            out[p].append(Area(lv.geometry[i], f["lat"], f["lon"]))
    return out


def test_avoids_a_town_on_the_straight_line() -> None:
    m = toy_map(80, seed=1, cities=CITIES)
    start = unit(0.2, 0.5)
    free = plan_ltl(m, "F(a)", {"a": "Eastham"}, start=start)
    avoid = plan_ltl(m, "F(a) & G(!b)", {"a": "Eastham", "b": "Middleton"}, start=start)
    assert "b" in {s for t in free.trace for s in t} or free.length_m <= avoid.length_m
    assert all("b" not in t for t in avoid.trace)
    assert avoid.length_m >= free.length_m
    areas = _areas(m, avoid)
    pts = [(w.lat, w.lon) for w in avoid.waypoints]
    assert check_route(parse("G(!b)"), {"b": areas["b"]}, start, pts, step_m=5).ok


def test_record_and_geojson(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan-ltl", "F(b & F(a)) & G(!c)", "--map", "liechtenstein",
                 "--bind", "a=Vaduz", "--bind", "b=Schaan", "--bind", "c=Triesen",
                 "--start", "47.2384,9.5581", "--json"]) == 0  # fmt: skip
    rec = json.loads(capsys.readouterr().out)
    assert list(rec) == [
        "status", "utterance", "lifted", "propositions", "start", "waypoints", "length_m",
        "accept_radius_m", "clearance_m", "min_clearance_m", "planner", "stats", "timing_s",
        "explanation", "areas", "map",
    ]  # fmt: skip
    assert [(a["role"], a["name"]) for a in rec["areas"]] == [("avoid", "Triesen")]
    assert rec["map"] == "liechtenstein"
    assert rec["status"] == "ok" and rec["lifted"] == "F(b & F(a)) & G(!c)"
    assert rec["propositions"]["a"]["features"][0]["name"] == "Vaduz"
    assert rec["waypoints"][-1]["labels"] == ["a"]
    assert set(rec["waypoints"][0]) == {
        "lat",
        "lon",
        "name",
        "osm_type",
        "osm_id",
        "level",
        "labels",
    }
    assert "Schaan (city; b)" in rec["explanation"] and "Vaduz (city; a)" in rec["explanation"]
    pts = [(rec["start"]["lat"], rec["start"]["lon"])] + [
        (w["lat"], w["lon"]) for w in rec["waypoints"]
    ]
    length = sum(float(haversine_m(*a, *b)) for a, b in itertools.pairwise(pts))
    assert abs(length - rec["length_m"]) < 1.0


def test_osm_reference_binding_and_start_already_done() -> None:
    m = toy_map(40, seed=3, cities=CITIES)
    by_ref = plan_ltl(m, "F(a)", {"a": "osm:relation/9002"}, start=unit(0.1, 0.5))
    by_name = plan_ltl(m, "F(a)", {"a": "eastham"}, start=unit(0.1, 0.5))
    assert by_ref.waypoints == by_name.waypoints
    here = plan_ltl(m, "F(a)", {"a": "Eastham"}, start=unit(0.8, 0.5))
    assert here.waypoints == () and here.length_m == 0.0


def _stops_in(areas: list[Area], point: tuple[float, float], accept_m: float) -> bool:
    """Whether a flight that stops at ``point`` stops in one of ``areas``."""
    import shapely

    here = shapely.Point(point[1], point[0])
    return any(
        a.geometry.covers(here)
        if a.geometry.geom_type != "Point"
        else float(haversine_m(a.lat, a.lon, *point)) <= accept_m
        for a in areas
    )


def _brute_force(hmap, formula, areas, start, accept_m):  # type: ignore[no-untyped-def]
    """Shortest start → simple landmark path the checker accepts that stops in the goal ``a``.

    The paper's templates all end at ``a``; a path that clips a corner of it and
    stops outside is not one the planner flies (it would stop outside the place).
    """
    lm = hmap.landmarks
    n = len(lm)
    adj: list[list[int]] = [[] for _ in range(n)]
    for i, j in lm.edges:
        adj[int(i)].append(int(j))
        adj[int(j)].append(int(i))
    f = parse(formula)
    best = np.inf
    pts = [(float(lm.lat[i]), float(lm.lon[i])) for i in range(n)]

    def dfs(path: list[int], length: float) -> None:
        nonlocal best
        if length >= best:
            return
        flown = [pts[v] for v in path]
        if check_route(f, areas, start, flown, accept_m=accept_m, step_m=200).ok and _stops_in(
            areas["a"], flown[-1], accept_m
        ):
            best = length
            return
        for w in adj[path[-1]]:
            if w not in path:
                dfs([*path, w], length + float(haversine_m(*pts[path[-1]], *pts[w])))

    for v in range(n):
        dfs([v], float(haversine_m(*start, *pts[v])))
    return best


FOUND: list[bool] = []

_fast = settings(
    max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True
)


@_fast
@given(
    seed=st.integers(0, 10_000),
    template=st.sampled_from(TEMPLATES),
    towns=st.permutations(TOWNS),
    sx=st.floats(0.02, 0.98),
    sy=st.floats(0.02, 0.98),
)
def test_exact_never_longer_than_brute_force(
    seed: int, template: str, towns: list[str], sx: float, sy: float
) -> None:
    m = toy_map(7, seed=seed, cities=CITIES, points=POINTS)
    binds = dict(zip("abcd", towns, strict=False))
    start = unit(sx, sy)
    try:
        plan = plan_ltl(m, template, binds, start=start, accept_m=400)
    except UnreachableError:
        plan = None
    used = propositions(parse(template))
    areas: dict[str, list[Area]] = {p: [] for p in used}
    for p in used:
        for level in ("city", "landmark"):
            lv = m.levels[level]
            for i in np.flatnonzero(np.asarray(lv.names) == binds[p]):
                areas[p].append(Area(lv.geometry[i], float(lv.lat[i]), float(lv.lon[i])))
    best = _brute_force(m, template, areas, start, 400)
    FOUND.append(best < np.inf)
    if plan is None:
        assert best == np.inf
    else:
        assert plan.length_m <= best + 1e-6
        if best < np.inf and plan.waypoints:  # it stops in the place it was sent to
            last = plan.waypoints[-1]
            assert _stops_in(areas["a"], (last.lat, last.lon), 400)


@settings(max_examples=25, deadline=None, derandomize=True)
@given(
    seed=st.integers(0, 10_000),
    cities=town_boxes(),
    template=st.sampled_from(TEMPLATES),
    towns=st.permutations(TOWNS),
    sx=st.floats(0.02, 0.98),
    sy=st.floats(0.02, 0.98),
)
def test_every_plan_passes_a_finer_check(
    seed: int,
    cities: tuple[tuple[str, tuple[float, float, float, float]], ...],
    template: str,
    towns: list[str],
    sx: float,
    sy: float,
) -> None:
    m = toy_map(60, seed=seed, cities=cities, points=POINTS)
    binds = dict(zip("abcd", towns, strict=False))
    start = unit(sx, sy)
    try:
        plan = plan_ltl(m, template, binds, start=start, accept_m=300)
    except UnreachableError:
        return
    pts = [(w.lat, w.lon) for w in plan.waypoints]
    res = check_route(parse(template), _areas(m, plan), start, pts, accept_m=300, step_m=2)
    assert res.ok


def test_brute_force_found_plans() -> None:
    # the comparison above must not pass vacuously (every case unreachable)
    if FOUND:
        assert sum(FOUND) >= len(FOUND) // 3


def test_geojson_follows_the_waypoints() -> None:
    m = toy_map(60, seed=4, cities=CITIES)
    plan = plan_ltl(m, "F(b & F(a))", {"a": "Eastham", "b": "Middleton"}, start=unit(0.1, 0.1))
    gj = geojson_dict(plan.to_dict())
    assert gj["type"] == "FeatureCollection"
    line = gj["features"][0]["geometry"]
    assert line["type"] == "LineString"
    assert line["coordinates"][0] == [plan.start[1], plan.start[0]]
    assert line["coordinates"][1:] == [[w.lon, w.lat] for w in plan.waypoints]
    points = [f for f in gj["features"] if f["properties"].get("role") == "waypoint"]
    assert [p["properties"]["order"] for p in points] == list(range(1, len(plan.waypoints) + 1))
    assert points[-1]["properties"]["labels"] == ["a"]
    json.dumps(gj)  # serialisable


def test_a_proposition_with_many_point_features() -> None:
    # twelve kiosks: more regions than the one-by-one path handles, so the bulk R-tree
    # query labels the edges; every kiosk must be avoided by 250 m on the way to Eastham
    rng = np.random.default_rng(7)
    kiosks = tuple(("Kiosk", float(x), float(y)) for x, y in rng.random((12, 2)) * [0.5, 1.0])
    m = toy_map(150, seed=7, cities=CITIES, points=kiosks)
    start = unit(0.02, 0.5)
    plan = plan_ltl(m, "F(a) & G(!b)", {"a": "Eastham", "b": "Kiosk"}, start=start, accept_m=250)
    areas = _areas(m, plan)
    assert len(areas["b"]) == 12
    pts = [(w.lat, w.lon) for w in plan.waypoints]
    assert check_route(parse("G(!b)"), {"b": areas["b"]}, start, pts, accept_m=250, step_m=2).ok
    free = plan_ltl(m, "F(a)", {"a": "Eastham"}, start=start)
    assert plan.length_m >= free.length_m


@pytest.mark.slow
@pytest.mark.parametrize("planner", ["exact", "a-s"])
def test_the_flight_stops_in_the_town_it_was_sent_to(planner: str) -> None:
    # from Scituate the shortest path clipped a corner of Central Falls and stopped at a
    # cemetery in Lincoln, just outside it
    from navchat.maps.store import open_map

    m = open_map("providence-80km", progress=False)
    plan = plan_ltl(m, "F(a)", {"a": "central falls"}, start="Scituate, RI", planner=planner)
    assert "a" in plan.waypoints[-1].labels


@pytest.mark.parametrize("planner", ["exact", "a-s"])
@pytest.mark.parametrize(
    ("town", "start"), [("Eschen", (47.19552, 9.58301)), ("Mauren", (47.22764, 9.56076))]
)
def test_the_first_segment_does_not_stop_just_past_the_town(
    planner: str, town: str, start: tuple[float, float]
) -> None:
    # from 400 m outside the town the nearest start moves crossed a corner of it and
    # stopped outside: F(a) was done, but the robot was not in the town it was sent to
    from navchat.maps.store import open_map

    m = open_map("liechtenstein", progress=False)
    plan = plan_ltl(m, "F(a)", {"a": town}, start=start, planner=planner)
    assert "a" in plan.waypoints[-1].labels
