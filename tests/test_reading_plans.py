"""Commands read by the conventions of README "How a command is read", planned end to end.

Fast tests on the Liechtenstein extract; the issue's own commands on the default map
(``providence-80km``, built in the test cache) are slow.
"""

from __future__ import annotations

import json

import pytest
import shapely

from navchat.api import Navigator
from navchat.cli import main
from navchat.errors import (
    AmbiguousPlaceError,
    AmbiguousReadingError,
    UnreachableError,
    UnsatisfiableError,
)
from navchat.faces.chat import ChatSession
from navchat.maps.hmap import HierarchicalMap, haversine_m
from navchat.nl.translate import default_model_path

pytestmark = pytest.mark.skipif(
    not (default_model_path() / "model.safetensors").is_file(), reason="no shipped model"
)
VADUZ = (47.1405, 9.5215)


@pytest.fixture(scope="module")
def nav(liechtenstein: HierarchicalMap) -> Navigator:
    return Navigator(liechtenstein, name="liechtenstein")


def _city(hmap: HierarchicalMap, name: str) -> shapely.Geometry:
    cities = hmap.levels["city"]
    return cities.geometry[cities.names.index(name)]


def _entered(plan_trace: tuple[tuple[str, ...], ...], letter: str) -> bool:
    return any(letter in labels for labels in plan_trace)


def test_a_listed_avoidance_keeps_out_of_every_place(nav: Navigator) -> None:
    plan = nav.plan("go to Schaan avoiding Planken and Eschen", start=VADUZ)
    assert plan.lifted == "F(a) & G(!b) & G(!c)"
    assert not _entered(plan.trace, "b") and not _entered(plan.trace, "c")
    assert plan.reading is not None and plan.reading["confidence"] > 0.5


def test_come_back_ends_on_the_start(nav: Navigator) -> None:
    plan = nav.plan("go to Schaan and come back", start=VADUZ)
    end = plan.waypoints[-1]
    assert float(haversine_m(end.lat, end.lon, *VADUZ)) <= 50
    assert plan.propositions[nav.translate("go to Schaan and come back").start or ""][
        "bound_to_start"
    ]


def test_stay_inside_plans_a_route_wholly_inside(nav: Navigator) -> None:
    vaduz = _city(nav.map, "Vaduz")
    plan = nav.plan("stay inside Vaduz and visit a church", start=VADUZ)
    assert all(shapely.covers(vaduz, shapely.Point(w.lon, w.lat)) for w in plan.waypoints)
    within = next(k for k, v in plan.propositions.items() if v["expression"] == "Vaduz")
    assert all(within in labels for labels in plan.trace)  # checked along the whole flight
    with pytest.raises(UnreachableError, match="the start is outside 'Vaduz'"):
        nav.plan("stay inside Vaduz and visit a church", start="47.2, 9.55")


def test_a_contradiction_is_unsatisfiable_not_rewritten(
    nav: Navigator, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(UnsatisfiableError, match="never enter Schaan"):
        nav.plan("go to Schaan and never go to Schaan", start=VADUZ)
    assert main(["plan", "go to Schaan and never go to Schaan", "--map", "liechtenstein"]) == 1
    assert "cannot be satisfied" in capsys.readouterr().err


def test_an_unclear_reading_is_asked_about(
    nav: Navigator, capsys: pytest.CaptureFixture[str]
) -> None:
    # The words make Triesen both a place to stay inside and one to avoid: no reading fits.
    text = "stay inside Triesen, never enter Triesen and go to Vaduz"
    with pytest.raises(AmbiguousReadingError) as info:
        nav.translate(text)
    assert info.value.candidates and "words" in info.value.candidates[0]
    assert main(["translate", text, "--json"]) == 2
    out, err = capsys.readouterr()
    assert json.loads(out)["error"]["code"] == "ambiguous_reading"
    assert "did you mean (1)" in err
    chat = ChatSession(nav, start=VADUZ)
    question = chat.handle(text)
    assert question.startswith("Did you mean (1)")
    assert "I read this as F(a) & G(!b)," in chat.handle("the second one")


def test_a_choice_is_asked_about_and_flown_as_a_choice(nav: Navigator) -> None:
    # "or" between two goals is a choice; the model reads it as visiting both, so it asks.
    chat = ChatSession(nav, start=VADUZ)
    question = chat.handle("go to Schaan or Triesen")
    assert question.startswith("Did you mean (1) go to Schaan or Triesen")
    answer = chat.handle("1")
    assert "I read this as F(a | b)" in answer
    turn = chat.history[-1]
    assert turn.translation.lifted == "F(a | b)"
    assert set(turn.plan.waypoints[-1].labels) & {"a", "b"}  # it ends in one of the two


@pytest.mark.slow
@pytest.mark.parametrize(
    "command",
    [
        # Lincoln and Warren are towns in Rhode Island and in Massachusetts on the 80 km twin;
        # the Rhode Island ones are nearer and larger, so plainly meant.
        "go to Lincoln avoiding Pawtucket and Central Falls",
        "go to Lincoln, then Warren, and then back to Lincoln",
        "go to Warren and come back",
        "stay inside Cranston and visit a school",
        "go to Lincoln and never go to Lincoln",
        "go to Scituate",
    ],
)
def test_the_issue_commands_on_the_default_map(command: str) -> None:
    nav = Navigator.open()
    if command == "go to Scituate":  # Scituate, MA is larger than Scituate, RI: ask
        with pytest.raises(AmbiguousPlaceError, match=r"\(1\) Scituate, RI .* \(2\) Scituate, MA"):
            nav.plan(command)
        return
    if "never go to Lincoln" in command:
        with pytest.raises(UnsatisfiableError):
            nav.plan(command)
        return
    start = "Cranston" if "Cranston" in command else None
    plan = nav.plan(command, start=start)
    names = {k: v["expression"] for k, v in plan.propositions.items()}
    end = plan.waypoints[-1]
    if "avoiding" in command:
        avoided = [k for k, v in names.items() if v in ("Pawtucket", "Central Falls")]
        assert len(avoided) == 2 and not any(_entered(plan.trace, k) for k in avoided)
    elif "back to Lincoln" in command:
        cities = nav.map.levels["city"]
        ri = [
            i
            for i, n in enumerate(cities.names)
            if n == "Lincoln" and cities.tags[i]["is_in:state"] == "RI"
        ]
        lincoln = cities.geometry[ri[0]]
        assert shapely.covers(lincoln.buffer(0.0005), shapely.Point(end.lon, end.lat))
        assert plan.lifted == "F(a & F(b & F(a)))"
    elif "come back" in command:
        assert float(haversine_m(end.lat, end.lon, *plan.start)) <= 50
    else:
        cranston = _city(nav.map, "Cranston")
        assert all(shapely.covers(cranston, shapely.Point(w.lon, w.lat)) for w in plan.waypoints)
        within = next(k for k, v in names.items() if v == "Cranston")
        assert all(within in labels for labels in plan.trace)
        with pytest.raises(UnreachableError, match="start is outside 'Cranston'"):
            nav.plan(command, start="Lincoln, RI")


def test_chat_corrections_in_words_change_the_task(nav: Navigator) -> None:
    chat = ChatSession(nav, start=VADUZ)
    assert "I read this as F(a)," in chat.handle("go to Schaan")
    changed = chat.handle("no, avoid Planken too")
    assert changed.startswith("Changed: also never enter 'Planken' (b)")
    assert "I read this as F(a) & G(!b)" in changed
    back = chat.handle("and then come back")
    assert back.startswith("Changed: then come back to the start")
    end = chat.history[-1].plan.waypoints[-1]
    assert float(haversine_m(end.lat, end.lon, *VADUZ)) <= 50
    swapped = chat.handle("instead of Schaan go to Eschen")
    assert "now 'Eschen' instead of 'Schaan'" in swapped
    assert "Back to the plan before" in chat.handle("undo")
    restored = chat.history[-1].translation
    assert "Schaan" in restored.propositions.values() and restored.start is not None
