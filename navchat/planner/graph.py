"""The directed CSR view of a level's graph that the planners search, kept on the level."""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np
from numpy.typing import NDArray

from navchat.maps.hmap import Level

__all__ = ["Graph", "graph_of"]


@dataclass(frozen=True, eq=False)
class Graph:
    """Directed CSR view of a level's graph with edge ids (cached per level)."""

    indptr: NDArray[np.int64]
    indices: NDArray[np.int64]
    weight: NDArray[np.float64]
    eid: NDArray[np.int64]
    forward: NDArray[np.bool_]
    src: NDArray[np.int64]
    lat: NDArray[np.float64]  # radians
    lon: NDArray[np.float64]
    entry_fwd: NDArray[np.int64]  # per undirected edge, its entry from edges[:, 0]
    entry_bwd: NDArray[np.int64]  # and its entry from edges[:, 1]


@numba.njit(cache=True)
def _csr_order(src, dst, n):
    """Row pointers and the order sorting entries by (src, dst): a counting sort (O(m))."""
    indptr = np.zeros(n + 1, np.int64)
    for v in src:
        indptr[v + 1] += 1
    for v in range(n):
        indptr[v + 1] += indptr[v]
    fill = indptr[:-1].copy()
    order = np.empty(src.shape[0], np.int64)
    for e in range(src.shape[0]):
        order[fill[src[e]]] = e
        fill[src[e]] += 1
    for v in range(n):  # rows are short: insertion sort by dst
        for i in range(indptr[v] + 1, indptr[v + 1]):
            e = order[i]
            j = i - 1
            while j >= indptr[v] and dst[order[j]] > dst[e]:
                order[j + 1] = order[j]
                j -= 1
            order[j + 1] = e
    return indptr, order


def graph_of(level: Level) -> Graph:
    """The directed CSR graph of ``level`` (built once per level, kept on it)."""
    return level.derived.get("planner.graph", lambda: _build_graph(level))


def _build_graph(level: Level) -> Graph:
    n, m = len(level), int(level.edges.shape[0])
    src = np.concatenate([level.edges[:, 0], level.edges[:, 1]]).astype(np.int64)
    dst = np.concatenate([level.edges[:, 1], level.edges[:, 0]]).astype(np.int64)
    eid = np.concatenate([np.arange(m), np.arange(m)]).astype(np.int64)
    fwd = np.concatenate([np.ones(m, bool), np.zeros(m, bool)])
    w = np.concatenate([level.edge_length_m, level.edge_length_m]).astype(np.float64)
    indptr, order = _csr_order(src, dst, n)
    pos = np.empty(2 * m, np.int64)
    pos[order] = np.arange(2 * m)
    return Graph(
        indptr=indptr,
        indices=dst[order],
        weight=w[order],
        eid=eid[order],
        forward=fwd[order],
        src=src[order],
        lat=np.radians(np.asarray(level.lat, float)),
        lon=np.radians(np.asarray(level.lon, float)),
        entry_fwd=pos[:m],
        entry_bwd=pos[m:],
    )
