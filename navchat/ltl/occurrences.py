"""Where each proposition of a formula occurs: positively or negatively, held or not.

Shared by the language part (does a reading agree with the roles of the words?)
and the planner (which places must the robot stay inside for the whole task?).

>>> from navchat.ltl.formula import parse
>>> occurrences(parse("F(a) & G(!b)"))["b"]
(False, True, False, True)
"""

from __future__ import annotations

from navchat.ltl.ast import (
    Always,
    And,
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
)

__all__ = ["occurrences"]


def occurrences(f: Formula) -> dict[str, tuple[bool, bool, bool, bool]]:
    """Per proposition: (occurs positively, negatively, positively held, negatively held).

    *Held* means under ``G`` (or on the left of ``U``: held on the way); a
    negatively held proposition is kept out of under ``G`` only (``G(!x)``).
    """
    out: dict[str, list[bool]] = {}

    def walk(g: Formula, pos: bool, under_g: bool, neg_g: bool = False) -> None:
        if isinstance(g, Prop):
            flags = out.setdefault(g.name, [False, False, False, False])
            flags[0 if pos else 1] = True
            flags[2] = flags[2] or (pos and under_g)
            flags[3] = flags[3] or (not pos and neg_g)
        elif isinstance(g, Not):
            walk(g.arg, not pos, under_g, neg_g)
        elif isinstance(g, Always):
            walk(g.arg, pos, under_g or pos, neg_g or pos)
        elif isinstance(g, Eventually | Next | WeakNext):
            walk(g.arg, pos, False if pos else under_g, False if pos else neg_g)
        elif isinstance(g, And | Or):
            for a in g.args:
                walk(a, pos, under_g, neg_g)
        elif isinstance(g, Implies):
            walk(g.left, not pos, False)
            walk(g.right, pos, False)
        elif isinstance(g, Equiv):
            for side in (g.left, g.right):
                walk(side, pos, False)
                walk(side, not pos, False)
        elif isinstance(g, Until | WeakUntil):
            walk(g.left, pos, pos)  # "stay in x until y" holds x on the way
            walk(g.right, pos, False)
        elif isinstance(g, Release | StrongRelease):
            walk(g.left, pos, False)
            walk(g.right, pos, pos)

    walk(f, True, False)
    return {k: (v[0], v[1], v[2], v[3]) for k, v in out.items()}
