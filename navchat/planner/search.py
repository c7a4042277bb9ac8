"""Exact planning: A* over the product of a DFA and the landmark graph.

The product is implicit: a state is ``(landmark, DFA state)``, an action is a
graph edge, and the DFA reads the edge's letters (its end's label, or its exact
letter sequence when it meets a region boundary). States from which the DFA
can no longer accept on letters this map produces are never entered, which
prunes the transitions the map makes infeasible (paper Fig. 4).

The heuristic bounds the great-circle distance to the nearest landmark from which
some edge moves the DFA on to another live state (0 in accepting states):
every accepting path from a non-accepting state must first reach such a
landmark, so it is admissible, and being a distance to a set it is
consistent. The set is summarised by grid clusters (centre, radius) so that
one evaluation costs a few dozen chord distances (straight through the Earth:
never longer than the great circle, and a metric, so still consistent).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from navchat.ltl.dfa import DFA
from navchat.maps.hmap import Level
from navchat.planner.crossings import Crossings, crossing_entries
from navchat.planner.graph import Graph, graph_of
from navchat.planner.greatcircle import cluster_points, unit_m
from navchat.planner.kernels.search import product_astar
from navchat.planner.labels import EdgeLetters
from navchat.planner.staged import next_states, staged_clusters

__all__ = [
    "Graph",
    "SearchResult",
    "entry_sequences",
    "graph_of",
    "product_search",
    "progress_clusters",
]


Seqs = tuple[NDArray[np.int32], NDArray[np.int32], NDArray[np.int32]]


def entry_sequences(g: Graph, el: EdgeLetters) -> Seqs:
    """Per directed entry: pointer and length into a flat array of letters (-1: none).

    The letters exclude the first (the tail's label, already read).
    """
    # int32: half the memory to fill for a million entries, on every new labelling
    ptr = np.full(g.indices.shape[0], -1, np.int32)
    length = np.zeros(g.indices.shape[0], np.int32)
    flat: list[int] = []
    for e, seq in el.edges.items():
        for entry, letters in ((g.entry_fwd[e], seq), (g.entry_bwd[e], seq[::-1])):
            ptr[entry], length[entry] = len(flat), len(letters) - 1
            flat.extend(letters[1:])
    return ptr, length, np.asarray(flat, np.int32)


def progress_clusters(
    g: Graph,
    cr: Crossings,
    dfa: DFA,
    live: NDArray[np.bool_],
    accepting: frozenset[int] | None = None,
) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Per DFA state, clusters (centre lat/lon in radians, radius m) of the progress landmarks."""
    goal = dfa.accepting if accepting is None else accepting
    ptr = [0]
    lat: list[float] = []
    lon: list[float] = []
    rad: list[float] = []
    delta = dfa.table.astype(np.int64)
    for q in range(dfa.n_states):
        if q in goal or not live[q]:
            ptr.append(len(lat))
            continue
        nxt = next_states(q, cr.entry, cr.ptr, cr.length, cr.flat, delta, live)
        tails = np.unique(g.src[cr.entry[nxt >= 0]])
        if tails.size:
            c_lat, c_lon, c_rad = cluster_points(g.lat[tails], g.lon[tails])
            lat.extend(c_lat)
            lon.extend(c_lon)
            rad.extend(c_rad)
        ptr.append(len(lat))
    return (
        np.asarray(ptr, np.int64),
        np.asarray(lat, np.float64),
        np.asarray(lon, np.float64),
        np.asarray(rad, np.float64),
    )


def _xyz(g: Graph) -> NDArray[np.float64]:
    # Kept on the graph object (which lives on its level): built once per map.
    xyz: NDArray[np.float64] | None = getattr(g, "_xyz_m", None)
    if xyz is None:
        xyz = unit_m(g.lat, g.lon)
        object.__setattr__(g, "_xyz_m", xyz)
    return xyz


@dataclass(frozen=True)
class SearchResult:
    """Outcome of a product search.

    Attributes
    ----------
    nodes : list of int
        Landmark path (empty when no accepting state is reachable).
    states : list of int
        DFA state after each landmark.
    source : int
        Index of the start candidate the path leaves from.
    cost_m : float
        Graph cost including the start candidate's cost.
    expanded : int
        Product states expanded.
    touched : int
        Product states given a finite cost.
    """

    nodes: list[int]
    states: list[int]
    source: int
    cost_m: float
    expanded: int
    touched: int


def product_search(
    level: Level,
    dfa: DFA,
    el: EdgeLetters,
    live: NDArray[np.bool_],
    src_node: NDArray[np.int64],
    src_q: NDArray[np.int64],
    src_cost: NDArray[np.float64],
    *,
    accepting: frozenset[int] | None = None,
    node_ok: NDArray[np.bool_] | None = None,
    staged: bool = False,
    end_inside: bool = False,
    src_clips: NDArray[np.bool_] | None = None,
) -> SearchResult:
    """Shortest path in the product from any start candidate to an accepting state.

    Parameters
    ----------
    level : Level
        The graph searched (the landmark level).
    dfa : DFA
        The automaton; letters are masks over ``dfa.props``.
    el : EdgeLetters
        Node letters and edge letter sequences over the same propositions.
    live : ndarray of bool
        DFA states that may be entered.
    src_node, src_q, src_cost : ndarray
        Start candidates: landmark, DFA state on arrival, cost to get there.
    accepting : frozenset of int, optional
        Goal states instead of the DFA's accepting states (one subtask).
    node_ok : ndarray of bool, optional
        Landmarks that may be entered (a projection); all when omitted.
    staged : bool
        Use the heuristic that bounds every remaining stage of the task
        (:mod:`navchat.planner.staged`), not only the distance to the next;
        both are consistent, so the path is as short either way.
    end_inside : bool
        No edge that clips the goal and ends outside it finishes the task (the
        robot would stop outside the place), unless no other path does.
    src_clips : ndarray of bool, optional
        Start candidates whose first segment does just that: with
        ``end_inside`` they are left out unless no other path exists.
    """
    g = graph_of(level)
    cr = crossing_entries(g, el)
    if staged and accepting is None:
        cl_ptr, cl_xyz, cl_rad, cl_k = staged_clusters(g, cr, dfa, live)
    else:
        ptr, lat, lon, rad = progress_clusters(g, cr, dfa, live, accepting)
        cl_ptr, cl_xyz, cl_rad, cl_k = ptr, unit_m(lat, lon), rad, np.zeros(rad.shape[0])
    acc = np.zeros(dfa.n_states, np.bool_)
    acc[list(dfa.accepting if accepting is None else accepting)] = True
    if node_ok is None:
        node_ok = np.ones(len(level), np.bool_)
    size = len(level) * dfa.n_states
    final = np.isin(np.arange(dfa.n_states), list(dfa.accepting)) & end_inside
    src = np.arange(src_node.shape[0])
    if end_inside and src_clips is not None and not src_clips.all():
        src = np.flatnonzero(~src_clips)
    for _ in range(2):
        cost, pred = np.empty(size), np.empty(size, np.int64)
        state = np.zeros(size, np.int8)
        goal, expanded, touched = product_astar(
            g.indptr, g.indices, g.weight, cr.entry, cr.ptr, cr.length, cr.flat, cr.hot,
            dfa.table.astype(np.int64), live.astype(np.bool_), acc,
            cl_ptr, cl_xyz, cl_rad, cl_k, _xyz(g), src_node[src].astype(np.int64),
            src_q[src].astype(np.int64), src_cost[src].astype(np.float64), node_ok.astype(np.bool_),
            cost, pred, state, np.empty(size), final,
        )  # fmt: skip
        if goal >= 0 or not final.any():
            break
        final[:] = False  # only a flight that clips the goal: it stops just outside
        src = np.arange(src_node.shape[0])
    if goal < 0:
        return SearchResult([], [], -1, float("inf"), int(expanded), int(touched))
    nodes, states, source = _path_to(int(goal), pred, dfa.n_states)
    return SearchResult(
        nodes, states, int(src[source]), float(cost[goal]), int(expanded), int(touched)
    )


def _path_to(goal: int, pred: NDArray[np.int64], nq: int) -> tuple[list[int], list[int], int]:
    """Landmarks and DFA states from a start candidate to ``goal``, and that candidate's index."""
    nodes, states = [], []
    s = goal
    while s >= 0:
        nodes.append(s // nq)
        states.append(s % nq)
        s = int(pred[s])
    return nodes[::-1], states[::-1], -2 - s
