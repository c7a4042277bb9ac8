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

import heapq
from dataclasses import dataclass

import numba
import numpy as np
from numpy.typing import NDArray

from navchat.ltl.dfa import DFA
from navchat.maps.hmap import Level
from navchat.planner.crossings import Crossings, crossing_entries
from navchat.planner.graph import Graph, graph_of
from navchat.planner.greatcircle import cluster_points, unit_m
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


@numba.njit(cache=True, inline="always")
def _h(w, q, accepting, cl_ptr, cl_xyz, cl_rad, cl_k, xyz):
    # the chord through the Earth is never longer than the great circle and obeys the
    # triangle inequality, so (chord to a cluster's centre) - (its radius) is admissible
    # and consistent, and it costs no trigonometry
    if accepting[q] or cl_ptr[q] == cl_ptr[q + 1]:
        return 0.0
    best = np.inf
    x, y, z = xyz[w, 0], xyz[w, 1], xyz[w, 2]
    for c in range(cl_ptr[q], cl_ptr[q + 1]):
        dx, dy, dz = x - cl_xyz[c, 0], y - cl_xyz[c, 1], z - cl_xyz[c, 2]
        d = max(np.sqrt(dx * dx + dy * dy + dz * dz) - cl_rad[c], 0.0) + cl_k[c]
        if d < best:
            best = d
    return best


def _xyz(g: Graph) -> NDArray[np.float64]:
    # Kept on the graph object (which lives on its level): built once per map.
    xyz: NDArray[np.float64] | None = getattr(g, "_xyz_m", None)
    if xyz is None:
        xyz = unit_m(g.lat, g.lon)
        object.__setattr__(g, "_xyz_m", xyz)
    return xyz


@numba.njit(cache=True)
def _astar(
    indptr, indices, weight, cr_entry, cr_ptr, cr_len, cr_flat, hot, delta, live, accepting,
    cl_ptr, cl_xyz, cl_rad, cl_k, xyz, src_node, src_q, src_cost, node_ok, g, pred, state, hs,
):  # fmt: skip
    # g, pred and hs (the heuristic, computed once per state) come uninitialised and state
    # (0 new, 1 open, 2 closed) zeroed by calloc, so a search pays for the pages of the
    # states it touches, not for the whole product
    nq = delta.shape[0]
    heap = [(0.0, np.int64(0))]
    heap.pop()
    touched = 0
    for i in range(src_node.shape[0]):
        s = src_node[i] * nq + src_q[i]
        if state[s] == 0 or src_cost[i] < g[s]:
            if state[s] == 0:
                touched += 1
                hs[s] = _h(src_node[i], src_q[i], accepting, cl_ptr, cl_xyz, cl_rad, cl_k, xyz)
            state[s] = 1
            g[s] = src_cost[i]
            pred[s] = -2 - i
            heapq.heappush(heap, (g[s] + hs[s], np.int64(s)))
    expanded = 0
    while len(heap) > 0:
        _, s = heapq.heappop(heap)
        if state[s] == 2:
            continue
        state[s] = 2
        expanded += 1
        v = s // nq
        q = s % nq
        if accepting[q]:
            return s, expanded, touched
        n_cr = cr_entry.shape[0]
        # the crossing entries of v, in order (entries off a region boundary keep q)
        k = np.searchsorted(cr_entry, indptr[v]) if hot[v] else n_cr
        for e in range(indptr[v], indptr[v + 1]):
            q2 = q
            if k < n_cr and cr_entry[k] == e:
                for i in range(cr_len[k]):
                    q2 = delta[q2, cr_flat[cr_ptr[k] + i]]
                k += 1
            w = indices[e]
            if not node_ok[w]:
                continue
            if not live[q2]:
                continue
            t = w * nq + q2
            if state[t] == 2:
                continue
            ng = g[s] + weight[e]
            if state[t] == 0 or ng < g[t]:
                if state[t] == 0:
                    touched += 1
                    hs[t] = _h(w, q2, accepting, cl_ptr, cl_xyz, cl_rad, cl_k, xyz)
                state[t] = 1
                g[t] = ng
                pred[t] = s
                heapq.heappush(heap, (ng + hs[t], np.int64(t)))
    return np.int64(-1), expanded, touched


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
    cost, pred = np.empty(size), np.empty(size, np.int64)
    state = np.zeros(size, np.int8)
    goal, expanded, touched = _astar(
        g.indptr, g.indices, g.weight, cr.entry, cr.ptr, cr.length, cr.flat, cr.hot,
        dfa.table.astype(np.int64), live.astype(np.bool_), acc,
        cl_ptr, cl_xyz, cl_rad, cl_k, _xyz(g), src_node.astype(np.int64),
        src_q.astype(np.int64), src_cost.astype(np.float64), node_ok.astype(np.bool_),
        cost, pred, state, np.empty(size),
    )  # fmt: skip
    if goal < 0:
        return SearchResult([], [], -1, float("inf"), int(expanded), int(touched))
    nq = dfa.n_states
    nodes, states = [], []
    s = int(goal)
    while s >= 0:
        nodes.append(s // nq)
        states.append(s % nq)
        s = int(pred[s])
    source = -2 - s
    return SearchResult(
        nodes[::-1], states[::-1], source, float(cost[goal]), int(expanded), int(touched)
    )
