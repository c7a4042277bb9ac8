"""Choosing a reading among the decoder's n-best, or asking.

The decoder proposes up to five formulas with their probabilities
(:func:`navchat.nl.beam.beam_decode`); formulas that differ only in the order
of their conjuncts are one reading, their probabilities added. A reading is
flown only when

1. it agrees with the roles the words give its places
   (:func:`navchat.nl.roles.agrees`: an avoided place only ever negated, a
   goal visited, a stay-within place held), and
2. it is clearly the most probable of the readings that agree: at least
   :data:`MARGIN` times as probable as every other agreeing reading (a
   reading the words rule out is no rival), and at least :data:`FLOOR` as
   probable as the model's best reading, agreeing or not.

Otherwise :func:`choose` returns no reading but the options to ask about: the
agreeing readings and, for a command made only of goals, avoidances and
stay-withins with no word of order or time ("go to X; avoid Y and Z"), the
reading the roles alone give (:func:`role_reading`), which is the README's
convention for such a command.

A contradiction is read as said: when a place is both a goal and a place
never to enter, with no word that limits the avoidance in time ("go to
Lincoln and never go to Lincoln"), the reading is the role reading
(``F(a) & G(!a)``), whatever the model prefers, and the planner reports that
no route can satisfy it.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from navchat.ltl.formula import (
    Always,
    And,
    Eventually,
    Formula,
    Implies,
    Next,
    Not,
    Prop,
    propositions,
    to_str,
)
from navchat.nl.beam import Candidate
from navchat.nl.lifting import canonical, from_tokens
from navchat.nl.order import (
    OrderCues,
    choice_reading,
    held_parts,
    order_disagreements,
    ordered_reading,
)
from navchat.nl.roles import agrees, limited
from navchat.nl.until import until_reading

__all__ = [
    "FLOOR",
    "MARGIN",
    "Reading",
    "add_return",
    "choose",
    "condition_reading",
    "role_reading",
    "sure_alone",
]

MARGIN = 2.0
#: A reading the words agree with is not flown when the model finds a reading
#: the words rule out this many times more probable: they disagree too much.
FLOOR = 1.0 / 20.0
# Words that give order or time to a command: then a role reading would lose them.
_ORDER = re.compile(
    r"\b(?:then|before|after|afterwards?|until|till|first|finally|lastly|next|once|when|"
    r"whenever|while|if|unless|later|order|on the way|on your way|en route|along the way|"
    r"via|through|thru|by way of|again|back|return|start|end|keep visiting|patrol|over and over|"
    r"repeatedly|every|each|followed)\b",
    re.IGNORECASE,
)


@dataclass(frozen=True)
class Reading:
    """A reading over the mention names ``p1``… with its probability share."""

    formula: Formula
    confidence: float
    # "model": the decoder's; "roles": built from the roles; "unfit": the decoder's, though the
    # words rule it out (only ever asked about)
    source: str = "model"


def role_reading(roles: Mapping[str, Sequence[str]], text: str) -> Formula | None:
    """The reading the roles alone give, for a command without order or time words.

    Every goal visited (any order), every avoided place avoided throughout,
    every stay-within place held throughout; None when a place has another
    role or the command has a word of order or time.
    """
    if _ORDER.search(text):
        return None
    parts = held_parts(roles)
    if not parts:
        return None
    return canonical(parts[0] if len(parts) == 1 else And(tuple(parts)))


_AFTERWARDS = re.compile(
    r"\b(?:afterwards?|after that|again|for good|from then on|anymore|any more|thereafter|"
    r"ever again|from that point on)\b",
    re.IGNORECASE,
)


def condition_reading(roles: Mapping[str, Sequence[str]], text: str) -> Formula | None:
    """The reading of "if / whenever you visit X, ..." with one condition and one other place.

    "whenever you visit X, go to Y" → ``G(x -> F(y))``; "if you visit X,
    never enter Y afterwards" → ``G(x -> X(G(!y)))``. None for other
    commands. Offered when asking, never flown on its own.
    """
    if len(roles) != 2:
        return None
    cond = [p for p, r in roles.items() if set(r) == {"condition"}]
    other = [p for p, r in roles.items() if p not in cond]
    if len(cond) != 1 or len(other) != 1:
        return None
    x, y = Prop(cond[0]), Prop(other[0])
    kinds = set(roles[other[0]])
    if kinds == {"goal"}:
        return Always(Implies(x, Eventually(y)))
    if kinds == {"avoid"} and _AFTERWARDS.search(text):
        return Always(Implies(x, Next(Always(Not(y)))))
    return None


def _contradiction(roles: Mapping[str, Sequence[str]], text: str) -> bool:
    """A place both to visit and never to enter, with no limit in time."""
    both = any({"goal", "avoid"} <= set(r) for r in roles.values())
    return both and _ORDER.search(text) is None


def _groups(cands: Sequence[Candidate]) -> list[tuple[Formula, float]]:
    """Distinct readings with their probability shares, most probable first."""
    probs: dict[str, float] = {}
    formulas: dict[str, Formula] = {}
    for c in cands:
        f = canonical(from_tokens(list(c.tokens)))
        key = to_str(f)
        formulas.setdefault(key, f)
        probs[key] = probs.get(key, 0.0) + math.exp(c.logp)
    total = sum(probs.values()) or 1.0
    ranked = sorted(probs, key=lambda k: -probs[k])
    return [(formulas[k], probs[k] / total) for k in ranked]


def _fits(
    f: Formula, roles: Mapping[str, Sequence[str]], text: str, order: OrderCues | None
) -> bool:
    """Whether reading ``f`` agrees with the roles and keeps the order the words state."""
    if not agrees(f, roles, not limited(text)):
        return False
    return order is None or not order_disagreements(f, order)


def choose(
    cands: Sequence[Candidate],
    roles: Mapping[str, Sequence[str]],
    text: str,
    order: OrderCues | None = None,
) -> tuple[Reading | None, list[Reading]]:
    """The reading to fly, or None and the readings to ask about (best first).

    Parameters
    ----------
    cands : sequence of Candidate
        The decoder's n-best.
    roles : mapping
        Mention name (``p1``…) → the roles of its mentions.
    text : str
        The utterance (for its words of order and time).
    order : OrderCues, optional
        The orders the words state (:func:`navchat.nl.order.order_cues`).
    """
    groups = _groups(cands)
    share = {to_str(f): p for f, p in groups}
    by_roles = role_reading(roles, text)
    if order is not None and order.either:
        by_roles = choice_reading(roles, order)  # "X or Y" is a choice, not a list
    elif by_roles is None and order is not None:
        by_roles = ordered_reading(roles, order) or until_reading(roles, order.until)
    if by_roles is None:
        by_roles = condition_reading(roles, text)
    if by_roles is not None and _contradiction(roles, text):
        return Reading(by_roles, share.get(to_str(by_roles), 0.0), "roles"), []
    fitting = [Reading(f, p) for f, p in groups if _fits(f, roles, text, order)]
    if fitting:
        best = fitting[0]
        others = [r.confidence for r in fitting[1:]]
        if best.confidence >= MARGIN * max(others, default=0.0) and (
            best.confidence >= FLOOR * groups[0][1]
        ):
            return best, []
    options = list(fitting[:3])
    if by_roles is not None and all(to_str(o.formula) != to_str(by_roles) for o in options):
        options.insert(0, Reading(by_roles, share.get(to_str(by_roles), 0.0), "roles"))
    if len(options) < 2:
        seen = {to_str(o.formula) for o in options}
        # the model's own best, though the words rule it out: offered marked so
        options += [Reading(f, p, "unfit") for f, p in groups if to_str(f) not in seen][
            : 2 - len(options)
        ]
    return None, options[:3]


def sure_alone(
    cand: Candidate,
    roles: Mapping[str, Sequence[str]],
    text: str,
    order: OrderCues | None = None,
) -> Reading | None:
    """The greedy reading when no n-best could change :func:`choose`'s answer, else None.

    A formula sequence of probability ``p >= MARGIN / (1 + MARGIN)`` leaves at
    most ``1 - p <= p / MARGIN`` to every other sequence together, so no other
    reading can come within :data:`MARGIN` of it. When it also agrees with the
    roles and is no contradiction, :func:`choose` over any n-best would fly it;
    the beam is then skipped. The confidence is its absolute probability (the
    beam's share of the same reading is never smaller).
    """
    p = math.exp(cand.logp)
    if p < MARGIN / (1.0 + MARGIN):
        return None
    if role_reading(roles, text) is not None and _contradiction(roles, text):
        return None
    f = canonical(from_tokens(list(cand.tokens)))
    return Reading(f, p) if _fits(f, roles, text, order) else None


def add_return(f: Formula, start: str) -> Formula:
    """``f`` and, after every place it visits, a visit of the start proposition ``start``.

    A sequence ``F(a & F(b))`` becomes ``F(a & F(b & F(start)))``; any other
    visited place ``x`` adds ``F(x & F(start))``, so the route ends at the start.
    """
    s = Prop(start)
    parts = list(f.args) if isinstance(f, And) else [f]
    covered: set[str] = set()
    out: list[Formula] = []
    for part in parts:
        extended = _extend_chain(part, s)
        if extended is not None:
            out.append(extended)
            covered |= set(propositions(part))
        else:
            out.append(part)
    from navchat.nl.roles import occurrences

    for name, (pos, _, held, _) in occurrences(f).items():
        if pos and not held and name not in covered:
            out.append(Eventually(And((Prop(name), Eventually(s)))))
    if not any(start in propositions(p) for p in out):
        out.append(Eventually(s))
    return canonical(out[0] if len(out) == 1 else And(tuple(out)))


def _extend_chain(f: Formula, s: Prop) -> Formula | None:
    """``F(x & F(y))`` → ``F(x & F(y & F(s)))``; None for other shapes."""
    if not isinstance(f, Eventually):
        return None
    g = f.arg
    if isinstance(g, Prop):
        return Eventually(And((g, Eventually(s))))
    if isinstance(g, And) and len(g.args) == 2 and isinstance(g.args[0], Prop):
        inner = _extend_chain(g.args[1], s)
        return None if inner is None else Eventually(And((g.args[0], inner)))
    return None
