"""A heuristic for the any-angle search that sees every stage of a task, not only the next.

The graph search's heuristic (:func:`navchat.planner.search.progress_clusters`)
bounds the distance to the nearest landmark where the DFA can move on. For
``F(b & F(a))`` that is the distance to ``b`` alone, so the search floods
every state closer to ``b`` than the whole trip. Here each cluster of
progress landmarks of a state ``q`` also knows the state ``q2`` it moves to
and a lower bound ``K`` of the distance still to fly from it: the chord from
the cluster to a progress cluster of ``q2``, less both radii, plus that
cluster's own bound (0 where ``q2`` accepts), the smallest over all chains.
A state's heuristic is then the smallest ``(chord to a cluster) - radius + K``
(:func:`navchat.planner.search._h`).

It stays consistent: ``K`` of a cluster is at most the gap to any cluster of
the next state plus that cluster's ``K``, and a landmark of the cluster is
no closer to the next clusters than the cluster's gap, so a move that
changes the state never lowers the bound by more than the move's length.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from navchat.ltl.dfa import DFA
from navchat.planner.crossings import Crossings
from navchat.planner.graph import Graph
from navchat.planner.greatcircle import cluster_points, unit_m
from navchat.planner.kernels.staged import next_states

__all__ = ["Staged", "staged_clusters"]

Staged = tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]


def staged_clusters(g: Graph, cr: Crossings, dfa: DFA, live: NDArray[np.bool_]) -> Staged:
    """Per DFA state, its progress clusters as ``(ptr, xyz, radius, K)`` (metres, chords)."""
    delta = dfa.table.astype(np.int64)
    ptr, lat, lon, rad, nxt = [0], [], [], [], []
    for q in range(dfa.n_states):
        if q not in dfa.accepting and live[q]:
            q2 = next_states(q, cr.entry, cr.ptr, cr.length, cr.flat, delta, live)
            for target in np.unique(q2[q2 >= 0]):
                tails = np.unique(g.src[cr.entry[q2 == target]])
                c_lat, c_lon, c_rad = cluster_points(g.lat[tails], g.lon[tails])
                lat += c_lat
                lon += c_lon
                rad += c_rad
                nxt += [int(target)] * len(c_lat)
        ptr.append(len(lat))
    xyz = unit_m(np.asarray(lat, np.float64), np.asarray(lon, np.float64)).reshape(-1, 3)
    r = np.asarray(rad, np.float64)
    k = _bounds(np.asarray(ptr, np.int64), xyz, r, np.asarray(nxt, np.int64), dfa, live)
    return np.asarray(ptr, np.int64), xyz, r, k


def _bounds(
    ptr: NDArray[np.int64],
    xyz: NDArray[np.float64],
    rad: NDArray[np.float64],
    nxt: NDArray[np.int64],
    dfa: DFA,
    live: NDArray[np.bool_],
) -> NDArray[np.float64]:
    """``K`` of every cluster: Bellman-Ford over the clusters (a few hundred at most)."""
    n = xyz.shape[0]
    k = np.full(n, np.inf)
    if n == 0:
        return k
    done = np.asarray([q in dfa.accepting for q in nxt], bool)
    k[done] = 0.0
    gap = np.sqrt(((xyz[:, None, :] - xyz[None, :, :]) ** 2).sum(-1))
    gap = np.maximum(gap - rad[:, None] - rad[None, :], 0.0)
    # gap[c, c2] only where c2 is a cluster of the state c moves to (and c goes on)
    owner = np.repeat(np.arange(ptr.shape[0] - 1), np.diff(ptr))
    gap = np.where((owner[None, :] == nxt[:, None]) & ~done[:, None], gap, np.inf)
    for _ in range(dfa.n_states + 1):
        new = np.minimum(k, (gap + k[None, :]).min(axis=1))
        if np.array_equal(new, k):
            break
        k = new
    # a cluster with no way on gets 0: never overestimate
    k[~np.isfinite(k)] = 0.0
    return k
