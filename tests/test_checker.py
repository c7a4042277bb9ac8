"""The plan checker on hand-made routes: correctness as docs/contract.md defines it."""

from __future__ import annotations

import pytest
import shapely

from navchat.ltl.formula import parse
from navchat.planner.check import Area, check_route

# Two towns side by side in lon/lat: B (x 0..1) and C (x 2..3), y 0..1.
B = Area(shapely.box(0.0, 0.0, 1.0, 1.0), 0.5, 0.5)
C = Area(shapely.box(2.0, 0.0, 3.0, 1.0), 0.5, 2.5)


def test_straight_segment_through_a_town_is_seen() -> None:
    # start west of B, fly straight east through B to x=1.5: b is visited in between
    res = check_route(parse("F(b)"), {"b": [B]}, (0.5, -0.5), [(0.5, 1.5)], step_m=50_000)
    assert res.ok
    assert res.trace == [frozenset(), frozenset({"b"}), frozenset()]
    assert not check_route(parse("G(!b)"), {"b": [B]}, (0.5, -0.5), [(0.5, 1.5)]).ok


def test_order_inside_one_segment() -> None:
    # crossing C first then entering B violates !c U b; the reverse order satisfies it
    f = parse("!c U b")
    areas = {"b": [B], "c": [C]}
    assert not check_route(f, areas, (0.5, 3.5), [(0.5, 0.5)]).ok
    assert check_route(f, areas, (0.5, 1.5), [(0.5, 0.5), (0.5, 2.5)]).ok


def test_short_corner_clip_is_not_missed() -> None:
    # the segment clips B's corner for a few metres only, far below the sample step
    start, end = (1.00005, 0.99), (0.98, 1.02)
    res = check_route(parse("F(b)"), {"b": [B]}, start, [end], step_m=100_000)
    assert res.ok


def test_point_feature_accept_radius() -> None:
    p = Area(shapely.Point(10.0, 50.0), 50.0, 10.0)
    near = (50.0 + 40 / 111_195, 10.0)  # 40 m north
    far = (50.0 + 80 / 111_195, 10.0)
    assert check_route(parse("F(p)"), {"p": [p]}, far, [near], accept_m=50).ok
    assert not check_route(parse("F(p)"), {"p": [p]}, far, [far], accept_m=50).ok
    # flying past within 30 m counts as a visit even with no waypoint there
    side_a = (50.0 + 30 / 111_195, 10.0 - 0.01)
    side_b = (50.0 + 30 / 111_195, 10.0 + 0.01)
    assert check_route(parse("F(p)"), {"p": [p]}, side_a, [side_b], step_m=10_000).ok
    assert not check_route(parse("F(p)"), {"p": [p]}, side_a, [side_b], accept_m=20).ok


def test_length_and_final_position() -> None:
    res = check_route(parse("F(b)"), {"b": [B]}, (0.5, -1.0), [(0.5, 0.5)])
    assert res.ok
    assert abs(res.length_m - 166_792) < 200  # 1.5 degrees of longitude at lat 0.5
    # ending outside again is fine for F(b) but not for a goal that must hold at the end
    assert not check_route(parse("F(b & G(b))"), {"b": [B]}, (0.5, -1.0), [(0.5, 1.5)]).ok


def test_the_closest_of_many_avoided_places_is_found_nearest_first(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # 'avoid every school': the checker reads places in order of a lower bound and stops
    # when none left can be closer; it must find what reading every place finds
    import numpy as np

    from navchat.planner import check

    rng = np.random.default_rng(5)
    lon, lat = rng.uniform(-71.6, -71.2, 300), rng.uniform(41.6, 42.0, 300)
    areas = [Area(shapely.Point(x, y), float(y), float(x)) for x, y in zip(lon, lat, strict=True)]
    areas += [Area(shapely.box(x, y, x + 0.03, y + 0.02), y + 0.01, x + 0.015)
              for x, y in zip(lon[:60] + 0.01, lat[:60], strict=True)]  # fmt: skip
    tried = 0
    for f in ("G(!b)", "F(a) & G(!b)", "!b U a"):
        for _ in range(6):
            lats, lons = rng.uniform(41.6, 42.0, 3), rng.uniform(-71.6, -71.2, 3)
            route = [(float(a), float(b)) for a, b in zip(lats, lons, strict=True)]
            places = {"a": [B], "b": areas}
            res = check_route(parse(f), places, (41.8, -71.4), route, clearance_m=25.0)
            with monkeypatch.context() as m:  # no bound: every place is read
                m.setattr(check, "_lower_bounds", lambda v, *_: np.zeros(len(v)))
                every = check_route(parse(f), places, (41.8, -71.4), route, clearance_m=25.0)
            assert (res.min_clearance_m, res.closest) == (every.min_clearance_m, every.closest)
            tried += res.min_clearance_m is not None
    assert tried >= 12
