"""Every way a plan can fail: error code, exit code, one line on stderr, typed exception."""

from __future__ import annotations

import json

import pytest

from navchat.api import Navigator
from navchat.cli import main
from navchat.errors import (
    BadFormulaError,
    BadInputError,
    UnknownPlaceError,
    UnreachableError,
    UnsatisfiableError,
)

MAP = "liechtenstein"


@pytest.fixture(scope="module")
def nav() -> Navigator:
    return Navigator.open(MAP)


CASES = [
    # (formula, binds, extra args, exit code, error code, words in the message)
    ("F(a) & G(!a)", ["a=Vaduz"], [], 1, "unsatisfiable", "cannot be satisfied"),
    (
        "F(a & b)",
        ["a=Vaduz", "b=Balzers"],
        [],
        1,
        "unreachable",
        "a point in both a (Vaduz) and b (Balzers)",
    ),
    # the task must hold from the first point on: the message says where the start is
    (
        "G(a)",
        ["a=Vaduz"],
        ["--start", "Schaan"],
        1,
        "unreachable",
        "hold at the start, which lies outside a (Vaduz)",
    ),
    (
        "a U b",
        ["a=Vaduz", "b=Balzers"],
        ["--start", "Schaan"],
        1,
        "unreachable",
        "outside a (Vaduz) and b (Balzers)",
    ),
    ("F(a) & G(!b)", ["a=Vaduz", "b=Schaan"], ["--start", "Schaan"], 1, "unreachable", "inside b"),
    ("F(a", ["a=Vaduz"], [], 2, "bad_formula", "')'"),
    ("a U", ["a=Vaduz"], [], 2, "bad_formula", "operand is missing"),
    ("F(a) Q G(b)", ["a=Vaduz", "b=Schaan"], [], 2, "bad_formula", "unexpected 'Q'"),
    ("Foo(a)", ["a=Vaduz"], [], 2, "bad_formula", "unknown operator"),
    ("F(a)", ["a=Vaduzz"], [], 2, "unknown_place", "Vaduz"),
    ("F(a)", ["a=osm:relation/1"], [], 2, "unknown_place", "osm:relation/1"),
    ("F(a) & G(!b)", ["a=Vaduz"], [], 2, "bad_input", "--bind b=NAME"),
    ("F(a)", ["a=Vaduz"], ["--start", "0,0"], 2, "bad_input", "outside the map"),
    ("F(a)", ["a=Vaduz"], ["--planner", "nope"], 2, "bad_input", "unknown planner"),
    ("F(a)", ["aVaduz"], [], 2, "bad_input", "PROP=NAME"),
]


@pytest.mark.parametrize(("formula", "binds", "extra", "rc", "code", "words"), CASES)
def test_cli_errors(
    capsys: pytest.CaptureFixture[str],
    formula: str,
    binds: list[str],
    extra: list[str],
    rc: int,
    code: str,
    words: str,
) -> None:
    args = ["plan-ltl", formula, "--map", MAP, *extra]
    for b in binds:
        args += ["--bind", b]
    assert main([*args, "--json"]) == rc
    out, err = capsys.readouterr()
    record = json.loads(out)
    assert record["status"] == "error"
    assert record["error"]["code"] == code
    lines = err.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("nav-chat: error: ")
    assert words in lines[0]
    assert "Traceback" not in err


def test_api_errors(nav: Navigator) -> None:
    with pytest.raises(UnsatisfiableError):
        nav.plan_ltl("F(a) & G(!a)", {"a": "Vaduz"})
    with pytest.raises(UnreachableError, match="inside b"):
        nav.plan_ltl("F(a) & G(!b)", {"a": "Vaduz", "b": "Schaan"}, start="Schaan")
    with pytest.raises(UnreachableError):
        nav.plan_ltl("F(a & b)", {"a": "Vaduz", "b": "Balzers"})
    with pytest.raises(BadFormulaError):
        nav.plan_ltl("F(a", {"a": "Vaduz"})
    with pytest.raises(UnknownPlaceError, match="did you mean 'Vaduz'"):
        nav.plan_ltl("F(a)", {"a": "vaduzz"})
    with pytest.raises(BadInputError, match="not bound"):
        nav.plan_ltl("F(a) & G(!b)", {"a": "Vaduz"})
    with pytest.raises(BadInputError, match="outside the map"):
        nav.plan_ltl("F(a)", {"a": "Vaduz"}, start=(0.0, 0.0))


def test_goal_inside_an_avoided_region(nav: Navigator) -> None:
    # satisfiable as a formula, but on this map a lies inside b: no route can do both
    with pytest.raises(UnreachableError, match=r"a point in a \(Vaduz\) outside b \(Vaduz\)"):
        nav.plan_ltl("F(a) & G(!b)", {"a": "Vaduz", "b": "Vaduz"})


def test_one_waypoint_is_one_waypoint(nav: Navigator) -> None:
    plan = nav.plan_ltl("F(a)", {"a": "Vaduz"}, start="Schaan")
    assert len(plan.waypoints) == 1
    assert " over 1 waypoint," in plan.explanation or " over 1 waypoint (" in plan.explanation
