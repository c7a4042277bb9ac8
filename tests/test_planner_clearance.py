"""Clearance: routes keep their distance from places the formula forbids, and only then."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from planner_toy import POINTS, TOWNS, town_boxes, toy_map, unit

from navchat.cli import main
from navchat.errors import UnreachableError
from navchat.ltl.formula import PAPER_TEMPLATES, parse, to_str
from navchat.maps.hmap import HierarchicalMap
from navchat.planner.check import Area, check_route
from navchat.planner.clearance import near_formula, polarities
from navchat.planner.core import plan_ltl

PLANS: list[float] = []  # smallest clearance of every random plan that had to keep one


def _areas(hmap: HierarchicalMap, plan) -> dict[str, list[Area]]:  # type: ignore[no-untyped-def]
    out: dict[str, list[Area]] = {}
    for p, info in plan.propositions.items():
        out[p] = []
        for f in info["features"]:
            lv = hmap.levels[f["level"]]
            i = int(np.flatnonzero(lv.osm_id == f["osm_id"])[0])
            out[p].append(Area(lv.geometry[i], f["lat"], f["lon"]))
    return out


def _metres_to(hmap: HierarchicalMap, name: str, lat: float, lon: float) -> float:
    """Distance in metres (local plane) from a point to a city of the toy map."""
    lv = hmap.levels["city"]
    geom = lv.geometry[lv.names.index(name)]
    s = np.array([np.cos(np.radians(lat)), 1.0]) * 111_195.0
    return float(shapely.distance(shapely.Point(lon * s[0], lat * s[1]),
                                  shapely.transform(geom, lambda c: c * s)))  # fmt: skip


def test_negative_occurrences_read_the_dilated_place() -> None:
    # purely avoided places keep their name (their regions are dilated)
    f, near = near_formula(parse("(!c U b) & F(b & F(a)) & G(!d)"))
    assert to_str(f) == "(!c U b) & F(b & F(a)) & G(!d)"
    assert near == {"c": "c", "d": "d"}
    # a place avoided until b and then reached gets a dilated twin for the avoiding
    f, near = near_formula(parse("(!a U b) & F(a)"))
    assert to_str(f) == "(!a_near U b) & F(a)"
    assert near == {"a_near": "a"}
    assert polarities(parse("a <-> b")) == {"a": {1, -1}, "b": {1, -1}}
    assert polarities(parse("c -> F(d)")) == {"c": {-1}, "d": {1}}


def test_the_route_keeps_the_clearance_from_an_avoided_town() -> None:
    m = toy_map(300, seed=3)
    binds = {"a": "Eastham", "b": "Middleton"}
    start = unit(0.05, 0.5)
    tight = plan_ltl(m, "F(a) & G(!b)", binds, start=start, clearance_m=0)
    wide = plan_ltl(m, "F(a) & G(!b)", binds, start=start, clearance_m=400)
    assert tight.min_clearance_m is not None and tight.min_clearance_m < 400
    assert wide.min_clearance_m is not None and wide.min_clearance_m >= 400 * 0.98
    assert wide.length_m > tight.length_m  # the detour the clearance costs
    rec = wide.to_dict()
    assert rec["clearance_m"] == 400 and rec["min_clearance_m"] == wide.min_clearance_m
    assert "at least 400 m" in wide.explanation and "Middleton" in wide.explanation
    # a finer, independent check of the flown route: every sample at least 400 m away
    pts = [(w.lat, w.lon) for w in wide.waypoints]
    res = check_route(parse("F(a) & G(!b)"), _areas(m, wide), start, pts, step_m=2,
                      clearance_m=400)  # fmt: skip
    assert res.ok and res.min_clearance_m == pytest.approx(wide.min_clearance_m, abs=1.0)
    for (a_lat, a_lon), (b_lat, b_lon) in zip([start, *pts[:-1]], pts, strict=True):
        for t in np.linspace(0, 1, 200):
            la, lo = a_lat + t * (b_lat - a_lat), a_lon + t * (b_lon - a_lon)
            assert _metres_to(m, "Middleton", la, lo) >= 400 * 0.98


def test_the_checker_rejects_a_route_that_grazes_a_forbidden_place() -> None:
    m = toy_map(30, seed=1)
    lv = m.levels["city"]
    mid, east = lv.names.index("Middleton"), lv.names.index("Eastham")
    areas = {
        "a": [Area(lv.geometry[east], float(lv.lat[east]), float(lv.lon[east]))],
        "b": [Area(lv.geometry[mid], float(lv.lat[mid]), float(lv.lon[mid]))],
    }
    # Middleton spans y 0.3..0.7: pass 0.001 (about 11 m) below it, then go into Eastham
    below = unit(0.5, 0.3 - 0.001)
    route = [below, unit(0.8, 0.29)]
    start = unit(0.05, 0.29)
    f = parse("F(a) & G(!b)")
    graze = check_route(f, areas, start, route, clearance_m=25)
    assert graze.formula_ok and not graze.ok
    assert graze.min_clearance_m == pytest.approx(11.1, abs=0.5)
    assert check_route(f, areas, start, route, clearance_m=5).ok
    # avoiding b only until a: grazing b after reaching a is fine
    back = [*route, unit(0.5, 0.3 - 0.001)]
    assert not check_route(parse("F(a) & G(!b)"), areas, start, back, clearance_m=25).ok
    until = check_route(parse("(!b U a) & F(a)"), areas, unit(0.8, 0.29), back[1:],
                        clearance_m=25)  # fmt: skip
    assert until.ok


def test_a_goal_within_the_clearance_says_so_and_a_smaller_one_is_honoured(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # a viewpoint 3 m south of Middleton: every route to it comes within 25 m of the town
    m = toy_map(80, seed=4, points=(("Lookout", 0.52, 0.3 - 0.00027),))
    binds = {"a": "Lookout", "b": "Middleton"}
    start = unit(0.05, 0.1)
    with pytest.raises(UnreachableError, match=r"keeps 25 m.*within 25 m.*--clearance-m"):
        plan_ltl(m, "F(a) & G(!b)", binds, start=start)
    plan = plan_ltl(m, "F(a) & G(!b)", binds, start=start, clearance_m=0)
    assert plan.min_clearance_m is not None and plan.min_clearance_m < 25
    # the command line: exit 1 with the reason; the same task with --clearance-m 0 plans
    bundle = tmp_path / "toy"
    from navchat.maps.bundle import save_bundle

    save_bundle(m, bundle)
    args = ["plan-ltl", "F(a) & G(!b)", "--map", str(bundle), "--bind", "a=Lookout",
            "--bind", "b=Middleton", "--start", f"{start[0]},{start[1]}", "--json"]  # fmt: skip
    assert main(args) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["error"]["code"] == "unreachable" and "clearance" in out["error"]["message"]
    assert main([*args, "--clearance-m", "0"]) == 0
    assert json.loads(capsys.readouterr().out)["clearance_m"] == 0


def test_the_clearance_suggested_plans() -> None:
    # the viewpoint is 3 m from Middleton: the old advice, the closest approach without a
    # clearance (3.0 m), does not plan; the advice is the largest clearance that does (to 5 %)
    m = toy_map(80, seed=4, points=(("Lookout", 0.52, 0.3 - 0.00027),))
    binds = {"a": "Lookout", "b": "Middleton"}
    start = unit(0.05, 0.1)
    with pytest.raises(UnreachableError) as info:
        plan_ltl(m, "F(a) & G(!b)", binds, start=start, clearance_m=40)
    found = re.search(r"a clearance of (\d+) m plans \(--clearance-m (\d+)\)", info.value.message)
    assert found is not None and found.group(1) == found.group(2)
    most = int(found.group(1))
    plan = plan_ltl(m, "F(a) & G(!b)", binds, start=start, clearance_m=most)
    assert plan.min_clearance_m is not None and plan.min_clearance_m >= 0.98 * most
    with pytest.raises(UnreachableError):
        plan_ltl(m, "F(a) & G(!b)", binds, start=start, clearance_m=most + max(2, most // 10))


def test_avoid_until_then_reach_keeps_clearance_only_while_avoiding() -> None:
    m = toy_map(300, seed=6)
    binds = {"a": "Middleton", "b": "Eastham"}
    plan = plan_ltl(m, "(!a U b) & F(a)", binds, start=unit(0.05, 0.5), clearance_m=300)
    # the route reaches Middleton (a) after Eastham (b), but keeps 300 m from it before
    assert plan.trace[-1] == ("a",) and ("b",) in plan.trace
    assert plan.min_clearance_m is not None and plan.min_clearance_m >= 300 * 0.98
    assert set(plan.propositions) == {"a", "b"}  # the dilated twin stays internal
    assert all(set(w.labels) <= {"a", "b"} for w in plan.waypoints)


@settings(
    max_examples=30, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(
    seed=st.integers(0, 10_000),
    cities=town_boxes(),
    template=st.sampled_from(list(PAPER_TEMPLATES)),
    towns=st.permutations(TOWNS),
    planner=st.sampled_from(["exact", "a-s"]),
)
def test_every_random_plan_keeps_its_clearance(
    seed: int,
    cities: tuple[tuple[str, tuple[float, float, float, float]], ...],
    template: str,
    towns: list[str],
    planner: str,
) -> None:
    m = toy_map(150, seed=seed, cities=cities, points=POINTS)
    binds = dict(zip("abcd", towns, strict=False))
    try:
        plan = plan_ltl(m, template, binds, start=unit(0.5, 0.5), accept_m=300,
                        clearance_m=150, planner=planner)  # fmt: skip
    except UnreachableError:
        return
    pts = [(w.lat, w.lon) for w in plan.waypoints]
    res = check_route(parse(template), _areas(m, plan), unit(0.5, 0.5), pts, accept_m=300,
                      step_m=2, clearance_m=150)  # fmt: skip
    assert res.ok
    if res.min_clearance_m is not None:
        PLANS.append(res.min_clearance_m)


def test_random_clearance_cases_were_planned() -> None:
    if PLANS:  # the property above must not pass vacuously
        assert len(PLANS) >= 8
        assert min(PLANS) >= 150 * 0.98


@pytest.mark.parametrize("value", [True, float("inf"), float("nan"), -1.0, "25"])
def test_a_clearance_that_is_not_a_finite_distance_is_refused(value: object) -> None:
    from navchat.errors import BadInputError
    from navchat.planner.options import PlanOptions

    with pytest.raises(BadInputError, match="finite number of metres, zero or more"):
        PlanOptions(clearance_m=value)  # type: ignore[arg-type]
