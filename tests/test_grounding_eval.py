"""`nav-chat eval ground`: the accuracy tables and the paper's Figure 7."""

from __future__ import annotations

from pathlib import Path

import pytest

from navchat.faces.figure7 import Figure7Row, draw_figure7, run_figure7
from navchat.grounding.evaluate import eval_categories, eval_names
from navchat.maps.hmap import HierarchicalMap


def test_category_rows_judge_by_osm_tags(liechtenstein: HierarchicalMap) -> None:
    rows = {r.expression: r for r in eval_categories({"liechtenstein": liechtenstein})}
    castle = rows["the castle"]
    assert castle.on_map >= 3 and castle.precision == 1.0 and castle.top5_of_kind == 5
    assert rows["the hospital"].of_kind == rows["the hospital"].returned >= 1


def test_name_rows_cover_typed_and_own_names(liechtenstein: HierarchicalMap) -> None:
    rows = eval_names({"liechtenstein": liechtenstein, "li": liechtenstein}, typed_on="li")
    typed = [r for r in rows if r.dataset.startswith("typed city")]
    assert {r.group for r in typed} >= {"typo", "upper case", "town of"}
    own = [r for r in rows if r.dataset == "own names"]
    assert [r.group for r in own] == ["liechtenstein", "li"] and own[0].accuracy == 1.0
    assert sum(r.right for r in typed) / sum(r.n for r in typed) >= 0.95


def test_figure7_more_forests_never_lengthen_the_exact_route(tmp_path: Path) -> None:
    from navchat.api import Navigator

    nav = Navigator.open("providence-30km")
    command = "go to Cranston and go through the state forest on the way"
    lifted, rows = run_figure7(nav, ["exact"], ks=(1, 3), command=command)
    assert lifted == "F(b & F(a))"
    one, three = rows
    assert (one.k, three.k) == (1, 3) and three.length_m <= one.length_m + 1e-6
    assert one.forest and one.seconds > 0


def test_figure7_png_is_drawn(tmp_path: Path) -> None:
    rows = [Figure7Row(p, k, 0.1 * k, 60_000 - k, "") for p in ("exact", "a-s") for k in (1, 2)]
    out = draw_figure7(rows, tmp_path / "f7.png")
    assert out.read_bytes()[:4] == b"\x89PNG" and out.stat().st_size > 10_000


def test_eval_ground_refuses_an_unknown_map(capsys: pytest.CaptureFixture[str]) -> None:
    from navchat.cli import main

    assert main(["eval", "ground", "--maps", "providence-80km,atlantis"]) == 2
    assert "unknown map(s) atlantis" in capsys.readouterr().err
