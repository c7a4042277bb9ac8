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
