"""A plan picture's close-up never hides the route it explains."""

from __future__ import annotations

import shapely

from navchat.output.plan_picture import INSET_SIZE, inset_slot


def _cell(box: tuple[float, float, float, float], slot: tuple[float, ...]) -> shapely.Polygon:
    x0, y0, x1, y1 = box
    sx, sy, w, h = slot
    return shapely.box(x0 + sx * (x1 - x0), y0 + sy * (y1 - y0),
                       x0 + (sx + w) * (x1 - x0), y0 + (sy + h) * (y1 - y0))  # fmt: skip


def test_the_close_up_stands_where_it_hides_no_waypoint() -> None:
    # "go to Bristol but stay out of Barrington and Warren" (--clearance-m 100): the
    # close-up of the approach near Bristol stood upper left, over waypoint 1 and the
    # leg from the start, because only the approach's side was considered.
    box = (-71.45, 41.62, -71.2, 41.84)
    route = [(41.826, -71.403, "start"), (41.79, -71.39, "1"), (41.69, -71.29, "2")]
    approach = (-71.292, 41.695)
    old = _cell(box, (0.02, 0.5, *INSET_SIZE))  # the side away from the approach, upper
    marks = shapely.MultiPoint([(lon, lat) for lat, lon, _ in route])
    assert old.intersects(marks)
    slot = inset_slot(box, route, approach)
    cell = _cell(box, slot)
    assert not cell.intersects(marks) and not cell.intersects(shapely.Point(approach))
    line = shapely.LineString([(lon, lat) for lat, lon, _ in route])
    assert line.intersection(cell).length < line.intersection(old).length


def test_the_legend_tells_namesakes_apart_by_their_state() -> None:
    # "stay out of Barrington and Warren": the legend said "c  avoid: Warren, Warren (city)".
    from navchat.output.plan_picture import legend_label

    prop = {"expression": "Warren", "level": "city", "features": [
        {"name": "Warren", "state": "RI"}, {"name": "Warren", "state": "MA"}]}  # fmt: skip
    assert legend_label("c", "avoid", prop) == 'c  avoid: Warren, RI; Warren, MA (city) — "Warren"'


def test_the_legend_adds_no_state_to_namesakes_in_one_state() -> None:
    # "avoid the schools": "Saint Thomas School, RI; Saint Thomas School, RI +9273 more".
    from navchat.output.plan_picture import legend_label

    prop = {"expression": "the schools", "level": "landmark", "features": [
        {"name": "Saint Thomas School", "state": "RI"},
        {"name": "Saint Thomas School", "state": "RI"}, {"name": "Ames School"}]}  # fmt: skip
    assert legend_label("b", "avoid", prop) == (
        'b  avoid: Saint Thomas School, Saint Thomas School +1 more (landmark) — "the schools"'
    )


def test_the_close_up_measures_a_point_place_as_the_checker_does(liechtenstein: object) -> None:
    # "go to Warwick and avoid the schools": the close-up said "closest approach: 92 m
    # to O'Brien Elementary School" while the plan said 42 m: the checker measures to a
    # point feature's accept disc (50 m), the picture measured to the point.
    import math

    from navchat.output.plan_picture import closest_approach

    lm = liechtenstein.landmarks  # type: ignore[attr-defined]
    i = next(j for j in range(len(lm)) if lm.names[j] and lm.geometry_at(j).geom_type == "Point")
    f = lm.feature(i)
    east = 100.0 / (111_195.0 * math.cos(math.radians(f.lat)))  # 100 m east of it
    record = {
        "status": "ok", "lifted": "F(a) & G(!b)", "accept_radius_m": 50.0,
        "start": {"lat": f.lat - 0.01, "lon": f.lon + east},
        "waypoints": [{"lat": f.lat + 0.01, "lon": f.lon + east, "name": "Goal", "labels": []}],
        "propositions": {"b": {"expression": f.name, "features": [f.to_dict()]}},
    }  # fmt: skip
    near = closest_approach(record, liechtenstein)  # type: ignore[arg-type]
    assert near is not None and abs(near[4] - 50.0) < 2.0
