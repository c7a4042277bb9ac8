"""LTLf syntax: parsing both surface syntaxes, printing, substitution, semantics."""

import pytest

from navchat.errors import BadFormulaError
from navchat.ltl.formula import (
    PAPER_TEMPLATES,
    evaluate,
    parse,
    parse_prefix,
    propositions,
    substitute,
    to_str,
)


@pytest.mark.parametrize("text", PAPER_TEMPLATES)
def test_paper_templates_round_trip(text: str) -> None:
    assert to_str(parse(text)) == text
    assert parse(to_str(parse(text))) == parse(text)


def test_tilde_and_double_ampersand_are_accepted() -> None:
    assert parse("~b U a") == parse("!b U a")
    assert parse("F a && G !b") == parse("F(a) & G(!b)")


@pytest.mark.parametrize("text", ["F(a", "a U", "F(a) & Z(b)", "", "   ", "a $ b", "()", "& a"])
def test_malformed_formulas_raise_bad_formula(text: str) -> None:
    with pytest.raises(BadFormulaError):
        parse(text)


def test_prefix_matches_infix_for_lang2ltl_patterns() -> None:
    assert parse_prefix("& F a G ! b") == parse("F(a) & G(!b)")
    assert parse_prefix("F & a F & b F c") == parse("F(a & F(b & F(c)))")
    assert parse_prefix("U ! a b") == parse("!a U b")
    with pytest.raises(BadFormulaError):
        parse_prefix("& F a")


def test_propositions_in_order_and_substitution() -> None:
    f = parse("(!c U b) & F(b & F(a)) & G(!d)")
    assert propositions(f) == ("c", "b", "a", "d")
    g = substitute(f, {"a": "boston", "b": "forest"})
    assert propositions(g) == ("c", "forest", "boston", "d")


def test_finite_semantics() -> None:
    go_through = parse("F(b & F(a))")
    assert evaluate(go_through, [set(), {"b"}, {"a"}])
    assert not evaluate(go_through, [set(), {"a"}, {"b"}])
    assert evaluate(go_through, [{"a", "b"}])
    avoid = parse("!b U a")
    assert not evaluate(avoid, [set(), {"b"}, {"a"}])
    assert not evaluate(avoid, [set(), set()])
    assert evaluate(parse("G(!b)"), [set(), set()])
    assert not evaluate(parse("X(a)"), [{"a"}])
    assert evaluate(parse("WX(a)"), [{"a"}])
    assert evaluate(parse("a R b"), [{"b"}, {"b"}])
    assert not evaluate(parse("a R b"), [{"b"}, set()])
    with pytest.raises(ValueError):
        evaluate(go_through, [])
