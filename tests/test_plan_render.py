"""Pictures of a plan: a PNG a person can look at, and a self-contained HTML page."""

from pathlib import Path

import pytest

from navchat.errors import BadInputError
from navchat.maps.hmap import HierarchicalMap
from navchat.output.render import render_plan


def _record(hmap: HierarchicalMap) -> dict:
    cities = hmap.level("city")
    schaan, vaduz = cities.names.index("Schaan"), cities.names.index("Vaduz")
    return {
        "status": "ok",
        "utterance": "go to Schaan and never enter Vaduz",
        "lifted": "F(a) & G(!b)",
        "start": {"lat": 47.12, "lon": 9.52},
        "waypoints": [
            {
                "lat": float(cities.lat[schaan]),
                "lon": float(cities.lon[schaan]),
                "name": "Schaan & Co",
            }
        ],
        "length_m": 6000.0,
        "explanation": "Went north around <Vaduz>.",
        "propositions": {
            "a": {"expression": "Schaan", "features": [cities.feature(schaan).to_dict()]},
            "b": {"expression": "Vaduz", "features": [cities.feature(vaduz).to_dict()]},
        },
    }


def test_png_is_a_real_picture(liechtenstein: HierarchicalMap, tmp_path: Path) -> None:
    out = render_plan(_record(liechtenstein), liechtenstein, tmp_path / "plan.png")
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(data) > 20_000  # a drawn map, not an empty canvas


def test_html_is_an_offline_pan_and_zoom_map_with_escaped_text(
    liechtenstein: HierarchicalMap, tmp_path: Path
) -> None:
    import re

    out = render_plan(_record(liechtenstein), liechtenstein, tmp_path / "plan.html")
    page = out.read_text(encoding="utf-8")
    assert "<svg id='map'" in page and "viewBox='0 0 " in page
    assert "addEventListener('wheel'" in page and "pointermove" in page  # zoom and pan
    # Nothing is fetched: no script, style, image or tile from anywhere.
    assert not re.search(r"(src|href)\s*=\s*['\"]?(https?:)?//", page)
    assert 'fill="url(#hatch)"' in page  # Vaduz, avoided, hatched
    assert "Schaan &amp; Co" in page and "&lt;Vaduz&gt;" in page
    assert "b  avoid: Vaduz" in page and "— &quot;Vaduz&quot;" in page
    assert ">1</text>" in page  # the numbered waypoint
    assert "OpenStreetMap contributors" in page and " km</text>" in page  # attribution, scale


def test_unknown_extension_and_failed_plan_are_bad_input(
    liechtenstein: HierarchicalMap, tmp_path: Path
) -> None:
    with pytest.raises(BadInputError, match=r"\.png or \.html"):
        render_plan(_record(liechtenstein), liechtenstein, tmp_path / "plan.svg")
    with pytest.raises(BadInputError):
        render_plan({"status": "error"}, liechtenstein, tmp_path / "plan.png")


def _pixels_near(png: Path, hex_colour: str, tol: float = 0.06) -> int:
    import matplotlib.image
    import numpy as np

    img = matplotlib.image.imread(png)[..., :3]
    rgb = np.array([int(hex_colour[i : i + 2], 16) / 255 for i in (1, 3, 5)])
    return int((np.abs(img - rgb).max(axis=2) < tol).sum())


def test_goal_is_green_avoided_area_red_and_goal_area_in_frame(
    liechtenstein: HierarchicalMap, tmp_path: Path
) -> None:
    from navchat.output.plan_picture import goal_geometries, roles_of, view_box
    from navchat.output.render import _AVOID, _GOAL

    record = _record(liechtenstein)
    assert roles_of(record["lifted"]) == {"a": "goal", "b": "avoid"}
    out = render_plan(record, liechtenstein, tmp_path / "plan.png")
    assert _pixels_near(out, _GOAL[0]) > 200  # Schaan's outline, green
    assert _pixels_near(out, _AVOID) > 200  # Vaduz's outline and hatching, red
    (schaan,) = goal_geometries(record, liechtenstein)
    box = view_box([(47.12, 9.52, "start")], [schaan])
    assert box[0] < schaan.bounds[0] and box[2] > schaan.bounds[2]  # the whole goal area
    assert box[1] < schaan.bounds[1] and box[3] > schaan.bounds[3]


def test_legend_names_the_chosen_feature_and_quotes_the_user() -> None:
    from navchat.output.plan_picture import legend_label, nice_length_m

    prop = {
        "expression": "the big town",
        "level": "city",
        "features": [{"name": "Vaduz", "level": "city"}],
    }
    assert legend_label("b", "avoid", prop) == 'b  avoid: Vaduz (city) — "the big town"'
    assert [nice_length_m(m) for m in (7.0, 480.0, 12_000.0)] == [5.0, 200.0, 10_000.0]


def test_clearance_band_is_drawn_only_when_the_record_has_one(
    liechtenstein: HierarchicalMap, tmp_path: Path
) -> None:
    from navchat.output.render import _AVOID

    plain = render_plan(_record(liechtenstein), liechtenstein, tmp_path / "a.png")
    banded = {**_record(liechtenstein), "clearance_m": 400.0}
    band = render_plan(banded, liechtenstein, tmp_path / "b.png")
    assert _pixels_near(band, _AVOID) > _pixels_near(plain, _AVOID) + 100


def test_frame_is_never_a_sliver() -> None:
    import math

    from navchat.output.plan_picture import view_box

    x0, y0, x1, y1 = view_box([(47.0, 9.5, "start"), (47.3, 9.5, "goal")], [])
    ground_w = (x1 - x0) * math.cos(math.radians((y0 + y1) / 2))
    assert ground_w >= 0.75 * (y1 - y0) - 1e-9
    assert y0 < 47.0 and y1 > 47.3  # both ends in frame


def test_close_up_of_the_closest_approach_agrees_with_the_checker(
    liechtenstein: HierarchicalMap, tmp_path: Path
) -> None:
    from navchat.output.plan_picture import closest_approach
    from navchat.planner.core import plan_ltl

    plan = plan_ltl(liechtenstein, "F(a) & G(!b)", {"a": "Balzers", "b": "Vaduz"},
                    start="Schaan")  # fmt: skip
    record = {**plan.to_dict(), "status": "ok"}
    near = closest_approach(record, liechtenstein)
    assert near is not None
    letter, _, _, _, metres = near
    assert letter == "b"
    # the picture's own measure (route polyline to Vaduz) is the checker's, to a metre
    assert plan.min_clearance_m is not None
    assert abs(metres - plan.min_clearance_m) < 1.0
    assert metres >= 0.98 * 25.0
    assert render_plan(record, liechtenstein, tmp_path / "c.png").stat().st_size > 10_000


def test_a_close_up_only_zooms_in_and_the_page_draws_the_band_too(
    liechtenstein: HierarchicalMap, tmp_path: Path
) -> None:
    from navchat.output.plan_picture import (
        close_up_half_m,
        closest_approach,
        goal_geometries,
        metres_to_degrees,
        view_box,
    )
    from navchat.output.records import route_points
    from navchat.planner.core import plan_ltl

    def window_and_view(record: dict) -> tuple[float | None, float]:
        near = closest_approach(record, liechtenstein)
        assert near is not None
        box = view_box(route_points(record), goal_geometries(record, liechtenstein))
        dx, dy = metres_to_degrees((box[1] + box[3]) / 2)
        view_m = min((box[2] - box[0]) / dx, (box[3] - box[1]) / dy)
        return close_up_half_m(float(record["clearance_m"]), near[4], view_m), view_m

    plan = plan_ltl(liechtenstein, "F(a) & G(!b)", {"a": "Balzers", "b": "Vaduz"},
                    start="Schaan")  # fmt: skip
    close = {**plan.to_dict(), "status": "ok"}
    half, view_m = window_and_view(close)
    assert half is not None and 2 * half <= view_m / 3  # a route that hugs the band: zoomed in
    # Passing Balzers kilometres away: a window holding that much would show less than
    # the map itself, so there is none (the map marks the approach).
    far_plan = plan_ltl(liechtenstein, "F(a) & G(!b)", {"a": "Schaan", "b": "Balzers"},
                        start="Vaduz")  # fmt: skip
    far = {**far_plan.to_dict(), "status": "ok"}
    assert window_and_view(far)[0] is None
    assert render_plan(far, liechtenstein, tmp_path / "far.png").stat().st_size > 10_000
    # The pan-and-zoom page draws the clearance band as the PNG does.
    page = render_plan(close, liechtenstein, tmp_path / "c.html").read_text(encoding="utf-8")
    assert "clearance band, 25 m" in page and "stroke-dasharray" in page
    plain = render_plan(_record(liechtenstein), liechtenstein, tmp_path / "p.html")
    assert "clearance band" not in plain.read_text(encoding="utf-8")
