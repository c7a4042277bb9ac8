"""A reading in words: lifted LTLf with its places, said back in plain English.

Used to ask "Did you mean (1) ... or (2) ...?" and to show a reading to
someone who does not read LTL. The common shapes are said as a person would
("go to Lincoln, then Warren"; "never enter Pawtucket"; "avoid Cumberland
until you reach Warren"; "stay inside Cranston"); anything else is given as
the formula with the names written in.

>>> from navchat.ltl.formula import parse
>>> say(parse("F(b & F(a)) & G(!c)"), {"a": "Warren", "b": "Lincoln", "c": "Pawtucket"})
'go to Lincoln, then Warren; never enter Pawtucket'
"""

from __future__ import annotations

from collections.abc import Mapping

from navchat.ltl.formula import (
    Always,
    And,
    Eventually,
    Formula,
    Implies,
    Next,
    Not,
    Or,
    Prop,
    Until,
    substitute,
    to_str,
)

__all__ = ["say"]


def _chain(f: Formula) -> list[str] | None:
    """Proposition names of ``F(x & F(y & F(z)))`` in order, else None."""
    out: list[str] = []
    while isinstance(f, Eventually):
        g = f.arg
        if isinstance(g, Prop):
            return [*out, g.name]
        if isinstance(g, And) and len(g.args) == 2 and isinstance(g.args[0], Prop):
            out.append(g.args[0].name)
            f = g.args[1]
            continue
        return None
    return None


def _part(f: Formula, names: Mapping[str, str]) -> str:
    def n(g: Formula) -> str | None:
        return names.get(g.name, g.name) if isinstance(g, Prop) else None

    chain = _chain(f)
    if isinstance(f, Eventually) and isinstance(f.arg, Or) and all(n(a) for a in f.arg.args):
        return "go to " + " or ".join(n(a) or "" for a in f.arg.args)
    if chain is not None:
        return "go to " + ", then ".join(names.get(c, c) for c in chain)
    if isinstance(f, Always):
        g = f.arg
        if isinstance(g, Not) and n(g.arg):
            return f"never enter {n(g.arg)}"
        if n(g):
            return f"stay inside {n(g)}"
        if isinstance(g, Eventually) and n(g.arg):
            return f"keep visiting {n(g.arg)}"
        if isinstance(g, Implies) and n(g.left):
            right = g.right
            if isinstance(right, Eventually) and n(right.arg):
                return f"whenever you reach {n(g.left)}, go to {n(right.arg)} later"
            if isinstance(right, Next) and n(right.arg):
                return f"whenever you reach {n(g.left)}, go to {n(right.arg)} next"
            if isinstance(right, Next) and isinstance(right.arg, Always):
                inner = right.arg.arg
                if isinstance(inner, Not) and n(inner.arg):
                    return f"once you have been to {n(g.left)}, never enter {n(inner.arg)} again"
    if isinstance(f, Until) and n(f.right):
        if isinstance(f.left, Not) and n(f.left.arg):
            return f"avoid {n(f.left.arg)} until you reach {n(f.right)}"
        kept = [n(g.arg) or "" for g in getattr(f.left, "args", ()) if isinstance(g, Not)]
        if isinstance(f.left, And) and all(kept) and len(kept) == len(f.left.args):
            avoided = ", ".join(kept[:-1]) + f" and {kept[-1]}"
            return f"avoid {avoided} until you reach {n(f.right)}"
        if n(f.left):
            return f"stay in {n(f.left)} until you reach {n(f.right)}"
    if isinstance(f, Or):
        return " or ".join(_part(a, names) for a in f.args)
    return to_str(substitute(f, {k: repr(v) for k, v in names.items()}))


def say(f: Formula, names: Mapping[str, str]) -> str:
    """The reading ``f`` in words, with each letter replaced by ``names[letter]``."""
    parts = list(f.args) if isinstance(f, And) else [f]
    visits = [p for p in parts if _chain(p) is not None and len(_chain(p) or []) == 1]
    rest = [p for p in parts if p not in visits]
    out: list[str] = []
    if visits:
        places = [names.get(c, c) for p in visits for c in _chain(p) or []]
        joined = places[0] if len(places) == 1 else ", ".join(places[:-1]) + " and " + places[-1]
        out.append(f"go to {joined}" + (" (any order)" if len(places) > 1 else ""))
    out.extend(_part(p, names) for p in rest)
    return "; ".join(out)
