"""``Task``: a formula, its bound places and the labelled map, prepared once for any planner.

:func:`prepare` is the shared front of every planner (exact and the paper's):
parse and check the formula, resolve the bindings, build the DFA (of the
formula whose forbidden places are dilated by the clearance), label the map's
landmarks and edges, and find the landmarks reachable from the start.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from navchat.errors import AmbiguousPlaceError, BadInputError, UnreachableError
from navchat.ltl.dfa import DFA, to_dfa
from navchat.ltl.formula import Formula, parse, propositions, to_str
from navchat.maps.hmap import Feature, HierarchicalMap
from navchat.maps.states import state_of
from navchat.planner.bind import resolve, resolve_bindings
from navchat.planner.clearance import DEFAULT_CLEARANCE_M, dilate, near_formula
from navchat.planner.labels import (
    EdgeLetters,
    Region,
    edge_letters,
    point_mask,
    region_of,
    segment_sequences,
)
from navchat.planner.nearby import nearest

__all__ = ["Task", "never_met", "parse_start", "prepare"]

_START_CANDIDATES = 16
_MAP_MARGIN_DEG = 0.02  # about 2 km beyond the outermost location


@dataclass(frozen=True, eq=False)
class Task:
    """Everything a planner needs, prepared once.

    Attributes
    ----------
    hmap : HierarchicalMap
    formula : Formula
    dfa : DFA
    bound : dict of str to list of Feature
        In the order of ``dfa.props``.
    regions : list of list of Region
        ``regions[i]`` for ``dfa.props[i]``.
    letters : EdgeLetters
        Landmark labels and edge sequences.
    live : ndarray of bool
        DFA states that can still accept on letters this map produces.
    start : (lat, lon)
    start_letter : int
    q_start : int
        DFA state after reading the start's letter.
    cand_node, cand_q, cand_cost : ndarray
        Landmarks reachable from the start by a straight segment, the DFA
        state on arrival and the segment's length.
    cand_clips : ndarray of bool
        Per candidate: its segment finishes the task only by clipping a goal
        on the way, and ends outside it (the flight would stop outside).
    clearance_m : float
        Metres kept from the places the formula forbids; ``dfa`` is then the
        automaton of the formula whose negative occurrences read places dilated
        by it (:mod:`navchat.planner.clearance`), and ``regions`` are dilated.
    props : tuple of str
        The propositions of ``formula`` (each is also in ``dfa.props``).
    shown_regions : list of list of Region
        Undilated regions of ``props``, for labels and explanations.
    """

    hmap: HierarchicalMap
    formula: Formula
    dfa: DFA
    bound: dict[str, list[Feature]]
    regions: list[list[Region]]
    letters: EdgeLetters
    live: np.ndarray
    start: tuple[float, float]
    start_letter: int
    q_start: int
    cand_node: np.ndarray
    cand_q: np.ndarray
    cand_cost: np.ndarray
    accept_m: float
    map_letters: frozenset[int] = frozenset()
    expressions: dict[str, str] | None = None
    clearance_m: float = 0.0
    props: tuple[str, ...] = ()
    shown_regions: list[list[Region]] | None = None
    cand_clips: np.ndarray | None = None

    def first_candidate(self) -> int:
        """The nearest start candidate whose segment does not stop outside the goal it clips.

        The nearest of all when every one does.
        """
        if self.cand_clips is None or self.cand_clips.all():
            return 0
        return int(np.flatnonzero(~self.cand_clips)[0])


_LATLON = re.compile(r"^\s*(-?\d+(?:\.\d*)?)\s*,\s*(-?\d+(?:\.\d*)?)\s*$")


def _one_start(hmap: HierarchicalMap, name: str) -> Feature:
    """The feature a start name means; a name in two states must say which.

    Raises
    ------
    AmbiguousPlaceError
        When the name is a town (or village) in two states ("Scituate").
    """
    found = resolve(hmap, name)
    areas = [(f, state_of(hmap, f.level, f.index)) for f in found if f.level != "landmark"]
    if len({s for _, s in areas} - {""}) < 2:
        return found[0]
    options = sorted({f"{f.name}, {s}" for f, s in areas if s})
    msg = f"start {name!r} names places in two states; say which: {' or '.join(options)}"
    candidates = tuple(
        {"name": f.name, "state": s, "level": f.level, "lat": f.lat, "lon": f.lon,
         "expression": f"{f.name}, {s}"}
        for f, s in areas
    )  # fmt: skip
    raise AmbiguousPlaceError(msg, candidates)


def _pair(start: object) -> tuple[float, float]:
    """A start given as numbers: exactly two of them, latitude then longitude."""
    try:
        lat, lon = (float(v) for v in start)  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        msg = f"a start is 'LAT,LON', a place name or a (lat, lon) pair, not {start!r}"
        raise BadInputError(msg) from None
    return lat, lon


def parse_start(
    hmap: HierarchicalMap, start: str | tuple[float, float] | None
) -> tuple[float, float]:
    """A start point from ``LAT,LON``, a place name, a pair, or the map's centre.

    Raises
    ------
    BadInputError
        When the point is malformed or outside the map.
    UnknownPlaceError
        When a name matches nothing.
    AmbiguousPlaceError
        When a name is a town in two states ("Lincoln"): say "Lincoln, RI".
    """
    if start is None:
        lat, lon = hmap.center
    elif isinstance(start, str):
        m = _LATLON.match(start)
        if m is not None:
            lat, lon = float(m.group(1)), float(m.group(2))
        else:
            feat = _one_start(hmap, start)
            lat, lon = feat.lat, feat.lon
    else:
        lat, lon = _pair(start)
    if not (-90 <= lat <= 90 and -180 <= lon <= 180):
        msg = f"start {lat},{lon} is not a latitude,longitude pair"
        raise BadInputError(msg)
    x0, y0, x1, y1 = hmap.bbox
    d = _MAP_MARGIN_DEG
    if len(hmap.landmarks) == 0 or not (x0 - d <= lon <= x1 + d and y0 - d <= lat <= y1 + d):
        msg = (
            f"start {lat:.5f},{lon:.5f} is outside the map "
            f"(lat {y0:.3f}..{y1:.3f}, lon {x0:.3f}..{x1:.3f}); choose a start on the map"
        )
        raise BadInputError(msg)
    return (lat, lon)


def _start_moves(
    hmap: HierarchicalMap,
    dfa: DFA,
    regions: list[list[Region]],
    letters: EdgeLetters,
    lat: float,
    lon: float,
    start_letter: int,
) -> tuple[np.ndarray, np.ndarray, list[int], set[int], np.ndarray]:
    """The landmarks a straight first segment reaches, their DFA state on arrival, the letters.

    Returns the candidates, their distances, the state after each first segment,
    every letter the map (and those segments) can produce, and whether each
    segment finishes the task only by clipping a goal and ends outside it.
    """
    q_start = dfa.step(dfa.initial, start_letter)
    lm = hmap.landmarks
    cand, dist = nearest(lm, lat, lon, k=_START_CANDIDATES)
    seqs = segment_sequences(
        regions, np.full(len(cand), lat), np.full(len(cand), lon), lm.lat[cand], lm.lon[cand]
    )
    cand_q = []
    clips = np.zeros(len(cand), np.bool_)
    seen = set(letters.letters) | {start_letter}
    done = dfa.accepting
    for k, seq in enumerate(seqs):
        seq = [start_letter, *seq[1:-1], int(letters.node[cand[k]])]
        seen.update(seq)
        q = q_start
        prev = start_letter
        for m in seq[1:]:
            if m != prev:
                q = dfa.step(q, m)
            prev = m
        cand_q.append(q)
        end = seq[-1]
        # as the graph search's rule for edges: done mid-segment, but not at its end
        at_end = q_start if end == start_letter else dfa.step(q_start, end)
        clips[k] = q in done and q_start not in done and at_end not in done
    return cand, dist, cand_q, seen, clips


def never_met(
    dfa: DFA, seen: frozenset[int] | set[int], live: np.ndarray | None = None
) -> str | None:
    """A set of places the automaton needs at once that this map never has (``a & b``).

    The fewest places among the letters that would move the automaton on
    (from a ``live`` state, when given) but that no point of the map reads;
    None when every such letter is read.
    """
    a = _unseen_letter(dfa, seen, live)
    return None if a is None else " & ".join(sorted(dfa.letter_set(a))) or "nothing true"


def _unseen_letter(
    dfa: DFA, seen: frozenset[int] | set[int], live: np.ndarray | None = None
) -> int | None:
    states = [q for q in range(dfa.n_states) if live is None or live[q]]
    cut = [a for q in states for a in range(dfa.n_letters)
           if int(dfa.table[q, a]) != q and a not in seen]  # fmt: skip
    return min(cut, key=lambda m: (bin(m).count("1"), m)) if cut else None


def _named(props: Sequence[str], bound: Mapping[str, Sequence[Feature]]) -> str:
    """``a (Pawtucket) and b (Butler Hospital, one of 45)``."""

    def one(p: str) -> str:
        feats = bound[p]
        more = f", one of {len(feats)}" if len(feats) > 1 else ""
        return f"{p} ({feats[0].name or feats[0].ref}{more})"

    names = [one(p) for p in props]
    return " and ".join([", ".join(names[:-1]), names[-1]]) if len(names) > 1 else "".join(names)


def _never_had(
    dfa: DFA, seen: frozenset[int] | set[int], near: Mapping[str, str],
    bound: Mapping[str, Sequence[Feature]],
) -> str:  # fmt: skip
    """``: it needs a point in a (…) outside b (…), and this map has none`` (or nothing)."""
    a = _unseen_letter(dfa, seen)
    if a is None:
        return ""
    held = sorted({near.get(p, p) for p in dfa.letter_set(a)})
    others = sorted({near.get(p, p) for p in dfa.props} - set(held))
    if not held:
        return f": it needs a point outside {_named(others, bound)}, and this map has none"
    both = "both " if len(held) == 2 else ("all of " if len(held) > 2 else "")
    outside = f" outside {_named(others, bound)}" if others else ""
    return f": it needs a point in {both}{_named(held, bound)}{outside}, and this map has none"


def _why_not_from_start(
    f: Formula,
    dfa: DFA,
    live: set[int] | frozenset[int],
    seen: frozenset[int] | set[int],
    start_letter: int,
    near: Mapping[str, str],
    bound: Mapping[str, Sequence[Feature]],
    shown: Mapping[str, Sequence[Region]],
    start: tuple[float, float],
    clearance_m: float,
) -> str:
    """Why no route from the start satisfies ``f``, in words, and what to do."""
    inside = [p for i, p in enumerate(dfa.props) if start_letter >> i & 1]
    if dfa.initial not in live:
        need = _never_had(dfa, seen, near, bound)
        return f"no route on this map can satisfy {to_str(f)!r} with these places{need}"
    if not inside:
        places = _named([p for p in dfa.props if p not in near], bound)
        return (
            f"{to_str(f)!r} must already hold at the start, which lies outside "
            f"{places or 'every place'}: no route from here satisfies it; start inside the "
            "place it needs there, or change the task"
        )
    where = ", ".join(f"{near.get(p, p)} ({bound[p][0].name})" for p in inside)
    really = point_mask([shown[near.get(p, p)] for p in inside], np.array([start[0]]),
                        np.array([start[1]]))[0]  # fmt: skip
    rel = "inside" if really else f"within the {clearance_m:g} m clearance of"
    return (
        f"the start lies {rel} {where}, which {to_str(f)!r} forbids: no route from here "
        "satisfies the task; start elsewhere"
        + (" or change the task" if really else ", change the task or set a smaller clearance "
           "(--clearance-m)")
    )


def prepare(
    hmap: HierarchicalMap,
    formula: str | Formula,
    bindings: Mapping[str, str | Feature | Sequence[Feature]],
    start: str | tuple[float, float] | None = None,
    accept_m: float = 50.0,
    clearance_m: float = DEFAULT_CLEARANCE_M,
) -> Task:
    """Parse, bind, translate and label: the shared front of every planner.

    Raises
    ------
    BadFormulaError, BadInputError, UnknownPlaceError, UnsatisfiableError, UnreachableError
    """
    f = parse(formula) if isinstance(formula, str) else formula
    props = propositions(f)
    missing = [p for p in props if p not in bindings]
    if missing:
        flags = " ".join(f"--bind {p}=NAME" for p in missing)
        msg = (
            f"proposition(s) {', '.join(missing)} of {to_str(f)!r} are not bound to places; "
            f"add {flags}"
        )
        raise BadInputError(msg)
    if accept_m <= 0:
        msg = f"the accept radius must be positive, not {accept_m}"
        raise BadInputError(msg)
    if not 0 <= clearance_m < float("inf"):
        msg = f"the clearance must be a finite number of metres, zero or more, not {clearance_m}"
        raise BadInputError(msg)
    pf, near = near_formula(f) if clearance_m > 0 else (f, {})
    dfa = to_dfa(f, check_satisfiable=True)
    if pf is not f:  # the near propositions hide contradictions: check the formula itself
        dfa = to_dfa(pf)
    bound_all = resolve_bindings(hmap, {p: bindings[p] for p in props})
    bound = {p: bound_all[near.get(p, p)] for p in dfa.props}
    shown = {
        p: [region_of(hmap.levels[ft.level], ft.index, accept_m) for ft in bound_all[p]]
        for p in props
    }
    regions = [
        [dilate(r, clearance_m) for r in shown[near[p]]] if p in near else shown[p]
        for p in dfa.props
    ]
    lat, lon = parse_start(hmap, start)
    letters = edge_letters(hmap.landmarks, regions)
    start_letter = int(point_mask(regions, np.array([lat]), np.array([lon]))[0])
    q_start = dfa.step(dfa.initial, start_letter)

    cand, dist, cand_q, seen, clips = _start_moves(hmap, dfa, regions, letters, lat, lon,
                                                   start_letter)  # fmt: skip
    live_set = dfa.live_states(seen)
    live = np.zeros(dfa.n_states, bool)
    live[list(live_set)] = True
    if q_start not in live_set:
        msg = _why_not_from_start(f, dfa, live_set, seen, start_letter, near, bound, shown,
                                  (lat, lon), clearance_m)  # fmt: skip
        raise UnreachableError(msg)
    qs = np.asarray(cand_q, np.int64)
    ok = live[qs]
    return Task(
        hmap=hmap, formula=f, dfa=dfa, bound=bound, regions=regions, letters=letters, live=live,
        start=(lat, lon), start_letter=start_letter, q_start=q_start, cand_node=cand[ok],
        cand_q=qs[ok], cand_cost=np.asarray(dist, float)[ok], cand_clips=clips[ok],
        accept_m=float(accept_m),
        map_letters=frozenset(seen),
        expressions={p: v for p, v in bindings.items() if isinstance(v, str)},
        clearance_m=float(clearance_m), props=tuple(props),
        shown_regions=[shown[p] for p in props],
    )  # fmt: skip
