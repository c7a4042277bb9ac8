"""The order the words put places in, and whether a reading keeps it.

The roles (:mod:`navchat.nl.roles`) say what each place is for; they say
nothing of order, and the model can drop or reverse one: "first check out X,
then look for Y, finally scout out Z" read as visiting all three in any
order, "before going to Hopkinton, visit Richmond" read as Hopkinton first.
A reading that loses an order the words state plainly is not flown
(:func:`order_disagreements`); the translator takes another of its readings
or asks.

Only plain statements count, between two places to visit (goal or through),
next to each other in the command (the *gap* is the text between them):

- forward, the first named is visited first: "then", "after that",
  "afterwards", "next", "finally", "followed by", "before", "on the way to"
  ("go to X before Y", "X, and then Y", "go through X on the way to Y",
  "use X to get to Y");
- backward, the second named is visited first: "after you visit", "after
  visiting", "but first", "only after", "not before", "once you have",
  "via", "through", "by way of", "on the way" not followed by "to" ("go to
  X after you visit Y", "go to X via Y", "go to X and on the way visit Y");
- a command that opens with "before ..." puts the next place first ("before
  going to Hopkinton, visit Richmond"); one that opens with "after ..." puts
  the opening place first;
- a list followed by "in that order", "in this order", "in sequence", "one
  after another": the list in the order named; followed by "in any order",
  "in whatever order", "in no particular order": no order among them.

A gap with cues both ways states nothing. An order stated next to a list holds
for every place of it ("go to Warren, but first Bristol and Barrington").

>>> cues = order_cues("first check out X, then look for Y", [(16, 17), (33, 34)],
...                   ["goal", "goal"], [1, 2])
>>> sorted(cues.before)
[('p1', 'p2')]
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence, Set
from dataclasses import dataclass, field
from itertools import pairwise

from navchat.ltl.formula import Always, And, Eventually, Formula, Not, Or, Prop, Until, propositions
from navchat.nl.until import until_disagreements, until_pairs

__all__ = [
    "OrderCues",
    "choice_reading",
    "held_parts",
    "order_cues",
    "order_disagreements",
    "ordered_reading",
    "precedences",
]

# Roles of places a route visits in some order ("after you visit X, go to Y": X first).
_VISIT = frozenset({"goal", "through", "after"})
_FORWARD = re.compile(
    r"\b(?:then|after that|after this|afterwards?|next|finally|lastly|subsequently|"
    r"followed by|later|(?<!not )before(?! that| this|hand)|on (?:the|your|its) way to|"
    r"en route to|on the road to|to get to|to reach|to make it to|"
    r"on (?:the|your|its) way (?:back|home))\b"
)
_BACKWARD = re.compile(
    r"\b(?:after (?:you|we|it|visiting|going|having|reaching|passing|stopping|checking|hitting|"
    r"seeing|touring|swinging|dropping|getting|picking|searching|finding|exploring|surveying|"
    r"inspecting)|(?:but|and|,)\s+first\b(?!\s*,?\s*(?:and )?then)|first,? though|only after|"
    r"once you(?:'ve| have| visit| reach| get)|before (?:that|this)|beforehand|"
    r"not before|no sooner than|via|through|thru|by way of|"
    r"on (?:the|your|its) way(?! to| back| home)|"
    r"en route(?! to))\b"
)
_OPEN_BEFORE = re.compile(r"^\W*(?:\w+\W+){0,3}?before\b")
_OPEN_AFTER = re.compile(r"^\W*(?:\w+\W+){0,3}?after\b(?! that| this)")
_CLAUSE = re.compile(r"[,;.:]")
_OR = re.compile(r"\s*,?\s*or\s+(?:else\s+)?")
_LIST = re.compile(r"\s*(?:,|,?\s*(?:and|&|as well as|plus))\s*")
_IN_ORDER = re.compile(
    r"^\W*(?:(?:and|please|but)\s+)?(?:(?:in|at)\s+(?:(?:that|this|the|the same|exactly that|"
    r"exactly this|exactly the)\s+)?(?:exact\s+|specific\s+|strict\s+|given\s+|listed\s+|same\s+)?"
    r"(?:order|sequence)(?!\s+to\b)|one after (?:the )?(?:other|another)|sequentially|"
    r"in turn|respectively)"
)
_ANY_ORDER = re.compile(
    r"^\W*(?:(?:and|please|but)\s+)?(?:in\s+(?:any|whatever|whichever|no particular|random)\s+"
    r"(?:order|sequence)|(?:the\s+)?order (?:doesn'?t|does not|won'?t|will not) matter)"
)


@dataclass(frozen=True)
class OrderCues:
    """Orders the words state, over mention names (``p1``…).

    ``before`` holds pairs ``(x, y)``: x is to be visited before y.
    ``unordered`` holds groups that may be visited in any order.
    ``either`` holds groups of places to visit joined by "or" ("go to X or
    Y"): a choice, which a reading must keep as one (``F(x | y)``).
    ``until`` holds pairs ``(x, y)``: x is avoided until y
    (:func:`navchat.nl.until.until_pairs`).
    """

    before: frozenset[tuple[str, str]] = field(default_factory=frozenset)
    unordered: tuple[frozenset[str], ...] = ()
    either: tuple[frozenset[str], ...] = ()
    until: frozenset[tuple[str, str]] = field(default_factory=frozenset)


def _gap_order(gap: str) -> int:
    """+1 forward, -1 backward, 0 nothing (or both) for the text between two places."""
    fwd = _FORWARD.search(gap) is not None
    back = _BACKWARD.search(gap) is not None
    return 0 if fwd == back else (1 if fwd else -1)


def _runs(low: str, spans: Sequence[tuple[int, int]], visit: list[bool]) -> list[list[int]]:
    """Maximal lists of places to visit joined only by commas and "and"."""
    runs: list[list[int]] = []
    for i in range(len(spans)):
        joined = i > 0 and visit[i - 1] and _LIST.fullmatch(low[spans[i - 1][1] : spans[i][0]])
        if visit[i] and joined:
            runs[-1].append(i)
        elif visit[i]:
            runs.append([i])
    return runs


def order_cues(
    text: str, spans: Sequence[tuple[int, int]], roles: Sequence[str], numbers: Sequence[int]
) -> OrderCues:
    """The orders ``text`` states between its place mentions.

    Parameters
    ----------
    text : str
        The command.
    spans : sequence of (start, end)
        The place mentions, in order.
    roles : sequence of str
        Each mention's role (:func:`navchat.nl.roles.read_roles`).
    numbers : sequence of int
        Each mention's place number (``1`` is ``p1``; a place named twice has one number).
    """
    low = text.lower().replace("\u2019", "'")
    visit = [r in _VISIT for r in roles]
    name = [f"p{k}" for k in numbers]
    before: set[tuple[str, str]] = set()
    run_of = {i: run for run in _runs(low, spans, visit) for i in run}
    for i in range(1, len(spans)):
        if not (visit[i - 1] and visit[i]) or name[i - 1] == name[i]:
            continue
        way = _gap_order(low[spans[i - 1][1] : spans[i][0]])
        # The order holds for a whole list on either side: "go to X, but first Y and Z".
        left, right = run_of[i - 1], run_of[i]
        pairs = {(name[a], name[b]) for a in left for b in right if name[a] != name[b]}
        before |= pairs if way > 0 else {(y, x) for x, y in pairs} if way < 0 else set()
    if len(spans) >= 2 and visit[0] and visit[1] and name[0] != name[1]:
        opening = low[: spans[0][0]]
        gap = low[spans[0][1] : spans[1][0]]
        plain = not _FORWARD.search(gap) and not _BACKWARD.search(gap)
        if plain and not _LIST.fullmatch(gap):
            if _OPEN_BEFORE.match(opening):
                before.add((name[1], name[0]))
            elif _OPEN_AFTER.match(opening):
                before.add((name[0], name[1]))
    unordered: list[frozenset[str]] = []
    for run in _runs(low, spans, visit):
        if len(run) < 2:
            continue
        nxt = spans[run[-1] + 1][0] if run[-1] + 1 < len(spans) else len(text)
        after = low[spans[run[-1]][1] : nxt]
        if _IN_ORDER.match(after):
            before |= {(name[a], name[b]) for a, b in pairwise(run)}
        elif _ANY_ORDER.match(after):
            unordered.append(frozenset(name[i] for i in run))
    either = _choices(low, spans, visit, name)
    until = until_pairs(text, spans, roles, numbers)
    if any((y, x) in before for x, y in before):
        return OrderCues(either=either, until=until)  # the words contradict themselves on order
    return OrderCues(frozenset(before), tuple(unordered), either, until)


def _choices(
    low: str, spans: Sequence[tuple[int, int]], visit: list[bool], name: list[str]
) -> tuple[frozenset[str], ...]:
    """Places to visit joined by "or" (and commas before it): "X, Y or Z"."""
    out: list[frozenset[str]] = []
    group: list[int] = []
    for i in range(1, len(spans)):
        gap = low[spans[i - 1][1] : spans[i][0]]
        joined = visit[i - 1] and visit[i]
        if joined and _OR.fullmatch(gap):
            group = group or [i - 1]
            group.append(i)
            out.append(frozenset(name[j] for j in group))
            group = []
        elif joined and gap.strip() == ",":
            group = group or [i - 1]
            group.append(i)
        else:
            group = []
    return tuple(g for g in out if len(g) > 1)


def precedences(f: Formula) -> frozenset[tuple[str, str]]:
    """Pairs ``(x, y)`` such that reading ``f`` visits ``x`` before ``y``.

    Read from the shapes the translator writes: a sequence ``F(x & F(... y
    ...))`` and a wait ``!y U x``.

    >>> from navchat.ltl.formula import parse
    >>> sorted(precedences(parse("F(a & F(b & F(c))) & (!d U a)")))
    [('a', 'b'), ('a', 'c'), ('a', 'd'), ('b', 'c')]
    """
    out: set[tuple[str, str]] = set()

    def walk(g: Formula) -> None:
        if isinstance(g, And):
            for a in g.args:
                walk(a)
        elif isinstance(g, Eventually) and isinstance(g.arg, And):
            heads = [x for a in g.arg.args if _is_place(a) for x in propositions(a)]
            for a in g.arg.args:
                if isinstance(a, Eventually):
                    later = propositions(a)
                    out.update((h, z) for h in heads for z in later if z != h)
                    walk(a)
        elif (isinstance(g, Until) and _is_place(g.left)) or (
            isinstance(g, Until) and (isinstance(g.left, Not) and _is_place(g.left.arg))
        ):
            # !y U x: x comes first; y U x (wait in y): y comes first.
            left = propositions(g.left)
            first = g.right.args if isinstance(g.right, And) else (g.right,)
            firsts = {x for a in first if _is_place(a) for x in propositions(a)}
            if isinstance(g.left, Not):
                out.update((x, y) for x in firsts for y in left if x != y)
            else:
                out.update((y, x) for x in firsts for y in left if x != y)
            walk(g.right)

    walk(f)
    return _closure(out)


def _choices_in(f: Formula) -> list[Formula]:
    """Every disjunction in ``f``."""
    out: list[Formula] = []

    def walk(g: Formula) -> None:
        if isinstance(g, Or):
            out.append(g)
        for child in getattr(g, "args", ()) or ():
            walk(child)
        for attr in ("arg", "left", "right"):
            if hasattr(g, attr):
                walk(getattr(g, attr))

    walk(f)
    return out


def _is_place(g: Formula) -> bool:
    """A proposition, or a choice of propositions (``a | b``)."""
    return isinstance(g, Prop) or (isinstance(g, Or) and all(isinstance(a, Prop) for a in g.args))


def _closure(pairs: set[tuple[str, str]]) -> frozenset[tuple[str, str]]:
    """Everything the pairs imply: x before y before z puts x before z."""
    out = set(pairs)
    while True:
        more = {(x, z) for x, y in out for y2, z in out if y == y2 and x != z} - out
        if not more:
            return frozenset(out)
        out |= more


def order_disagreements(f: Formula, cues: OrderCues) -> list[str]:
    """Why reading ``f`` loses an order the words state (empty: it keeps them)."""
    prec = precedences(f)
    why = [f"{x} is to come before {y} but the reading does not say so"
           for x, y in sorted(cues.before) if (x, y) not in prec]  # fmt: skip
    for group in cues.unordered:
        if any(x in group and y in group for x, y in prec):
            names = ", ".join(sorted(group))
            why.append(f"{names} may come in any order but the reading orders them")
    for group in cues.either:
        if not any(group <= set(propositions(g)) for g in _choices_in(f)):
            names = " or ".join(sorted(group))
            why.append(f"the command offers a choice ({names}) but the reading drops it")
    return why + until_disagreements(f, cues.until)


def ordered_reading(roles: Mapping[str, Sequence[str]], cues: OrderCues) -> Formula | None:
    """The sequence the words give when every place is to be visited in a stated order.

    ``F(x1 & F(x2 & ...))`` when each place has only goal or through roles and
    the stated orders chain all of them; else None. Offered when asking, never
    flown on its own.

    >>> from navchat.ltl.formula import to_str
    >>> print(to_str(ordered_reading({"p1": ["goal"], "p2": ["goal"]},
    ...                       OrderCues(frozenset({("p2", "p1")})))))
    F(p2 & F(p1))
    """
    places = list(roles)
    if len(places) < 2 or any(not set(r) <= {"goal", "through"} for r in roles.values()):
        return None
    prec = _closure(set(cues.before))
    chain = sorted(places, key=lambda x: -sum((x, y) in prec for y in places))
    if any((a, b) not in prec for a, b in pairwise(chain)):
        return _partial_order(places, prec)
    f: Formula = Eventually(Prop(chain[-1]))
    for x in reversed(chain[:-1]):
        f = Eventually(And((Prop(x), f)))
    return f


def _partial_order(places: list[str], prec: Set[tuple[str, str]]) -> Formula | None:
    """``F(b & F(a)) & F(c & F(a))`` when the stated orders are no chain ("a, but first b and c").

    One ``F(x & F(y))`` for each order not implied by two others, every
    other place ``F(z)``; None when nothing is ordered.
    """
    direct = sorted((x, y) for x, y in prec if not any((x, z) in prec and (z, y) in prec
                                                       for z in places))  # fmt: skip
    if not direct:
        return None
    ordered = {p for pair in direct for p in pair}
    parts: list[Formula] = [Eventually(And((Prop(x), Eventually(Prop(y))))) for x, y in direct]
    parts += [Eventually(Prop(z)) for z in places if z not in ordered]
    return parts[0] if len(parts) == 1 else And(tuple(parts))


def choice_reading(roles: Mapping[str, Sequence[str]], cues: OrderCues) -> Formula | None:
    """The reading of "go to X or Y" (and places avoided or held throughout).

    ``F(x | y)`` for each stated choice, ``F(z)`` for every other goal,
    ``G(!w)`` for every avoided place, ``G(v)`` for a place to stay in; None
    when there is no choice or a place has another role. Offered when
    asking, never flown on its own.

    >>> from navchat.ltl.formula import to_str
    >>> to_str(choice_reading({"p1": ["goal"], "p2": ["goal"], "p3": ["avoid"]},
    ...                       OrderCues(either=(frozenset({"p1", "p2"}),))))
    'F(p1 | p2) & G(!p3)'
    """
    if not cues.either or cues.before:
        return None
    if any(len(set(r)) != 1 for r in roles.values()):
        return None
    rest = held_parts(roles, set().union(*cues.either))
    if rest is None:
        return None
    parts: list[Formula] = [Eventually(Or(tuple(Prop(x) for x in sorted(g)))) for g in cues.either]
    parts += rest
    return parts[0] if len(parts) == 1 else And(tuple(parts))


def held_parts(
    roles: Mapping[str, Sequence[str]], chosen: Set[str] = frozenset()
) -> list[Formula] | None:
    """The reading the roles alone give, one part per role, in place order.

    ``F(x)`` for every goal not among ``chosen``, ``G(!x)`` for every place to
    avoid, ``G(x)`` for every place to stay in; None when a place has no role
    or another one.
    """
    parts: list[Formula] = []
    for name in sorted(roles, key=lambda p: int(p[1:])):
        kinds = set(roles[name])
        if not kinds or not kinds <= {"goal", "avoid", "within"}:
            return None
        if "goal" in kinds and name not in chosen:
            parts.append(Eventually(Prop(name)))
        if "avoid" in kinds:
            parts.append(Always(Not(Prop(name))))
        if "within" in kinds:
            parts.append(Always(Prop(name)))
    return parts
