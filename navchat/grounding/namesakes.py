"""Namesakes in two states: "Scituate" is a town in Rhode Island and one in Massachusetts.

A name said without its state that names towns (or villages) in two or more
states is not flown to silently. The grounding lists the namesakes, one per
state, nearest the start first (:func:`find_namesakes`), and
:func:`check_namesakes` refuses to plan a visit to such a place with an
:class:`~navchat.errors.AmbiguousPlaceError` whose candidates say how to name
each one ("Scituate, RI"), unless the nearest namesake is plainly meant:
nearer and clearly larger than every other ("Lincoln" from Providence is
Lincoln, RI, not the smaller Lincoln, MA 65 km away; but "Scituate" asks,
since Scituate, MA outnumbers Scituate, RI). A place that is only avoided
is safe to leave ambiguous: every namesake is avoided.

The state of a feature is read off the map: ``is_in:state`` or
``addr:state`` on the feature, else that of the city it lies in.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

from navchat.errors import AmbiguousPlaceError, UnknownPlaceError
from navchat.grounding.result import Candidate, Grounding, Namesake
from navchat.ltl.ast import Formula
from navchat.ltl.occurrences import occurrences
from navchat.maps.hmap import haversine_m
from navchat.maps.states import state_of

__all__ = [
    "PROMINENCE",
    "check_namesakes",
    "find_namesakes",
    "in_state",
    "plain_meaning",
    "question",
    "state_of",
]

# How a key matched when it is the name said (matching.name_matches).
_NAMED = frozenset({"exact", "form", "short form"})
#: A namesake is plainly meant when it is the nearest and this many times as populous as
#: every other (Lincoln, RI: 22,500 against Lincoln, MA: 7,000).
PROMINENCE = 1.5
_AREA_LEVELS = ("city", "neighbourhood")


def in_state(r: Any, text: str, located: list[Any], state: str) -> list[Any]:
    """The located matches that lie in ``state`` ("Scituate, RI" keeps Rhode Island's).

    A map that records no state keeps every match.

    Raises
    ------
    UnknownPlaceError
        When the map records states and none of the matches lies in ``state``.
    """
    states = [state_of(r.hmap, c[4], c[5]) for c in located]
    if not state or not any(states):
        return located
    kept = [c for c, s in zip(located, states, strict=True) if s == state]
    if not kept:
        elsewhere = sorted({s for s in states if s})
        msg = (
            f"no place matching {text!r} lies in {state} on this map"
            f" (there is one in {', '.join(elsewhere)}); check the state"
        )
        raise UnknownPlaceError(msg)
    return kept


def find_namesakes(
    r: Any,
    located: list[Any],
    via: Mapping[int, str],
    origin: tuple[float, float] | None,
) -> tuple[Namesake, ...]:
    """The towns and villages in different states the best name match names, or ().

    Only an exact or typed-form name counts (a look-alike is flagged
    approximate instead); one namesake per state, a town before a village,
    the nearest first.
    """
    best = located[0]
    if via.get(best[3]) not in _NAMED:
        return ()
    same = sorted(
        (c for c in located if c[0] >= best[0] and c[4] in _AREA_LEVELS),
        key=lambda c: (c[1], c[2], c[3], c[5]),
    )
    by_state: dict[str, Any] = {}
    for c in same:
        state = state_of(r.hmap, c[4], c[5])
        if state and state not in by_state:
            by_state[state] = c
    if len(by_state) < 2:
        return ()
    lat, lon = origin or r.hmap.center
    out = []
    for state, c in by_state.items():
        cand = replace(r._candidate(c[0], c[3], c[4], c[5]), state=state)
        km = float(haversine_m(lat, lon, cand.feature.lat, cand.feature.lon)) / 1000
        out.append(Namesake(cand, state, km, f"{cand.feature.name}, {state}"))
    return tuple(sorted(out, key=lambda n: (n.km, n.state)))


def _population(n: Namesake) -> int | None:
    raw = str(n.candidate.feature.tags.get("population", "")).replace(",", "").strip()
    return int(raw) if raw.isdigit() else None


def plain_meaning(namesakes: Sequence[Namesake]) -> Namesake | None:
    """The namesake a name said without its state plainly means, or None (then ask).

    A person near Lincoln, RI who says "Lincoln" means Lincoln, RI: the
    nearest namesake, when it is also the most populous by a clear margin
    (:data:`PROMINENCE`). When a farther namesake is as large or larger
    ("Scituate": Scituate, MA outnumbers Scituate, RI), or a population is
    unknown, nothing is plain and the command asks.
    """
    if len(namesakes) < 2:
        return None
    near, rest = namesakes[0], namesakes[1:]
    pop = _population(near)
    others = [_population(n) for n in rest]
    if pop is None or any(p is None for p in others):
        return None
    return near if all(pop >= PROMINENCE * (p or 0) for p in others) else None


def _settle_on(g: Grounding, meant: Namesake) -> Grounding:
    """Ground to the namesake meant only, and say so (the others stay in the record)."""
    others = ", ".join(n.describe() for n in g.namesakes if n is not meant)
    kept = tuple(c for c in g.candidates if _state(c) == meant.state) or (meant.candidate,)
    note = f"{meant.expression}, the nearer and larger; there is also {others}"
    return replace(g, candidates=kept, namesake_note=note)


def _state(c: Candidate) -> str:
    tags = c.feature.tags
    return c.state or str(tags.get("is_in:state") or tags.get("addr:state") or "")


def question(g: Grounding) -> str:
    """``Did you mean (1) Scituate, RI (19 km) or (2) Scituate, MA (70 km)?``"""
    said = " or ".join(f"({i}) {n.describe()}" for i, n in enumerate(g.namesakes, 1))
    return f"Did you mean {said}?"


def check_namesakes(formula: Formula, groundings: Mapping[str, Grounding]) -> dict[str, Grounding]:
    """The groundings to plan with, once no place to visit is a namesake in two states.

    A proposition that is only avoided ("never enter Scituate") is bound
    to every namesake: avoiding both is safe. A place to visit whose
    nearest namesake is plainly meant (:func:`plain_meaning`: "Lincoln"
    near Providence) is grounded to it alone, and its record says so.

    Raises
    ------
    AmbiguousPlaceError
        When a place the robot may visit or stay in is named without its
        state and names places in two states; the error lists them.
    """
    occ = occurrences(formula)
    out = dict(groundings)
    for letter, g in groundings.items():
        if not g.namesakes:
            continue
        positive = occ.get(letter, (True,))[0]
        meant = plain_meaning(g.namesakes) if g.anchor is None else None
        if positive and meant is not None:
            out[letter] = _settle_on(g, meant)
            continue
        if positive:
            first = g.namesakes[0].expression
            msg = (
                f"{letter} = {g.expression!r} names places in {len(g.namesakes)} states: "
                f"{question(g)[len('Did you mean ') : -1]}; say which, e.g. {first!r}"
            )
            candidates = tuple(n.to_dict() for n in g.namesakes)
            raise AmbiguousPlaceError(msg, candidates, letter)
        have = {(c.feature.level, c.feature.index) for c in g.candidates}
        extra = tuple(
            n.candidate
            for n in g.namesakes
            if (n.candidate.feature.level, n.candidate.feature.index) not in have
        )
        # "the school in Scituate": its candidates already lie in every Scituate.
        extra = () if g.anchor is not None else extra
        out[letter] = replace(g, candidates=g.candidates + extra, avoid_every_namesake=True)
    return out
