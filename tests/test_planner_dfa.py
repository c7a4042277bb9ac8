"""LTLf → DFA: agreement with the finite-trace semantics, caching, errors."""

from __future__ import annotations

import shutil

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navchat.errors import MonaMissingError, UnsatisfiableError
from navchat.ltl import dfa as dfa_mod
from navchat.ltl.dfa import equivalent, to_dfa
from navchat.ltl.formula import PAPER_TEMPLATES, evaluate, parse

TEMPLATES = list(PAPER_TEMPLATES)
OTHERS = ["X(a)", "WX(a)", "a R b", "G(a -> F(b))", "a W b", "a M b", "F(a) & F(b)", "true"]

traces = st.lists(
    st.frozensets(st.sampled_from(["a", "b", "c", "d"]), max_size=4), min_size=1, max_size=7
)


@settings(max_examples=150, deadline=None)
@given(text=st.sampled_from(TEMPLATES + OTHERS), trace=traces)
def test_dfa_agrees_with_ltlf_semantics(text: str, trace: list[frozenset[str]]) -> None:
    f = parse(text)
    assert to_dfa(f).accepts(trace) == evaluate(f, trace)


def test_template_sizes_and_sinks() -> None:
    d = to_dfa(parse("F(b & F(a)) & G(!c)"))
    assert d.props == ("b", "a", "c")
    assert d.n_states == 4
    assert len(d.sinks()) == 1  # violating G(!c) is final
    (sink,) = d.sinks()
    assert d.step(d.initial, {"c"}) == sink
    assert sink not in d.live_states()


def test_cached_by_canonical_text() -> None:
    assert to_dfa(parse("F(a) & G(~b)")) is to_dfa(parse("F (a) && G(!b)"))


def test_unsatisfiable() -> None:
    with pytest.raises(UnsatisfiableError):
        to_dfa(parse("F(a) & G(!a)"), check_satisfiable=True)
    assert to_dfa(parse("F(a) & G(!a)")).accepting == frozenset()


def test_live_states_on_map_letters() -> None:
    d = to_dfa(parse("F(a & b)"))
    both = d.letter({"a", "b"})
    only = [m for m in range(d.n_letters) if m != both]
    assert d.initial in d.live_states()
    assert d.initial not in d.live_states(only)  # a map where a and b never overlap


def test_equivalent() -> None:
    assert equivalent(parse("!(F(a))"), parse("G(!a)"))
    assert equivalent(parse("F(a) & F(b)"), parse("F(b) & F(a)"))
    assert not equivalent(parse("!b U a"), parse("F(a) & G(!b)"))
    assert not equivalent(parse("F(a)"), parse("F(b)"))
    assert equivalent(parse("a W b"), parse("(a U b) | G(a)"))


def test_no_package_folder_file() -> None:
    from pathlib import Path

    import ltlf2dfa

    to_dfa(parse("F(a) & G(!b) & F(c & d)"))
    folder = Path(ltlf2dfa.__file__).parent
    assert not (folder / "automa.mona").exists()


def test_mona_missing(monkeypatch: pytest.MonkeyPatch) -> None:
    dfa_mod._cached.cache_clear()
    monkeypatch.setattr(shutil, "which", lambda name: None)
    with pytest.raises(MonaMissingError, match="apt-get install mona"):
        to_dfa(parse("F(zz_missing)"))
    dfa_mod._cached.cache_clear()
