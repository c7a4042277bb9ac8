"""The order and choice the words state, and readings that lose them (no model needed)."""

from __future__ import annotations

import pytest
from nl_cues import roles_and_cues

from navchat.ltl.formula import parse, to_str
from navchat.nl.order import (
    choice_reading,
    order_disagreements,
    ordered_reading,
    precedences,
)
from navchat.nl.reading import condition_reading
from navchat.nl.roles import disagreements
from navchat.nl.words import say


@pytest.mark.parametrize(
    ("text", "places", "before"),
    [
        ("first check out Thayer Plaza, then look for Scanaweg", ["Thayer Plaza", "Scanaweg"],
         {("p1", "p2")}),
        ("go to the student center after you stop at the bookstore",
         ["the student center", "the bookstore"], {("p2", "p1")}),
        ("before going to Hopkinton, visit Richmond", ["Hopkinton", "Richmond"], {("p2", "p1")}),
        ("After visiting Lincoln, go to Warwick", ["Lincoln", "Warwick"], {("p1", "p2")}),
        ("go through Cranston on the way to Warwick", ["Cranston", "Warwick"], {("p1", "p2")}),
        ("go to Warwick and on the way stop at Cranston", ["Warwick", "Cranston"],
         {("p2", "p1")}),
        ("Go to Johnston, but not before you've gone to Smithfield", ["Johnston", "Smithfield"],
         {("p2", "p1")}),
        ("use the Mount Hope Bridge to get to Bristol", ["the Mount Hope Bridge", "Bristol"],
         {("p1", "p2")}),
        ("visit Lincoln, Warwick and Bristol in that order", ["Lincoln", "Warwick", "Bristol"],
         {("p1", "p2"), ("p2", "p3")}),
        ("go to Lincoln and Warwick", ["Lincoln", "Warwick"], set()),
        # an order between a place to avoid and a goal is the roles' business, not this
        ("don't go to Bristol before Warren", ["Bristol", "Warren"], set()),
    ],
)  # fmt: skip
def test_orders_come_from_plain_words(
    text: str, places: list[str], before: set[tuple[str, str]]
) -> None:
    assert set(roles_and_cues(text, places)[1].before) == before


def test_a_reading_that_drops_or_reverses_a_stated_order_disagrees() -> None:
    _, cues = roles_and_cues(
        "first hit the gym, then the dining hall", ["the gym", "the dining hall"]
    )
    assert not order_disagreements(parse("F(p1 & F(p2))"), cues)
    assert order_disagreements(parse("F(p1) & F(p2)"), cues)
    assert order_disagreements(parse("F(p2 & F(p1))"), cues)
    _, anyway = roles_and_cues("visit Lincoln and Warwick in any order", ["Lincoln", "Warwick"])
    assert order_disagreements(parse("F(p1 & F(p2))"), anyway)
    assert not order_disagreements(parse("F(p1) & F(p2)"), anyway)


def test_precedences_follow_sequences_waits_and_chains() -> None:
    assert precedences(parse("(!p1 U p2) & (!p2 U p3) & F(p1)")) >= {("p3", "p1")}
    assert precedences(parse("F((p1 | p2) & F(p3))")) == {("p1", "p3"), ("p2", "p3")}
    assert not precedences(parse("F(p1) & F(p2) & G(!p3)"))


def test_or_between_goals_is_a_choice_and_asks_with_it() -> None:
    roles, cues = roles_and_cues("go to Cranston or Warwick", ["Cranston", "Warwick"])
    assert cues.either == (frozenset({"p1", "p2"}),)
    assert order_disagreements(parse("F(p1) & F(p2)"), cues)
    assert not order_disagreements(parse("F(p1 | p2)"), cues)
    reading = choice_reading(roles, cues)
    assert reading is not None and to_str(reading) == "F(p1 | p2)"
    # "avoid X or Y" is no choice: both are avoided
    _, avoid = roles_and_cues(
        "go to Lincoln and avoid Cranston or Warwick", ["Lincoln", "Cranston", "Warwick"]
    )
    assert avoid.either == ()


def test_the_stated_sequence_is_offered_when_asking() -> None:
    roles, cues = roles_and_cues(
        "visit Lincoln and Warwick in that exact order", ["Lincoln", "Warwick"]
    )
    reading = ordered_reading(roles, cues)
    assert reading is not None and to_str(reading) == "F(p1 & F(p2))"


def test_a_condition_is_not_an_obligation() -> None:
    text = "If you visit Marion, never go to Fiskdale afterwards"
    roles, _ = roles_and_cues(text, ["Marion", "Fiskdale"])
    assert roles == {"p1": ["condition"], "p2": ["avoid"]}
    assert disagreements(parse("F(p1) & G(!p2)"), roles)  # it would fly to Marion
    assert not disagreements(parse("G(p1 -> X(G(!p2)))"), roles)
    # "after you visit X" is mostly a sequence, and stays unconstrained
    roles, _ = roles_and_cues(
        "go to Cumberland after you have been to Lincoln", ["Cumberland", "Lincoln"]
    )
    assert roles["p2"] == ["after"]


def test_a_condition_is_offered_as_a_condition_and_said_in_words() -> None:
    text = "If you visit Marion, never go to Fiskdale afterwards"
    roles, _ = roles_and_cues(text, ["Marion", "Fiskdale"])
    reading = condition_reading(roles, text)
    assert reading is not None and to_str(reading) == "G(p1 -> X(G(!p2)))"
    names = {"p1": "Marion", "p2": "Fiskdale"}
    assert say(reading, names) == "once you have been to Marion, never enter Fiskdale again"
    assert say(parse("F(p1 | p2)"), names) == "go to Marion or Fiskdale"
