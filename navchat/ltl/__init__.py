"""LTLf: formulas as small immutable trees, parsing, printing, semantics, rewrites, automata.

The kernel shared by the language part (which writes formulas), the planner
(which plans them) and the checker (which evaluates them). It imports no other
part of nav-chat but :mod:`navchat.errors`. The automata (:func:`to_dfa`,
:func:`equivalent`, ltlf2dfa and MONA) are imported on first use.

>>> from navchat.ltl import parse, to_str
>>> to_str(parse("F(a) & G(~b)"))
'F(a) & G(!b)'
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from navchat.ltl.formula import (
    PAPER_TEMPLATES,
    Always,
    And,
    Const,
    Equiv,
    Eventually,
    Formula,
    Implies,
    Next,
    Not,
    Or,
    Prop,
    Release,
    StrongRelease,
    Until,
    WeakNext,
    WeakUntil,
    evaluate,
    parse,
    parse_prefix,
    propositions,
    substitute,
    to_ltlf2dfa,
    to_str,
)
from navchat.ltl.rewrite import avoid_always, avoid_on_the_way, avoided_on_the_way

__all__ = [
    "DFA",
    "PAPER_TEMPLATES",
    "Always",
    "And",
    "Const",
    "Equiv",
    "Eventually",
    "Formula",
    "Implies",
    "Next",
    "Not",
    "Or",
    "Prop",
    "Release",
    "StrongRelease",
    "Until",
    "WeakNext",
    "WeakUntil",
    "avoid_always",
    "avoid_on_the_way",
    "avoided_on_the_way",
    "equivalent",
    "evaluate",
    "parse",
    "parse_prefix",
    "propositions",
    "substitute",
    "to_dfa",
    "to_ltlf2dfa",
    "to_str",
]

_AUTOMATA = ("DFA", "equivalent", "to_dfa")

if TYPE_CHECKING:
    from navchat.ltl.dfa import DFA, equivalent, to_dfa


def __getattr__(name: str) -> Any:
    if name in _AUTOMATA:
        from navchat.ltl import dfa

        return getattr(dfa, name)
    msg = f"module 'navchat.ltl' has no attribute {name!r}"
    raise AttributeError(msg)
