"""``plan_ltl``: a formula and bound places to a checked plan.

Steps: parse and check the formula, resolve the bindings, build the DFA, label
the map, prune what the map makes infeasible, run the chosen planner, check
the route independently (:mod:`navchat.planner.check`) and write the record.
"""

from __future__ import annotations

import re
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from navchat.errors import BadInputError, InternalError, UnreachableError
from navchat.maps.hmap import Feature, HierarchicalMap, haversine_m
from navchat.nl.ltl import Formula, parse, propositions, to_str
from navchat.planner.bind import resolve, resolve_bindings
from navchat.planner.check import Area, CheckResult, check_route
from navchat.planner.clearance import DEFAULT_CLEARANCE_M, dilate, near_formula
from navchat.planner.corners import refine_corners
from navchat.planner.dfa import DFA, to_dfa
from navchat.planner.explain import (
    describe_bindings,
    describe_formula,
    describe_route,
    describe_used,
)
from navchat.planner.labels import (
    EdgeLetters,
    Region,
    edge_letters,
    point_mask,
    region_of,
    segment_sequences,
)
from navchat.planner.nearby import nearest
from navchat.planner.record import Plan, Waypoint
from navchat.planner.search import product_search
from navchat.planner.thin import thin_route

__all__ = ["PLANNERS", "Task", "parse_start", "plan_ltl"]

PLANNERS: tuple[str, ...] = ("exact", "na-ns", "na-s", "a-s", "a-ns")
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


_LATLON = re.compile(r"^\s*(-?\d+(?:\.\d*)?)\s*,\s*(-?\d+(?:\.\d*)?)\s*$")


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
    """
    if start is None:
        lat, lon = hmap.center
    elif isinstance(start, str):
        m = _LATLON.match(start)
        if m is not None:
            lat, lon = float(m.group(1)), float(m.group(2))
        else:
            feat = resolve(hmap, start)[0]
            lat, lon = feat.lat, feat.lon
    else:
        lat, lon = float(start[0]), float(start[1])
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
    if not clearance_m >= 0:
        msg = f"the clearance must be zero or more metres, not {clearance_m}"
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

    lm = hmap.landmarks
    cand, dist = nearest(lm, lat, lon, k=_START_CANDIDATES)
    seqs = segment_sequences(
        regions, np.full(len(cand), lat), np.full(len(cand), lon), lm.lat[cand], lm.lon[cand]
    )
    cand_q = []
    seen = set(letters.letters) | {start_letter}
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
    live_set = dfa.live_states(seen)
    live = np.zeros(dfa.n_states, bool)
    live[list(live_set)] = True
    if q_start not in live_set:
        inside = [p for i, p in enumerate(dfa.props) if start_letter >> i & 1]
        if inside and dfa.initial in live_set:
            where = ", ".join(f"{near.get(p, p)} ({bound[p][0].name})" for p in inside)
            really = point_mask([shown[near.get(p, p)] for p in inside], np.array([lat]),
                                np.array([lon]))[0]  # fmt: skip
            rel = "inside" if really else f"within the {clearance_m:g} m clearance of"
            msg = (
                f"the start lies {rel} {where}, which {to_str(f)!r} forbids: no route from here "
                "satisfies the task; start elsewhere, change the task"
                + ("" if really else " or set a smaller clearance (--clearance-m)")
            )
        else:
            msg = f"no route on this map can satisfy {to_str(f)!r} with these places"
        raise UnreachableError(msg)
    qs = np.asarray(cand_q, np.int64)
    ok = live[qs]
    return Task(
        hmap=hmap, formula=f, dfa=dfa, bound=bound, regions=regions, letters=letters, live=live,
        start=(lat, lon), start_letter=start_letter, q_start=q_start, cand_node=cand[ok],
        cand_q=qs[ok], cand_cost=np.asarray(dist, float)[ok], accept_m=float(accept_m),
        map_letters=frozenset(seen),
        expressions={p: v for p, v in bindings.items() if isinstance(v, str)},
        clearance_m=float(clearance_m), props=tuple(props),
        shown_regions=[shown[p] for p in props],
    )  # fmt: skip


@dataclass(frozen=True)
class Route:
    """A planner's answer before checking."""

    nodes: list[int]
    stats: dict[str, int]


def _exact(task: Task) -> Route:
    res = product_search(
        task.hmap.landmarks,
        task.dfa,
        task.letters,
        task.live,
        task.cand_node,
        task.cand_q,
        task.cand_cost,
    )
    if not res.nodes:
        msg = f"no route on this map satisfies {to_str(task.formula)!r} with these places"
        raise UnreachableError(msg)
    return Route(res.nodes, {"states": res.touched, "expanded": res.expanded, "bellman_backups": 0})


def run_planner(task: Task, planner: str, time_cap_s: float | None = None) -> Route:
    """Run one planner on a prepared task (no checking)."""
    if planner == "exact":
        return _exact(task)
    if planner in PLANNERS:
        from navchat.planner.paper import plan_paper

        nodes, stats = plan_paper(task, planner, time_cap_s=time_cap_s)
        return Route(nodes, stats)
    msg = f"unknown planner {planner!r}; choose one of {', '.join(PLANNERS)}"
    raise BadInputError(msg)


def areas_of(
    bound: Mapping[str, Sequence[Feature]], hmap: HierarchicalMap
) -> dict[str, list[Area]]:
    """The checker's view of the bound features."""
    return {
        p: [Area(hmap.levels[ft.level].geometry[ft.index], ft.lat, ft.lon) for ft in feats]
        for p, feats in bound.items()
    }


def plan_ltl(
    hmap: HierarchicalMap,
    formula: str | Formula,
    bindings: Mapping[str, str | Feature | Sequence[Feature]],
    *,
    start: str | tuple[float, float] | None = None,
    planner: str = "exact",
    accept_m: float = 50.0,
    time_cap_s: float | None = None,
    thin: bool = True,
    clearance_m: float = DEFAULT_CLEARANCE_M,
) -> Plan:
    """Plan a route satisfying ``formula`` with its propositions bound to places.

    Parameters
    ----------
    hmap : HierarchicalMap
    formula : str or Formula
        Lifted LTLf (``F(b & F(a)) & G(!c)``).
    bindings : mapping
        Proposition → place name, ``osm:TYPE/ID``, or features.
    start : str or (lat, lon), optional
        ``LAT,LON`` text, a place name, or a pair; the map's centre by default.
    planner : str
        One of :data:`PLANNERS`.
    accept_m : float
        Radius around point features within which their proposition holds.
    time_cap_s : float, optional
        Give up (``UnreachableError``) when a paper configuration runs longer.
    thin : bool
        Replace runs of waypoints by straight segments that keep the same
        trace (:mod:`navchat.planner.thin`); ``stats["path_nodes"]`` and
        ``stats["graph_length_m"]`` keep the graph path's size and length.
    clearance_m : float
        Metres the flight keeps from every place while the formula requires
        the robot to be outside it (0: none).

    Raises
    ------
    BadFormulaError, BadInputError, UnknownPlaceError
        Bad input (exit code 2).
    UnsatisfiableError, UnreachableError
        No plan exists (exit code 1).
    InternalError
        The route failed the check (a bug).
    """
    t0 = time.perf_counter()
    if planner not in PLANNERS:
        msg = f"unknown planner {planner!r}; choose one of {', '.join(PLANNERS)}"
        raise BadInputError(msg)
    try:
        task = prepare(hmap, formula, bindings, start, accept_m, clearance_m)
        if task.q_start in task.dfa.accepting:
            route = Route([], {"states": 1, "expanded": 0, "bellman_backups": 0})
        else:
            route = run_planner(task, planner, time_cap_s)
    except UnreachableError as err:
        if clearance_m <= 0 or "clearance" in err.message:
            raise
        _blame_clearance(err, hmap, formula, bindings, start, planner, accept_m, clearance_m)
        raise
    return finish(task, route, planner, t0, thin=thin)


def _blame_clearance(
    err: UnreachableError,
    hmap: HierarchicalMap,
    formula: str | Formula,
    bindings: Mapping[str, str | Feature | Sequence[Feature]],
    start: str | tuple[float, float] | None,
    planner: str,
    accept_m: float,
    clearance_m: float,
) -> None:
    """Raise a clearer error when the task has a route only without the clearance.

    Raises
    ------
    UnreachableError
        Naming the clearance and the closest approach a route needs, when a
        route without clearance exists; nothing is raised otherwise.
    """
    from navchat.errors import NavChatError

    try:
        plain = plan_ltl(hmap, formula, bindings, start=start, planner=planner,
                         accept_m=accept_m, clearance_m=0.0)  # fmt: skip
    except NavChatError:
        return
    near = plain.min_clearance_m or 0.0
    hint = (
        f"set a clearance of at most {int(near)} m (--clearance-m {int(near)})"
        if near >= 1
        else "the task needs the route to touch a place it must avoid; change the task"
    )
    msg = (
        f"no route keeps {clearance_m:g} m from the places {plain.lifted!r} forbids: a goal or "
        f"the start lies within {clearance_m:g} m of one of them (without a clearance the route "
        f"comes within {near:.1f} m); {hint}"
    )
    raise UnreachableError(msg) from err


def _check(task: Task, nodes: Sequence[int]) -> CheckResult:
    lm = task.hmap.landmarks
    pts = [(float(lm.lat[v]), float(lm.lon[v])) for v in nodes]
    areas = areas_of({p: task.bound[p] for p in task.props}, task.hmap)
    return check_route(task.formula, areas, task.start, pts, accept_m=task.accept_m,
                       clearance_m=task.clearance_m)  # fmt: skip


def finish(task: Task, route: Route, planner: str, t0: float, *, thin: bool = True) -> Plan:
    """Thin a route (optionally), check it and write its plan record.

    A thinned route that fails the check (it should not: thinning keeps the
    letter sequence) falls back to the graph path, which is then checked.

    Raises
    ------
    InternalError
        When the route does not satisfy the formula.
    """
    lm = task.hmap.landmarks
    graph_nodes = list(route.nodes)
    t_thin = time.perf_counter()
    nodes = graph_nodes
    if thin and len(graph_nodes) > 1:
        idx = np.asarray(graph_nodes, dtype=np.int64)
        nodes = [graph_nodes[k] for k in thin_route(task.regions, task.start, lm.lat[idx],
                                                    lm.lon[idx])]  # fmt: skip
        nodes = refine_corners(lm, task.regions, task.start, nodes)
    thin_s = time.perf_counter() - t_thin
    verdict = _check(task, nodes)
    fallback = 0
    if not verdict.ok and nodes != graph_nodes:
        fallback, nodes = 1, graph_nodes  # safety net; tests show it is not the normal path
        verdict = _check(task, nodes)
    if not verdict.ok:
        why = "" if verdict.formula_ok else f" for {to_str(task.formula)!r}"
        if verdict.formula_ok:
            why = f" of {task.clearance_m:g} m clearance ({verdict.min_clearance_m:.1f} m)"
        msg = f"planner {planner} produced a route that fails the check{why} (a bug)"
        raise InternalError(msg)
    waypoints = []
    idx = np.asarray(nodes, dtype=np.int64)
    masks = point_mask(task.shown_regions or [], lm.lat[idx], lm.lon[idx])
    for v, mask in zip(nodes, masks, strict=True):
        ft = lm.feature(v)
        labels = tuple(p for i, p in enumerate(task.props) if int(mask) >> i & 1)
        waypoints.append(
            Waypoint(ft.lat, ft.lon, ft.name, ft.osm_type, ft.osm_id, ft.level, labels)
        )
    shown = {p: task.bound[p] for p in task.props}
    props = {
        p: {
            "expression": (task.expressions or {}).get(p, fs[0].name),
            "level": fs[0].level,
            "features": [x.to_dict() for x in fs],
        }
        for p, fs in shown.items()
    }
    lifted = to_str(task.formula)
    km = verdict.length_m / 1000
    route_text = (
        describe_route(task.hmap, task.start, nodes, shown)
        + describe_used(shown, task.shown_regions or [], task.props, _route_points(task, nodes))
        if nodes
        else ("The start already satisfies the task; no flight is needed")
    )
    trace = " → ".join("{" + ",".join(sorted(s)) + "}" for s in verdict.trace)
    explanation = (
        f"Read {lifted} as: {describe_formula(task.formula)}. {_pruning(task)}"
        f"Places: {describe_bindings(task.bound) or 'none'}. "
        f"{route_text}; {km:.1f} km over {len(waypoints)} waypoints{_thinned(graph_nodes, nodes)}, "
        f"planned by {planner}. "
        f"Checked along the flight: the propositions hold in the order {trace}, "
        f"which satisfies {lifted}.{_clearance_text(task, verdict)}"
    )
    elapsed = time.perf_counter() - t0
    stats: dict[str, float] = {
        **route.stats,
        "path_nodes": len(graph_nodes),
        "graph_length_m": round(route_length_m(task, graph_nodes), 3) if graph_nodes else 0.0,
        "thin_fallback": fallback,
    }
    return Plan(
        lifted=lifted,
        propositions=props,
        start=task.start,
        waypoints=tuple(waypoints),
        length_m=float(verdict.length_m),
        accept_radius_m=task.accept_m,
        planner=planner,
        stats=stats,
        timing_s={
            "translate": 0.0,
            "ground": 0.0,
            "plan": elapsed,
            "total": elapsed,
            "thin": thin_s,
        },
        explanation=explanation,
        trace=tuple(tuple(sorted(s)) for s in verdict.trace),
        clearance_m=task.clearance_m,
        min_clearance_m=verdict.min_clearance_m,
    )


def _clearance_text(task: Task, verdict: CheckResult) -> str:
    """One sentence on the distance kept from the places the task forbids."""
    d, p = verdict.min_clearance_m, verdict.closest
    if d is None or p is None:
        return ""
    place = f"{p} ({task.bound[p][0].name})"
    if task.clearance_m > 0:
        return (
            f" It keeps at least {task.clearance_m:g} m from every place while the task forbids "
            f"it: the closest approach is {d:.0f} m, to {place}."
        )
    return f" No clearance was asked: the route comes within {d:.1f} m of {place}."


def _thinned(graph_nodes: Sequence[int], nodes: Sequence[int]) -> str:
    if len(nodes) == len(graph_nodes):
        return ""
    return f" (thinned from the graph path's {len(graph_nodes)})"


def _route_points(task: Task, nodes: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    lm = task.hmap.landmarks
    idx = np.asarray(nodes, dtype=np.int64)
    return (
        np.concatenate([[task.start[0]], lm.lat[idx]]),
        np.concatenate([[task.start[1]], lm.lon[idx]]),
    )


def _pruning(task: Task) -> str:
    """One sentence on the automaton and the transitions the map rules out (Fig. 4)."""
    dfa = task.dfa
    moves = [(q, a) for q in range(dfa.n_states) for a in range(dfa.n_letters)
             if int(dfa.table[q, a]) != q and task.live[q]]  # fmt: skip
    cut = [(q, a) for q, a in moves if a not in task.map_letters]
    text = f"Its automaton has {dfa.n_states} state{'s' if dfa.n_states != 1 else ''}"
    if cut:
        _, a = min(cut, key=lambda m: (bin(m[1]).count("1"), m[1]))
        example = " & ".join(sorted(dfa.letter_set(a))) or "nothing true"
        text += (
            f"; {len(cut)} of its {len(moves)} state-changing transitions need places this map "
            f"never has at once (such as {example}) and were pruned"
        )
    return text + ". "


def route_length_m(task: Task, nodes: Sequence[int]) -> float:
    """Great-circle length of start → nodes."""
    lm = task.hmap.landmarks
    lat = np.concatenate([[task.start[0]], lm.lat[np.asarray(nodes, int)]])
    lon = np.concatenate([[task.start[1]], lm.lon[np.asarray(nodes, int)]])
    return float(haversine_m(lat[:-1], lon[:-1], lat[1:], lon[1:]).sum())
