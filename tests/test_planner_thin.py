"""Waypoint thinning: same trace, the shortest such route, fewer waypoints, a way to turn it off."""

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
from navchat.ltl.dfa import to_dfa
from navchat.ltl.formula import PAPER_TEMPLATES, parse
from navchat.maps.hmap import HierarchicalMap, haversine_m
from navchat.planner.bind import resolve
from navchat.planner.check import Area, check_route
from navchat.planner.clearance import dilate
from navchat.planner.core import plan_ltl
from navchat.planner.explain import describe_bindings
from navchat.planner.labels import region_of
from navchat.planner.task import prepare
from navchat.planner.thin import route_sequence, thin_route

TEMPLATES = list(PAPER_TEMPLATES)
CASES: list[tuple[int, int]] = []  # (waypoints before, after) of every random case planned


def _areas(hmap: HierarchicalMap, plan) -> dict[str, list[Area]]:  # type: ignore[no-untyped-def]
    out: dict[str, list[Area]] = {}
    for p, info in plan.propositions.items():
        out[p] = []
        for f in info["features"]:
            lv = hmap.levels[f["level"]]
            i = int(np.flatnonzero(lv.osm_id == f["osm_id"])[0])
            out[p].append(Area(lv.geometry[i], f["lat"], f["lon"]))
    return out


@settings(
    max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(
    seed=st.integers(0, 10_000),
    cities=town_boxes(),
    template=st.sampled_from(TEMPLATES),
    towns=st.permutations(TOWNS),
    sx=st.floats(0.02, 0.98),
    sy=st.floats(0.02, 0.98),
)
def test_thinned_plans_keep_the_trace_and_pass_the_check(
    seed: int,
    cities: tuple[tuple[str, tuple[float, float, float, float]], ...],
    template: str,
    towns: list[str],
    sx: float,
    sy: float,
) -> None:
    m = toy_map(120, seed=seed, cities=cities, points=POINTS)
    binds = dict(zip("abcd", towns, strict=False))
    start = unit(sx, sy)
    try:
        full = plan_ltl(m, template, binds, start=start, accept_m=300, thin=False)
    except UnreachableError:
        return
    thin = plan_ltl(m, template, binds, start=start, accept_m=300)
    # the thinned route itself passed the check: no fallback to the graph path
    assert thin.stats["thin_fallback"] == 0
    assert thin.stats["path_nodes"] == len(full.waypoints)
    assert thin.stats["graph_length_m"] == pytest.approx(full.length_m, abs=0.01)
    assert thin.length_m <= full.length_m + 1e-6
    assert len(thin.waypoints) <= len(full.waypoints)
    # exact's last step may fly another trace, one the formula accepts (planner/accepted.py)
    assert to_dfa(parse(template)).accepts(thin.trace)
    # never longer than the shortest shortcuts over the graph path's own waypoints (corners
    # may move to nearby landmarks, only when that shortens the route)
    if full.waypoints:
        task = prepare(m, template, binds, start=start, accept_m=300)
        lat = np.asarray([w.lat for w in full.waypoints])
        lon = np.asarray([w.lon for w in full.waypoints])
        keep = thin_route(task.regions, start, lat, lon)
        la, lo = np.r_[start[0], lat[keep]], np.r_[start[1], lon[keep]]
        assert thin.length_m <= float(haversine_m(la[:-1], lo[:-1], la[1:], lo[1:]).sum()) + 1e-6
        assert thin.waypoints[-1].labels == full.waypoints[-1].labels
    # a finer, independent check of the thinned flight
    pts = [(w.lat, w.lon) for w in thin.waypoints]
    res = check_route(parse(template), _areas(m, thin), start, pts, accept_m=300, step_m=2)
    assert res.ok
    CASES.append((len(full.waypoints), len(thin.waypoints)))


def test_random_cases_were_planned_and_thinned() -> None:
    # the property above must not pass vacuously, and thinning must do something
    if CASES:
        assert len(CASES) >= 20
        assert sum(a for a, _ in CASES) > 1.5 * sum(b for _, b in CASES)


def test_thin_route_on_a_straight_line_keeps_only_its_end() -> None:
    m = toy_map(30, seed=2)
    task = prepare(m, "F(a)", {"a": "Eastham"}, start=unit(0.05, 0.5))
    xs = np.linspace(0.15, 0.95, 9)  # none on Eastham's edge at x = 0.6
    lat = np.asarray([unit(x, 0.5)[0] for x in xs])
    lon = np.asarray([unit(x, 0.5)[1] for x in xs])
    keep = thin_route(task.regions, task.start, lat, lon)
    # the straight flight into Eastham (x >= 0.6) reads the same letters as the polyline
    assert keep == [8]
    before = route_sequence(task.regions, np.r_[task.start[0], lat], np.r_[task.start[1], lon])
    after = route_sequence(
        task.regions, np.r_[task.start[0], lat[keep]], np.r_[task.start[1], lon[keep]]
    )
    assert before == after == [0, 1]


def test_thinning_200_wiggling_waypoints_keeps_the_trace() -> None:
    m = toy_map(
        30, seed=5, cities=(("Eastham", (0.6, 0.0, 1.0, 1.0)), ("Mid", (0.3, 0.3, 0.4, 0.7)))
    )
    task = prepare(m, "F(a) & G(!b)", {"a": "Eastham", "b": "Mid"}, start=unit(0.05, 0.5))
    # 200 wiggling points over the avoided town (north of it) and down into Eastham
    t = np.linspace(0, 1, 200)
    x = 0.05 + 0.9 * t
    y = np.where(t < 0.5, 0.5 + 0.8 * t, 0.9 - (t - 0.5))
    y = np.clip(y + 0.01 * np.sin(40 * t), 0.0, 1.0)
    lat = np.asarray([unit(a, b)[0] for a, b in zip(x, y, strict=True)])
    lon = np.asarray([unit(a, b)[1] for a, b in zip(x, y, strict=True)])
    keep = thin_route(task.regions, task.start, lat, lon)
    assert len(keep) < 20
    full = route_sequence(task.regions, np.r_[task.start[0], lat], np.r_[task.start[1], lon])
    kept = route_sequence(
        task.regions, np.r_[task.start[0], lat[keep]], np.r_[task.start[1], lon[keep]]
    )
    assert kept == full


def test_a_multi_town_route_on_liechtenstein_gets_far_fewer_waypoints(
    liechtenstein: HierarchicalMap,
) -> None:
    formula = "F(a & F(b & F(c)))"
    binds = {"a": "Balzers", "b": "Schaan", "c": "Ruggell"}
    full = plan_ltl(liechtenstein, formula, binds, thin=False)
    thin = plan_ltl(liechtenstein, formula, binds)
    assert len(full.waypoints) >= 20
    assert len(thin.waypoints) * 3 <= len(full.waypoints)
    assert thin.stats["path_nodes"] == len(full.waypoints)
    assert thin.length_m <= full.length_m
    # in and out of Schaan four times on the graph path; the flight visits it twice
    assert full.trace.count(("b",)) == 5
    assert thin.trace == ((), ("b",), (), ("a",), (), ("b",), (), ("c",))
    assert f"thinned from the graph path's {len(full.waypoints)}" in thin.explanation


def test_no_thin_flag_gives_the_graph_path(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["plan-ltl", "F(b & F(a)) & G(!c)", "--map", "liechtenstein",
            "--bind", "a=Vaduz", "--bind", "b=Schaan", "--bind", "c=Triesen",
            "--start", "47.2384,9.5581", "--json"]  # fmt: skip
    assert main([*args, "--no-thin"]) == 0
    old = json.loads(capsys.readouterr().out)
    assert main(args) == 0
    new = json.loads(capsys.readouterr().out)
    assert len(old["waypoints"]) == old["stats"]["path_nodes"] == new["stats"]["path_nodes"]
    assert len(new["waypoints"]) < len(old["waypoints"])
    assert new["length_m"] <= old["length_m"]
    assert old["length_m"] == pytest.approx(old["stats"]["graph_length_m"], abs=0.01)
    assert new["waypoints"][-1] == old["waypoints"][-1]


def test_explanation_names_different_candidates_and_the_one_used() -> None:
    points = (("North Kiosk", 0.5, 0.8), ("South Kiosk", 0.5, 0.2), ("Far Kiosk", 0.95, 0.95))
    m = toy_map(120, seed=11, cities=(("Eastham", (0.8, 0.0, 1.0, 0.4)),), points=points)
    kiosks = [
        resolve(m, "North Kiosk")[0],
        resolve(m, "South Kiosk")[0],
        resolve(m, "Far Kiosk")[0],
    ]
    text = describe_bindings({"b": kiosks})
    assert "and 2 more candidates (South Kiosk, Far Kiosk)" in text
    assert "of that name" not in text
    start = unit(0.05, 0.25)
    plan = plan_ltl(m, "F(b & F(a))", {"a": "Eastham", "b": kiosks}, start=start, accept_m=300)
    # the route from the south-west to a south-eastern town uses the south kiosk
    south = kiosks[1]
    assert f"passing by South Kiosk ({south.ref}) for b" in plan.explanation
    area = Area(m.levels[south.level].geometry[south.index], south.lat, south.lon)
    pts = [(w.lat, w.lon) for w in plan.waypoints]
    assert check_route(parse("F(b)"), {"b": [area]}, start, pts, accept_m=300).ok
    same = describe_bindings({"b": [kiosks[0], kiosks[0]]})
    assert "and 1 more of that name" in same


@settings(max_examples=25, deadline=None, derandomize=True)
@given(
    seed=st.integers(0, 10_000),
    cities=town_boxes(),
    xy=st.lists(st.tuples(st.floats(0.02, 0.98), st.floats(0.02, 0.98)), min_size=2, max_size=9),
)
def test_thinning_is_the_shortest_choice_of_shortcuts(
    seed: int,
    cities: tuple[tuple[str, tuple[float, float, float, float]], ...],
    xy: list[tuple[float, float]],
) -> None:
    # every subset of waypoints that keeps the trace (read by shapely, independently) is
    # at least as long as the thinned route
    m = toy_map(10, seed=seed, cities=cities)
    lv = m.levels["city"]
    regions = [[region_of(lv, lv.names.index(t), 50)] for t in TOWNS[:3]]
    regions[1] = [dilate(regions[1][0], 300)]
    # off the towns' edges: exactly on a boundary, the two readers may disagree
    xy = [(x + 1.3e-5 * (k + 1), y + 0.7e-5 * (k + 2)) for k, (x, y) in enumerate(xy)]
    lat = np.asarray([unit(x, y)[0] for x, y in xy])
    lon = np.asarray([unit(x, y)[1] for x, y in xy])
    s_lat, s_lon = unit(0.5 + 1.1e-5, 0.5 + 0.9e-5)

    def length(idx: list[int]) -> float:
        la, lo = np.r_[s_lat, lat[idx]], np.r_[s_lon, lon[idx]]
        return float(haversine_m(la[:-1], lo[:-1], la[1:], lo[1:]).sum())

    def trace(idx: list[int]) -> list[int]:
        return route_sequence(regions, np.r_[s_lat, lat[idx]], np.r_[s_lon, lon[idx]])

    n = len(xy)
    want = trace(list(range(n)))
    keep = thin_route(regions, (s_lat, s_lon), lat, lon)
    assert keep[-1] == n - 1 and keep == sorted(set(keep))
    assert trace(keep) == want
    for r in range(n):
        for sub in itertools.combinations(range(n - 1), r):
            idx = [*sub, n - 1]
            if trace(idx) == want:
                assert length(keep) <= length(idx) + 1e-6
