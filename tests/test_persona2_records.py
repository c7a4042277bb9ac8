"""A plan file edited by hand or cut short is refused in words (exit 2), never as a bug."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from navchat.cli import main
from navchat.errors import BadInputError
from navchat.output.exports import to_qgc_plan


def _record(area_geometry: object) -> dict:
    return {
        "status": "ok", "lifted": "F(a) & G(!b)", "start": {"lat": 41.80, "lon": -71.40},
        "waypoints": [{"lat": 41.90, "lon": -71.40, "name": "Goal", "labels": ["a"]}],
        "areas": [{"role": "avoid", "letter": "b", "name": "Barrington",
                   "geometry": area_geometry}],
    }  # fmt: skip


@pytest.mark.parametrize(
    ("geometry", "said"),
    [
        ({"type": "Polygon", "coordinates": [[[0, 0]]]}, "has no usable geometry"),
        ({"type": "Polygon", "coordinates": [[[0, 0], [1, float("nan")], [1, 1], [0, 0]]]},
         "coordinates that are not numbers"),
        ("Barrington", "has no usable geometry"),
    ],
)  # fmt: skip
def test_an_area_with_a_broken_shape_is_bad_input(geometry: object, said: str) -> None:
    with pytest.raises(BadInputError, match=f"area 1 \\(Barrington\\) .*{said}"):
        to_qgc_plan(_record(geometry))


def test_export_of_a_broken_area_exits_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # A degenerate ring in 'areas' ended 'nav-chat export' with exit 3: "internal error:
    # ValueError: A linearring requires at least 4 coordinates. (a bug; ...)".
    plan = tmp_path / "plan.json"
    plan.write_text(json.dumps(_record({"type": "Polygon", "coordinates": [[[0, 0]]]})))
    code = main(["export", str(plan), "--format", "qgc", "-o", str(tmp_path / "m.plan")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1
    assert err.startswith("nav-chat: error: area 1 (Barrington) has no usable geometry")


@pytest.mark.parametrize("spec", [5, ["providence-80km"], b"porto"])
def test_a_map_that_is_no_name_nor_path_is_a_map_error(spec: object) -> None:
    # Navigator.open(5) raised TypeError ("expected str, bytes or os.PathLike object").
    from navchat.api import Navigator
    from navchat.errors import MapError

    with pytest.raises(MapError, match="a map is a built-in name, an OSM file or a bundle"):
        Navigator.open(spec, warm=False)  # type: ignore[arg-type]
