"""Where an "avoid X until Y" ends, and whether a reading ends it there.

The roles (:mod:`navchat.nl.roles`) say that X is avoided and Y visited; they
do not say which visit ends the avoiding. The model can move the end to
another place of the command: "go to Warren and avoid Pawtucket until you
reach Cumberland" read as ``!Pawtucket U Warren``, a route that may cross
Pawtucket before Cumberland. A reading that ends an avoiding the words tie to
a place anywhere else is not flown; one that avoids X throughout still is
(it keeps out longer than asked, never less).

A cue: a mention whose role is *avoid* (and the places listed with it,
"avoid X and Z until Y"), then the next mention with only "until" or "till"
and words of arriving between ("until you reach", "till you get to", "until
you have visited").

>>> until_pairs("avoid X until you reach Y", [(6, 7), (24, 25)], ["avoid", "goal"], [1, 2])
frozenset({('p1', 'p2')})
>>> from navchat.ltl.formula import parse
>>> until_disagreements(parse("(!p1 U p3) & F(p3 & F(p2))"), frozenset({("p1", "p2")}))
['p1 is to be avoided until p2 but the reading ends it elsewhere']
>>> until_disagreements(parse("(!p1 U p2) & F(p2 & F(p3))"), frozenset({("p1", "p2")}))
[]
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence, Set

from navchat.ltl.formula import Always, And, Eventually, Formula, Not, Prop, Until, WeakUntil
from navchat.ltl.occurrences import occurrences
from navchat.nl.roles import LIST_ONLY, children

__all__ = ["until_disagreements", "until_pairs", "until_reading"]

_UNTIL = re.compile(
    r"^\s*,?\s*(?:all the way\s+|right\s+|at least\s+)?(?:until|till|til|up until|up to when)\s+"
    r"(?:(?:you|we|it|the robot|the drone|they)\s+)?(?:(?:have|has|are|is|finally|first)\s+)?"
    r"(?:reach\w*|get(?:s|ting)? (?:to|into|in)|got to|arriv\w* (?:at|in)|mak\w* it to|visit\w*|"
    r"been (?:to|in|through)|hit\w*|com\w* to|go(?:es|ne|ing)? (?:to|through|into)|"
    r"pass\w*(?: (?:through|by))?|cross\w*(?: into)?|enter\w*|"
    r"(?:fly|flies|flying|flown|drive\w*) (?:to|over|into))?"
    r"\s*(?:the\s+)?$"
)


def until_pairs(
    text: str, spans: Sequence[tuple[int, int]], roles: Sequence[str], numbers: Sequence[int]
) -> frozenset[tuple[str, str]]:
    """Pairs ``(x, y)`` over mention names (``p1``…): the words avoid x until y.

    Parameters are those of :func:`navchat.nl.order.order_cues`.
    """
    low = text.lower().replace("\u2019", "'")
    name = [f"p{k}" for k in numbers]
    pairs: set[tuple[str, str]] = set()
    for j in range(1, len(spans)):
        if roles[j] == "avoid" or not _UNTIL.match(low[spans[j - 1][1] : spans[j][0]]):
            continue
        k = j - 1
        while k >= 0 and roles[k] == "avoid":
            if name[k] != name[j]:
                pairs.add((name[k], name[j]))
            if k == 0 or not LIST_ONLY.fullmatch(low[spans[k - 1][1] : spans[k][0]]):
                break
            k -= 1
    return frozenset(pairs)


def until_disagreements(f: Formula, pairs: Set[tuple[str, str]]) -> list[str]:
    """Why reading ``f`` ends an avoiding elsewhere than the words say (empty: it does not).

    A pair ``(x, y)`` is kept by an until whose left side keeps out of x and
    whose right side reaches y, or by avoiding x throughout (``G(!x)``).
    """
    occ = occurrences(f)
    kept = _ends(f)
    return [f"{x} is to be avoided until {y} but the reading ends it elsewhere"
            for x, y in sorted(pairs)
            if (x, y) not in kept and not occ.get(x, (False,) * 4)[3]]  # fmt: skip


def _ends(f: Formula) -> set[tuple[str, str]]:
    """Pairs (x, y) of every until of ``f`` whose left side has ``!x`` and right side ``y``."""
    out: set[tuple[str, str]] = set()
    stack = [f]
    while stack:
        g = stack.pop()
        if isinstance(g, Until | WeakUntil):
            left = {n for n, (_, neg, _, _) in occurrences(g.left).items() if neg}
            right = {n for n, (pos, _, _, _) in occurrences(g.right).items() if pos}
            out |= {(x, y) for x in left for y in right}
        stack.extend(children(g))
    return out


def until_reading(
    roles: Mapping[str, Sequence[str]], pairs: Set[tuple[str, str]]
) -> Formula | None:
    """The reading of "go to Z and avoid X until you reach Y", built from the words.

    ``(!x U y)`` for each place ``y`` that ends an avoiding (with every ``x``
    it ends), ``F(z)`` for every other goal, ``G(!w)`` for every other
    avoided place; None when there is no such pair or a place has another
    role. Offered when asking, never flown on its own.

    >>> from navchat.ltl.formula import to_str
    >>> to_str(until_reading({"p1": ["goal"], "p2": ["avoid"], "p3": ["goal"]},
    ...                      {("p2", "p3")}))
    '(!p2 U p3) & F(p1)'
    """
    if not pairs:
        return None
    ends = {y for _, y in pairs}
    avoided = {x for x, _ in pairs}
    parts: list[Formula] = []
    for y in sorted(ends, key=_number):
        xs = sorted((x for x, y2 in pairs if y2 == y), key=_number)
        left: Formula = Not(Prop(xs[0])) if len(xs) == 1 else And(tuple(Not(Prop(x)) for x in xs))
        parts.append(Until(left, Prop(y)))
    for name in sorted(roles, key=_number):
        kinds = set(roles[name])
        if name in ends and kinds <= {"goal", "through"}:
            continue
        if name in avoided and kinds == {"avoid"}:
            continue
        if kinds <= {"goal", "through"} and kinds:
            parts.append(Eventually(Prop(name)))
        elif kinds == {"avoid"}:
            parts.append(Always(Not(Prop(name))))
        else:
            return None
    return parts[0] if len(parts) == 1 else And(tuple(parts))


def _number(name: str) -> int:
    return int(name[1:])
