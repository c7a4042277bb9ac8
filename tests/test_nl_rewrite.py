"""Switching an avoided place between 'on the way' and 'the whole time'."""

from __future__ import annotations

import pytest

from navchat.errors import BadInputError
from navchat.ltl.dfa import equivalent
from navchat.ltl.formula import parse
from navchat.ltl.rewrite import avoid_always, avoid_on_the_way, avoided_on_the_way


@pytest.mark.parametrize(
    ("before", "letter", "after"),
    [
        ("!b U a", "b", "F(a) & G(!b)"),
        ("(!c U b) & F(b & F(a))", "c", "F(b & F(a)) & G(!c)"),
        ("(!c U b) & F(b & F(a)) & G(!d)", "c", "F(b & F(a)) & G(!c) & G(!d)"),
    ],
)
def test_always_avoid_is_the_template_people_mean(before: str, letter: str, after: str) -> None:
    assert equivalent(avoid_always(parse(before), letter), parse(after))


def test_on_the_way_undoes_always() -> None:
    f = parse("F(a) & G(!b)")
    assert equivalent(avoid_on_the_way(f, "b"), parse("F(a) & (!b U a)"))
    assert avoided_on_the_way(avoid_on_the_way(f, "b")) == ["b"]
    assert avoided_on_the_way(f) == []


def test_nothing_to_change_is_a_clear_error() -> None:
    with pytest.raises(BadInputError, match="does not avoid c on the way"):
        avoid_always(parse("F(a) & G(!c)"), "c")
    with pytest.raises(BadInputError, match="does not always avoid b"):
        avoid_on_the_way(parse("!b U a"), "b")
    with pytest.raises(BadInputError, match="a is the goal"):
        avoid_on_the_way(parse("F(a) & G(!a)"), "a")
