"""An order stated next to a list holds for the whole list ("but first X and Y")."""

from __future__ import annotations

from nl_cues import roles_and_cues

from navchat.ltl.formula import parse, to_str
from navchat.nl.order import order_disagreements, ordered_reading


def test_a_list_after_but_first_is_visited_before_the_goal() -> None:
    # "go to Warren last, but first visit Bristol and Barrington" was flown as
    # F(b & F(a)) & F(c): Barrington free to come after Warren.
    text = "go to Warren last, but first visit Bristol and Barrington"
    roles, cues = roles_and_cues(text, ["Warren", "Bristol", "Barrington"])
    assert {("p2", "p1"), ("p3", "p1")} <= cues.before
    assert order_disagreements(parse("F(p2 & F(p1)) & F(p3)"), cues)
    assert not order_disagreements(parse("F(p2 & F(p1)) & F(p3 & F(p1))"), cues)
    # the reading the words give, offered when the model has none that fits
    assert to_str(ordered_reading(roles, cues)) == "F(p2 & F(p1)) & F(p3 & F(p1))"  # type: ignore[arg-type]


def test_a_list_before_then_goes_first_and_a_plain_list_has_no_order() -> None:
    _, cues = roles_and_cues(
        "visit Bristol and Barrington, then Warren", ["Bristol", "Barrington", "Warren"]
    )
    assert {("p1", "p3"), ("p2", "p3")} <= cues.before and ("p1", "p2") not in cues.before
    _, plain = roles_and_cues("visit Bristol and Barrington", ["Bristol", "Barrington"])
    assert not plain.before
