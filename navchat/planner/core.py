"""``plan_ltl``: a formula and bound places to a checked plan.

Steps: parse and check the formula, resolve the bindings, build the DFA, label
the map, prune what the map makes infeasible, run the chosen planner, check
the route independently (:mod:`navchat.planner.check`) and write the record.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from navchat.errors import BadInputError, InternalError, UnreachableError
from navchat.ltl.formula import Formula, to_str
from navchat.maps.hmap import Feature, HierarchicalMap, haversine_m
from navchat.planner.accepted import shortest_accepted
from navchat.planner.blame import blame_clearance
from navchat.planner.check import Area, CheckResult, check_route
from navchat.planner.corners import refine_corners
from navchat.planner.explain import (
    describe_bindings,
    describe_formula,
    describe_route,
    describe_used,
)
from navchat.planner.labels import point_mask
from navchat.planner.options import PLANNERS, PlanOptions
from navchat.planner.record import Plan, Waypoint
from navchat.planner.search import product_search
from navchat.planner.task import Task, never_met, parse_start, prepare
from navchat.planner.thin import thin_route
from navchat.planner.visibility import visibility_route

__all__ = ["PLANNERS", "PlanOptions", "Task", "parse_start", "plan_ltl"]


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
        staged=True,
        end_inside=True,
        src_clips=task.cand_clips,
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
        p: [Area(hmap.levels[ft.level].geometry_at(ft.index), ft.lat, ft.lon) for ft in feats]
        for p, feats in bound.items()
    }


def plan_ltl(
    hmap: HierarchicalMap,
    formula: str | Formula,
    bindings: Mapping[str, str | Feature | Sequence[Feature]],
    options: PlanOptions | None = None,
    **overrides: Any,
) -> Plan:
    """Plan a route satisfying ``formula`` with its propositions bound to places.

    Parameters
    ----------
    hmap : HierarchicalMap
    formula : str or Formula
        Lifted LTLf (``F(b & F(a)) & G(!c)``).
    bindings : mapping
        Proposition → place name, ``osm:TYPE/ID``, or features.
    options : PlanOptions, optional
        Start, planner, accept radius, clearance, thinning and time cap
        (defaults when None). ``start`` is ``LAT,LON`` text, a place name, or a
        pair, the map's centre by default. With ``thin`` (default) runs of
        waypoints are replaced by straight segments that keep the same trace
        (:mod:`navchat.planner.thin`); ``stats["path_nodes"]`` and
        ``stats["graph_length_m"]`` keep the graph path's size and length.
        ``clearance_m`` is the distance the flight keeps from every place while
        the formula requires the robot to be outside it (0: none).
    **overrides
        Any field of :class:`PlanOptions` by keyword (``planner="a-s"``).

    Raises
    ------
    BadFormulaError, BadInputError, UnknownPlaceError
        Bad input (exit code 2).
    UnsatisfiableError, UnreachableError
        No plan exists (exit code 1).
    InternalError
        The route failed the check (a bug).
    """
    opts = PlanOptions.of(options, **overrides)
    try:
        return _plan(hmap, formula, bindings, opts)
    except UnreachableError as err:
        if opts.clearance_m <= 0 or "clearance" in err.message:
            raise
        blame_clearance(
            err, opts.clearance_m,
            lambda c: _plan(hmap, formula, bindings, PlanOptions.of(opts, clearance_m=c)),
        )  # fmt: skip
        raise


def _plan(
    hmap: HierarchicalMap,
    formula: str | Formula,
    bindings: Mapping[str, str | Feature | Sequence[Feature]],
    opts: PlanOptions,
) -> Plan:
    """:func:`plan_ltl` without the clearer error for a clearance too large."""
    t0 = time.perf_counter()
    task = prepare(hmap, formula, bindings, opts.start, opts.accept_m, opts.clearance_m)
    if task.q_start in task.dfa.accepting:
        route = Route([], {"states": 1, "expanded": 0, "bellman_backups": 0})
    else:
        route = run_planner(task, opts.planner, opts.time_cap_s)
    return finish(task, route, opts.planner, t0, thin=opts.thin)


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
    nodes = _flown(task, planner, graph_nodes) if thin and len(graph_nodes) > 1 else graph_nodes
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
    explanation = _explanation(task, planner, graph_nodes, nodes, verdict, len(waypoints))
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


def _flown(task: Task, planner: str, graph_nodes: list[int]) -> list[int]:
    """The corners flown: thinning, corner moves and, for ``exact``, two shortest flights.

    No step lengthens the route. The paper's configurations thin and move
    corners, which keeps the trace; ``exact`` flies the shortest route with
    that trace over its candidate corners (:mod:`navchat.planner.visibility`)
    between the two, so the corner moves start from the corners that search
    found, and then the shortest chain over those corners that the DFA
    accepts, whatever its trace (:mod:`navchat.planner.accepted`).
    """
    lm = task.hmap.landmarks
    idx = np.asarray(graph_nodes, dtype=np.int64)
    keep = thin_route(task.regions, task.start, lm.lat[idx], lm.lon[idx])
    nodes = [graph_nodes[k] for k in keep]
    if planner == "exact":
        # the shortest flight over the corners of the places; the corner moves then
        # polish its corners among their nearest landmarks (the search's candidates
        # near a corner are few)
        nodes = visibility_route(lm, task.regions, task.start, nodes)
    nodes = refine_corners(lm, task.regions, task.start, nodes)
    if planner == "exact":
        # those keep the trace; a shorter flight may read another one the task accepts
        idx = np.asarray(nodes, dtype=np.int64)
        try:
            keep = shortest_accepted(task.dfa, task.live, task.regions, task.start, lm.lat[idx],
                                     lm.lon[idx])  # fmt: skip
        except ValueError:  # not read as accepted here: the checker still judges the route
            keep = list(range(len(nodes)))
        nodes = [nodes[k] for k in keep]
    return nodes


def _explanation(
    task: Task,
    planner: str,
    graph_nodes: Sequence[int],
    nodes: Sequence[int],
    verdict: CheckResult,
    n_waypoints: int,
) -> str:
    """The plan's explanation: the reading, the places, the route, the check, the clearance."""
    shown = {p: task.bound[p] for p in task.props}
    lifted = to_str(task.formula)
    km = verdict.length_m / 1000
    route_text = (
        describe_route(task.hmap, task.start, nodes, shown)
        + describe_used(shown, task.shown_regions or [], task.props, _route_points(task, nodes))
        if nodes
        else ("The start already satisfies the task; no flight is needed")
    )
    trace = " → ".join("{" + ",".join(sorted(s)) + "}" for s in verdict.trace)
    return (
        f"Read {lifted} as: {describe_formula(task.formula)}. {_pruning(task)}"
        f"Places: {describe_bindings(task.bound) or 'none'}. "
        f"{route_text}; {km:.1f} km over {n_waypoints} waypoint{'s' if n_waypoints != 1 else ''}"
        f"{_thinned(graph_nodes, nodes)}, "
        f"planned by {planner}. "
        f"Checked along the flight: the propositions hold in the order {trace}, "
        f"which satisfies {lifted}.{_clearance_text(task, verdict)}"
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
        example = never_met(dfa, task.map_letters, task.live)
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
