"""LTLf syntax: formulas as small immutable trees, parsing, printing, semantics.

Two surface syntaxes are read:

* infix, as in the paper and ltlf2dfa: ``F(b & F(a)) & G(!c)``, ``~b U a``;
* Spot prefix, as in the Lang2LTL datasets: ``& F a G ! b``.

Operators, loosest first: ``<->``, ``->``, ``|``, ``&``, then the binary
temporal ``U R W M`` (right associative), then the unary ``! ~ X WX N F G``.
Propositions are lower-case identifiers (``a``, ``landmark_1``).

Examples
--------
>>> f = parse("F(a) & G(~b)")
>>> to_str(f)
'F(a) & G(!b)'
>>> propositions(f)
('a', 'b')
>>> evaluate(parse("!b U a"), [set(), {"a"}])
True
>>> to_str(parse_prefix("& F a G ! b"))
'F(a) & G(!b)'
"""

from __future__ import annotations

from collections.abc import Collection, Sequence

from navchat.ltl.ast import (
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
    propositions,
    substitute,
)
from navchat.ltl.parser import parse, parse_prefix

__all__ = [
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
    "evaluate",
    "parse",
    "parse_prefix",
    "propositions",
    "substitute",
    "to_ltlf2dfa",
    "to_str",
]

#: The paper's seven LTLf templates (LongRangeLTLTasks), canonical form: ``a`` is the
#: goal, ``b`` a place to pass through, ``c`` and ``d`` places to avoid.
PAPER_TEMPLATES: tuple[str, ...] = (
    "F(a)",
    "F(a) & G(!b)",
    "F(b & F(a))",
    "!b U a",
    "F(b & F(a)) & G(!c)",
    "(!c U b) & F(b & F(a))",
    "(!c U b) & F(b & F(a)) & G(!d)",
)


_BINARY_SYMBOL = {Until: "U", Release: "R", WeakUntil: "W", StrongRelease: "M"}
_UNARY_SYMBOL = {Next: "X", WeakNext: "WX", Eventually: "F", Always: "G"}


def to_str(f: Formula) -> str:
    """Print a formula canonically, in the paper's style.

    Unary temporal operators take parentheses (``F(a)``), negation of an atom
    does not (``!a``), and binary temporal operators are parenthesised
    whenever they sit inside another binary operator.
    """
    return _show(f, top=True)


def _show(f: Formula, top: bool = False) -> str:
    if isinstance(f, Prop):
        return f.name
    if isinstance(f, Const):
        return "true" if f.value else "false"
    if isinstance(f, Not):
        inner = _show(f.arg, top=True)
        simple = isinstance(f.arg, Prop | Const | Not) or type(f.arg) in _UNARY_SYMBOL
        return f"!{inner}" if simple else f"!({inner})"
    if type(f) in _UNARY_SYMBOL:
        return f"{_UNARY_SYMBOL[type(f)]}({_show(f.arg, top=True)})"  # type: ignore[union-attr]
    if isinstance(f, And | Or):
        sep = " & " if isinstance(f, And) else " | "
        parts = []
        for a in f.args:
            s = _show(a, top=True)
            if not _is_simple(a):
                s = f"({s})"
            parts.append(s)
        out = sep.join(parts)
        return out if top or isinstance(f, And) else f"({out})"
    if isinstance(f, Implies | Equiv):
        sym = "->" if isinstance(f, Implies) else "<->"
        out = f"{_show(f.left)} {sym} {_show(f.right)}"
        return out if top else f"({out})"
    sym = _BINARY_SYMBOL[type(f)]
    left, right = _show(f.left), _show(f.right)  # type: ignore[union-attr]
    if not _is_simple(f.left):  # type: ignore[union-attr]
        left = f"({left})"
    if not _is_simple(f.right) and type(f.right) not in _BINARY_SYMBOL:  # type: ignore[union-attr]
        right = f"({right})"
    out = f"{left} {sym} {right}"
    return out if top else f"({out})"


def _is_simple(f: Formula) -> bool:
    return isinstance(f, Prop | Const | Not) or type(f) in _UNARY_SYMBOL


def to_ltlf2dfa(f: Formula) -> str:
    """Print fully parenthesised for ltlf2dfa (and MONA), with ``WX`` for weak next."""
    if isinstance(f, Prop):
        return f.name
    if isinstance(f, Const):
        return "true" if f.value else "false"
    if isinstance(f, Not):
        return f"!({to_ltlf2dfa(f.arg)})"
    if isinstance(f, And | Or):
        sep = " & " if isinstance(f, And) else " | "
        return "(" + sep.join(to_ltlf2dfa(a) for a in f.args) + ")"
    if isinstance(f, Implies):
        return f"({to_ltlf2dfa(f.left)} -> {to_ltlf2dfa(f.right)})"
    if isinstance(f, Equiv):
        return f"({to_ltlf2dfa(f.left)} <-> {to_ltlf2dfa(f.right)})"
    if isinstance(f, WeakUntil):  # ltlf2dfa has no W
        return to_ltlf2dfa(Or((Until(f.left, f.right), Always(f.left))))
    if isinstance(f, StrongRelease):  # nor M
        return to_ltlf2dfa(Until(f.right, And((f.left, f.right))))
    if type(f) in _UNARY_SYMBOL:
        return f"{_UNARY_SYMBOL[type(f)]}({to_ltlf2dfa(f.arg)})"  # type: ignore[union-attr]
    sym = _BINARY_SYMBOL[type(f)]
    return f"({to_ltlf2dfa(f.left)} {sym} {to_ltlf2dfa(f.right)})"  # type: ignore[union-attr]


def evaluate(f: Formula, trace: Sequence[Collection[str]]) -> bool:
    """Whether the finite trace satisfies ``f`` at its first step (LTLf semantics).

    ``trace[i]`` is the set of propositions true at step ``i``. Strong next is
    false at the last step, weak next true.

    Raises
    ------
    ValueError
        When the trace is empty (LTLf traces have at least one step).
    """
    if len(trace) == 0:
        msg = "an LTLf trace needs at least one step"
        raise ValueError(msg)
    return _holds(f, [frozenset(s) for s in trace])[0]


def _holds(f: Formula, trace: list[frozenset[str]]) -> list[bool]:
    n = len(trace)
    if isinstance(f, Prop):
        return [f.name in s for s in trace]
    if isinstance(f, Const):
        return [f.value] * n
    if isinstance(f, Not):
        return [not v for v in _holds(f.arg, trace)]
    if isinstance(f, And | Or):
        cols = [_holds(a, trace) for a in f.args]
        agg = all if isinstance(f, And) else any
        return [agg(c[i] for c in cols) for i in range(n)]
    if isinstance(f, Implies):
        a, b = _holds(f.left, trace), _holds(f.right, trace)
        return [(not x) or y for x, y in zip(a, b, strict=True)]
    if isinstance(f, Equiv):
        a, b = _holds(f.left, trace), _holds(f.right, trace)
        return [x == y for x, y in zip(a, b, strict=True)]
    if isinstance(f, Next | WeakNext):
        a = _holds(f.arg, trace)
        return [*a[1:], isinstance(f, WeakNext)]
    out = [False] * n
    if isinstance(f, Eventually | Always):
        a = _holds(f.arg, trace)
        acc = isinstance(f, Always)
        for i in range(n - 1, -1, -1):
            acc = (acc or a[i]) if isinstance(f, Eventually) else (acc and a[i])
            out[i] = acc
        return out
    left, right = _holds(f.left, trace), _holds(f.right, trace)
    if isinstance(f, WeakUntil):
        strong = _holds(Until(f.left, f.right), trace)
        always = _holds(Always(f.left), trace)
        return [s or g for s, g in zip(strong, always, strict=True)]
    if isinstance(f, StrongRelease):
        return _holds(Until(f.right, And((f.left, f.right))), trace)
    nxt = isinstance(f, Release)  # value "after the end": U false, R true
    for i in range(n - 1, -1, -1):
        nxt = (
            (right[i] or (left[i] and nxt))
            if isinstance(f, Until)
            else (right[i] and (left[i] or nxt))
        )
        out[i] = nxt
    return out
