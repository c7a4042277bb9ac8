"""The exact planner flies another trace when the task accepts it and it is shorter."""

from __future__ import annotations

import numpy as np
import pytest
from planner_toy import toy_map, unit

from navchat.maps.hmap import haversine_m
from navchat.planner.accepted import shortest_accepted
from navchat.planner.check import Area, check_route
from navchat.planner.task import prepare

# b in the north-west, c across the middle, a in the south-east: the line from b to a
# crosses c, which "(!c U b)" allows once b is seen and "G(!c)" never does
CITIES = (
    ("Bee", (0.05, 0.7, 0.25, 0.95)),
    ("Sea", (0.4, 0.2, 0.6, 0.8)),
    ("Ay", (0.8, 0.0, 0.95, 0.3)),
)
BINDS = {"a": "Ay", "b": "Bee", "c": "Sea"}
START = unit(0.1, 0.3)
# into b, over the top of c, into a
CORNERS = [unit(0.15, 0.8), unit(0.65, 0.9), unit(0.9, 0.1)]


def _keep(formula: str, corners: list[tuple[float, float]]) -> list[int]:
    task = prepare(toy_map(40, seed=1, cities=CITIES), formula, BINDS, start=START)
    lat = np.array([c[0] for c in corners])
    lon = np.array([c[1] for c in corners])
    return shortest_accepted(task.dfa, task.live, task.regions, task.start, lat, lon)


def _length(points: list[tuple[float, float]]) -> float:
    pts = [START, *points]
    return sum(float(haversine_m(*pts[k], *pts[k + 1])) for k in range(len(pts) - 1))


def test_the_bend_round_a_place_allowed_after_the_visit_goes() -> None:
    keep = _keep("(!c U b) & F(b & F(a))", CORNERS)
    assert keep == [0, 2]
    assert _length([CORNERS[k] for k in keep]) < _length(CORNERS) - 1000


def test_the_bend_round_a_place_forbidden_throughout_stays() -> None:
    assert _keep("F(b & F(a)) & G(!c)", CORNERS) == [0, 1, 2]


def test_the_shorter_flight_passes_the_independent_check() -> None:
    m = toy_map(40, seed=1, cities=CITIES)
    areas = {
        p: [Area(m.levels["city"].geometry[i], float(m.levels["city"].lat[i]),
                 float(m.levels["city"].lon[i]))
            for i in np.flatnonzero(np.asarray(m.levels["city"].names) == name)]
        for p, name in BINDS.items()
    }  # fmt: skip
    from navchat.ltl.formula import parse

    kept = [CORNERS[k] for k in _keep("(!c U b) & F(b & F(a))", CORNERS)]
    assert check_route(parse("(!c U b) & F(b & F(a))"), areas, START, kept, accept_m=50).ok
    assert not check_route(parse("F(b & F(a)) & G(!c)"), areas, START, kept, accept_m=50).ok


def test_a_route_the_task_does_not_accept_is_refused() -> None:
    # it never reaches a
    with pytest.raises(ValueError, match="not accepted"):
        _keep("F(b & F(a))", CORNERS[:2])


@pytest.mark.slow
@pytest.mark.parametrize(
    ("formula", "binds"),
    [
        ("(!c U b) & F(b & F(a))", {"a": "sprague", "b": "hopedale", "c": "north smithfield"}),
        ("(!c U b) & F(b & F(a)) & G(!d)",
         {"a": "warren", "b": "north smithfield", "c": "cumberland", "d": "tiverton"}),
    ],
)  # fmt: skip
def test_exact_is_not_longer_than_a_s_where_their_traces_differ(
    formula: str, binds: dict[str, str]
) -> None:
    # two generated tasks on the 80 km twin where a-s flew straight through c after b
    # and exact, keeping its trace, bent round it (64 m and 1 m longer)
    from navchat.maps.store import open_map
    from navchat.planner.core import plan_ltl

    m = open_map("providence-80km", progress=False)
    exact = plan_ltl(m, formula, binds)
    assert exact.length_m <= plan_ltl(m, formula, binds, planner="a-s").length_m + 1e-6


def test_a_route_the_last_step_cannot_read_is_flown_as_it_was(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # should the last step ever fail to read the route as accepted, the plan is still
    # the checked route of the steps before it, not a traceback
    from navchat.planner import core

    m = toy_map(40, seed=1, cities=CITIES)
    before = core.plan_ltl(m, "(!c U b) & F(b & F(a))", BINDS, start=START)

    def unread(*args: object) -> list[int]:
        msg = "the route's own flight is not accepted by the task's automaton"
        raise ValueError(msg)

    monkeypatch.setattr(core, "shortest_accepted", unread)
    plan = core.plan_ltl(m, "(!c U b) & F(b & F(a))", BINDS, start=START)
    assert plan.length_m >= before.length_m - 1e-6 and plan.waypoints
