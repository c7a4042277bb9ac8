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


def test_html_embeds_picture_and_escapes_text(
    liechtenstein: HierarchicalMap, tmp_path: Path
) -> None:
    out = render_plan(_record(liechtenstein), liechtenstein, tmp_path / "plan.html")
    page = out.read_text(encoding="utf-8")
    assert "data:image/png;base64," in page
    assert "Schaan &amp; Co" in page and "&lt;Vaduz&gt;" in page
    assert "OpenStreetMap contributors" in page


def test_unknown_extension_and_failed_plan_are_bad_input(
    liechtenstein: HierarchicalMap, tmp_path: Path
) -> None:
    with pytest.raises(BadInputError, match=r"\.png or \.html"):
        render_plan(_record(liechtenstein), liechtenstein, tmp_path / "plan.svg")
    with pytest.raises(BadInputError):
        render_plan({"status": "error"}, liechtenstein, tmp_path / "plan.png")
