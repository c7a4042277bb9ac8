"""The chat as an operator drives it: it shows what it flies, and keeps its questions open."""

from __future__ import annotations

import pytest
from twostates_map import START, twostates_map

from navchat.api import Navigator
from navchat.faces.chat import ChatSession
from navchat.maps.hmap import HierarchicalMap


@pytest.fixture(scope="module")
def twostates() -> HierarchicalMap:
    return twostates_map()


@pytest.fixture
def chat(twostates: HierarchicalMap) -> ChatSession:
    return ChatSession(Navigator(twostates, name="two states"), start=START)


def test_a_plainly_meant_namesake_is_shown_as_flown(chat: ChatSession) -> None:
    # The chat said "a = 'Lincoln' → any of 2 places: 1. Lincoln (city, RI); 2. Lincoln
    # (city, MA) (they fit about equally well ...)" while the plan flew to Lincoln, RI only.
    answer = chat.handle("go to Lincoln")
    assert "any of 2 places" not in answer and "Lincoln (city, MA)" not in answer
    assert "a = 'Lincoln' → Lincoln (city" in answer
    assert "there is also Lincoln, MA" in answer and "say 'Lincoln, MA' for that one" in answer
    shown = chat.history[-1].groundings["a"].candidates
    assert [c.state for c in shown] == ["RI"]
    assert chat.history[-1].plan.waypoints[-1].lat < 41.95


def test_an_avoided_place_is_shown_as_avoided_everywhere_with_nothing_to_pick(
    chat: ChatSession,
) -> None:
    # The chat listed "b = 'Scituate' → any of 2 places: 1. ...; 2. ... (they fit about
    # equally well; say 'pick b N' to choose one)" for a place avoided in both states, and
    # all 45 hospitals of "avoid the hospital" numbered on one line, inviting a pick.
    answer = chat.handle("go to Cranston but never enter Scituate")
    assert "b = 'Scituate' → both places (Scituate (city" in answer and "each avoided" in answer
    assert "pick b" not in answer and "any of" not in answer


def test_a_session_word_keeps_the_question_open(chat: ChatSession) -> None:
    # "go to Scituate", then "why": "there is no plan yet" and the question was dropped,
    # so the answer "2" after it was read as a command ("the utterance has no words").
    assert chat.handle("go to Scituate").startswith("Did you mean (1) Scituate, RI")
    why = chat.handle("why")
    assert "no plan yet" in why and "(Still asking: Did you mean (1) Scituate, RI" in why
    assert "Still asking" in chat.handle("help")
    answer = chat.handle("2")
    assert "'Scituate, MA'" in answer
    assert chat.history[-1].plan.waypoints[-1].lat > 42.1  # flown to Massachusetts


def test_a_number_with_nothing_asked_says_so(chat: ChatSession) -> None:
    assert chat.handle("1") == (
        "Sorry: nothing was asked; give the robot a command, e.g. 'go to Boston'"
    )


def test_export_without_a_file_says_how(chat: ChatSession) -> None:
    # "export gpx" was planned as a command: "no place on this map matches 'gpx' ...".
    assert "I read this as" in chat.handle("go to Cranston")
    assert chat.handle("export gpx") == (
        "Sorry: say 'export FORMAT FILE', e.g. 'export gpx route.gpx'"
    )
