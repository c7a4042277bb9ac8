"""Plain-English explanations of formulas, bindings and routes."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from navchat.maps.hmap import Feature, HierarchicalMap
from navchat.nl.ltl import (
    Always,
    And,
    Const,
    Eventually,
    Formula,
    Next,
    Not,
    Or,
    Prop,
    Until,
    to_str,
)

__all__ = ["describe_bindings", "describe_formula", "describe_route"]


def describe_formula(f: Formula) -> str:
    """Read a formula in English, following DESIGN.md section 1a.

    Examples
    --------
    >>> from navchat.nl.ltl import parse
    >>> describe_formula(parse("F(b & F(a)) & G(!c)"))
    'go through b, then reach a, and always avoid c'
    """
    return _say(f)


def _say(f: Formula) -> str:
    if isinstance(f, Prop):
        return f"be in {f.name}"
    if isinstance(f, Const):
        return "anything" if f.value else "nothing (impossible)"
    if isinstance(f, Not) and isinstance(f.arg, Prop):
        return f"be outside {f.arg.name}"
    if isinstance(f, Eventually):
        chain = _chain(f)
        if chain:
            return (
                ", then ".join([f"go through {p}" for p in chain[:-1]] + [f"reach {chain[-1]}"])
                if len(chain) > 1
                else f"reach {chain[0]}"
            )
        return f"eventually {_say(f.arg)}"
    if isinstance(f, Always):
        if isinstance(f.arg, Not) and isinstance(f.arg.arg, Prop):
            return f"always avoid {f.arg.arg.name}"
        return f"always {_say(f.arg)}"
    if isinstance(f, Until):
        if isinstance(f.left, Not) and isinstance(f.left.arg, Prop) and isinstance(f.right, Prop):
            return f"avoid {f.left.arg.name} until reaching {f.right.name}"
        return f"{_say(f.left)} until {_say(f.right)}"
    if isinstance(f, And):
        return ", and ".join(_say(a) for a in f.args)
    if isinstance(f, Or):
        return " or ".join(_say(a) for a in f.args)
    if isinstance(f, Next):
        return f"next {_say(f.arg)}"
    return f"satisfy {to_str(f)}"


def _chain(f: Formula) -> list[str] | None:
    """``F(b & F(a))`` → ``["b", "a"]``; None when not such a chain."""
    if not isinstance(f, Eventually):
        return None
    if isinstance(f.arg, Prop):
        return [f.arg.name]
    if isinstance(f.arg, And) and len(f.arg.args) == 2 and isinstance(f.arg.args[0], Prop):
        rest = _chain(f.arg.args[1])
        return [f.arg.args[0].name, *rest] if rest else None
    return None


def describe_bindings(bound: Mapping[str, Sequence[Feature]]) -> str:
    """``a = East Providence (city), b = Cumberland (city)``."""
    parts = []
    for prop, feats in bound.items():
        first = feats[0]
        more = f" and {len(feats) - 1} more of that name" if len(feats) > 1 else ""
        parts.append(f"{prop} = {first.name} ({first.level}, {first.ref}){more}")
    return "; ".join(parts)


def describe_route(
    hmap: HierarchicalMap,
    nodes: Sequence[int],
    labels: Sequence[Sequence[str]],
    names: Mapping[str, str],
) -> str:
    """The route through the hierarchy: the cities (or neighbourhoods) passed, in order."""
    lm = hmap.landmarks
    for level in ("city", "neighbourhood"):
        parents = lm.parents.get(level)
        if parents is None or len(hmap.levels[level]) == 0 or not len(nodes):
            continue
        seq = parents[np.asarray(nodes, dtype=np.int64)]
        if (seq >= 0).sum() == 0:
            continue
        steps: list[str] = []
        last = -2
        for k, p in enumerate(seq):
            if p == last or p < 0:
                continue
            last = int(p)
            props = [q for q in labels[k] if q in names]
            tag = f" ({level}; {', '.join(props)})" if props else f" ({level})"
            steps.append(hmap.levels[level].names[last] + tag)
        if len(steps) > 12:
            steps = [*steps[:5], f"... {len(steps) - 10} more ...", *steps[-5:]]
        if len(steps) == 1:
            return f"From the start, within {steps[0]}"
        return "From the start, through " + ", ".join(steps[:-1]) + " to " + steps[-1]
    return f"From the start over {len(nodes)} landmarks"
