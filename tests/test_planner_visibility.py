"""Exact's flight: the shortest over its candidate corners with the same trace, never longer."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from planner_toy import toy_map, unit

from navchat.ltl.formula import parse
from navchat.maps.hmap import haversine_m
from navchat.planner.check import check_route
from navchat.planner.core import areas_of, plan_ltl
from navchat.planner.task import prepare
from navchat.planner.thin import thin_route
from navchat.planner.visibility import visibility_route

# Eastham lies beyond Middleton, which the robot must keep out of: the shortest flight bends
# around one of Middleton's corners, wherever the graph path happens to run.
CITIES = (
    ("Westville", (0.0, 0.0, 0.3, 1.0)),
    ("Middleton", (0.4, 0.25, 0.6, 0.75)),
    ("Eastham", (0.8, 0.3, 1.0, 0.7)),
)
START = unit(0.1, 0.5)
FORMULAS = ("F(a) & G(!b)", "F(c & F(a)) & G(!b)")
BINDS = {"a": "Eastham", "b": "Middleton", "c": "Westville"}


def _length(start: tuple[float, float], pts: list[tuple[float, float]]) -> float:
    lat = np.asarray([start[0], *(p[0] for p in pts)])
    lon = np.asarray([start[1], *(p[1] for p in pts)])
    return float(haversine_m(lat[:-1], lon[:-1], lat[1:], lon[1:]).sum())


@pytest.mark.parametrize("formula", FORMULAS)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_exact_flies_the_shortest_route_through_landmarks_with_its_trace(
    formula: str, seed: int
) -> None:
    # no clearance: the checker then reads the same places as the planner, to the metre
    m = toy_map(28, seed=seed, cities=CITIES)
    plan = plan_ltl(m, formula, BINDS, start=START, accept_m=300, clearance_m=0)
    task = prepare(m, formula, BINDS, start=START, accept_m=300, clearance_m=0)
    areas = areas_of({p: task.bound[p] for p in task.props}, m)
    lm = m.landmarks
    spots = [(float(lm.lat[i]), float(lm.lon[i])) for i in range(len(lm))]
    # every flight with at most two corners through the map's landmarks, judged by the
    # independent checker: none with the same trace is shorter than the planned one
    best = np.inf
    for k in (1, 2):
        for pts in itertools.product(spots, repeat=k):
            if _length(START, list(pts)) >= best:
                continue
            res = check_route(parse(formula), areas, START, list(pts), accept_m=300)
            if res.ok and tuple(tuple(sorted(s)) for s in res.trace) == plan.trace:
                best = res.length_m
    assert np.isfinite(best)
    assert plan.length_m <= best + 1e-6


def test_the_flight_is_never_longer_than_thinning_its_graph_path() -> None:
    # on this map the graph path runs along the wrong side of Middleton: the best
    # shortcuts over its own waypoints fly 9.3 km, bending at Middleton's corner 8.3 km
    m = toy_map(120, seed=0, cities=CITIES)
    for formula in FORMULAS:
        full = plan_ltl(m, formula, BINDS, start=START, accept_m=300, thin=False)
        plan = plan_ltl(m, formula, BINDS, start=START, accept_m=300)
        task = prepare(m, formula, BINDS, start=START, accept_m=300)
        lat = np.asarray([w.lat for w in full.waypoints])
        lon = np.asarray([w.lon for w in full.waypoints])
        keep = thin_route(task.regions, START, lat, lon)
        thinned = _length(START, [(lat[i], lon[i]) for i in keep])
        assert plan.length_m < thinned - 500
        assert plan.trace == full.trace
        assert plan.planner == "exact" and plan.stats["thin_fallback"] == 0


def test_a_route_the_search_cannot_improve_is_returned_as_it_is() -> None:
    m = toy_map(60, seed=4, cities=CITIES)
    task = prepare(m, "F(a) & G(!b)", BINDS, start=START, accept_m=300)
    plan = plan_ltl(m, "F(a) & G(!b)", BINDS, start=START, accept_m=300)
    lm = m.landmarks
    nodes = [int(np.flatnonzero((lm.lat == w.lat) & (lm.lon == w.lon))[0]) for w in plan.waypoints]
    assert visibility_route(lm, task.regions, START, nodes) == nodes
    assert visibility_route(lm, task.regions, START, []) == []


@pytest.mark.slow
def test_exact_never_flies_longer_than_a_paper_configuration_on_the_80km_twin() -> None:
    # issue #13: with the corner moves before the search, exact flew 1.8-3.6 m longer than
    # na-s on 6 of the 112 tasks (Wrentham or Bedford via Cumberland, avoiding Pawtucket)
    from navchat.maps.store import open_map
    from navchat.planner.suite import _fits, load_tasks

    m = open_map("providence-80km", progress=False)
    tasks = [t for t in load_tasks() if _fits(m, t)]
    assert len(tasks) == 112
    longer = []
    for k, t in enumerate(tasks):
        exact = plan_ltl(m, t.formula, t.bindings).length_m
        paper = {p: plan_ltl(m, t.formula, t.bindings, planner=p).length_m for p in ("a-s", "na-s")}
        if exact > min(paper.values()) + 1e-6:
            longer.append((k, t.bindings, exact, paper))
    assert longer == []


@pytest.mark.parametrize("k", [1, 16, 200])
def test_the_landmarks_around_the_end_are_the_nearest_of_its_letter(k: int) -> None:
    # read from a growing window, they must be those a ranking of every landmark gives
    from navchat.planner.labels import level_mask
    from navchat.planner.nearby import smallest
    from navchat.planner.visibility import _near_end

    m = toy_map(80, seed=0, cities=CITIES)
    task = prepare(m, FORMULAS[1], BINDS, START, 50.0, 0.0)
    lm = m.landmarks
    mask = level_mask(lm, task.regions)
    lat, lon = np.asarray(lm.lat, float), np.asarray(lm.lon, float)
    for end in np.random.default_rng(0).integers(len(lm), size=40):
        same = np.flatnonzero(mask == mask[end])
        dx = (lon[same] - lon[end]) * np.cos(np.radians(lat[end]))
        d = (lat[same] - lat[end]) ** 2 + dx**2
        assert _near_end(lm, mask, int(end), k).tolist() == same[smallest(d, k)].tolist()
