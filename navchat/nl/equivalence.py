"""Two ways to call readings the same, and the harmful way to call them different.

* **strict**: the formulas accept the same finite traces
  (:func:`navchat.planner.dfa.equivalent`).
* **planner-equivalent**: they accept the same *minimal* traces, those no
  proper prefix of which is accepted, over places that do not overlap (at
  most one proposition true at a time). A planner stops at the first point
  the task is done, so it cannot tell such readings apart: ``!b U a`` and
  ``F(a) & G(!b)`` both mean "reach a without entering b first", and the
  flight ends at a. (They differ only where a and b overlap.)
* a **flip** (:func:`flips`): a place the gold reading only avoids that the
  predicted reading visits, or one the gold only visits that the prediction
  only avoids; the worst misreading there is.
"""

from __future__ import annotations

from collections.abc import Mapping

from navchat.errors import NavChatError
from navchat.ltl.formula import Equiv, Formula, Implies, Prop
from navchat.nl.roles import children, occurrences

__all__ = ["flips", "planner_equivalent"]


def planner_equivalent(f: Formula, g: Formula) -> bool:
    """Whether ``f`` and ``g`` accept the same minimal non-empty finite traces.

    Letters are the empty set and single propositions (places that do not
    overlap). False when MONA is missing or a formula cannot be compiled.
    """
    try:
        from navchat.ltl.dfa import agree_on, to_dfa

        df, dg = to_dfa(f), to_dfa(g)
    except (ImportError, NavChatError):
        return False
    union = tuple(dict.fromkeys(df.props + dg.props))
    letters = [frozenset(), *(frozenset([p]) for p in union)]
    return agree_on(df, dg, letters, end_on_acceptance=True)


def flips(gold: Formula, pred: Formula, places: Mapping[str, str] | None = None) -> list[str]:
    """Places (proposition names) whose avoid/visit sense ``pred`` turns round.

    A gold place that only ever occurs negated (avoided; not the condition of
    an implication, "whenever you visit a") but occurs positively in ``pred``,
    or one that gold visits and never avoids but ``pred`` only avoids.
    ``places`` maps gold names to predicted ones (identity when None).
    """
    og, op = occurrences(gold), occurrences(pred)
    conditions = _conditions(gold)
    out = []
    for name, (pos, neg, _, _) in og.items():
        other = (places or {}).get(name, name)
        p_pos, p_neg, _, _ = op.get(other, (False, False, False, False))
        avoided_only = neg and not pos and name not in conditions
        visited_only = pos and not neg
        if (avoided_only and p_pos) or (visited_only and p_neg and not p_pos):
            out.append(name)
    return out


def _conditions(f: Formula) -> set[str]:
    """Propositions on the left of an implication (conditions, not avoidances)."""
    out: set[str] = set()

    def walk(g: Formula, left: bool) -> None:
        if isinstance(g, Prop):
            if left:
                out.add(g.name)
        elif isinstance(g, Implies | Equiv):
            walk(g.left, True)
            walk(g.right, left or isinstance(g, Equiv))
        else:
            for child in children(g):
                walk(child, left)

    walk(f, False)
    return out
