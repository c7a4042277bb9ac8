"""The directed CSR view of a level's graph that the planners search, kept on the level."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from navchat.maps.hmap import Level
from navchat.maps.indexes import csr_order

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


def graph_of(level: Level) -> Graph:
    """The directed CSR graph of ``level`` (built once per level, kept on it)."""
    return level.derived.get("planner.graph", lambda: _build_graph(level))


def _build_graph(level: Level) -> Graph:
    # The entry order is the map's (built with it and kept in its bundle). The entries are
    # sorted by source, so the sources are a run per row, and each entry's edge and
    # direction give its target and length: one gather each, no concatenated copies.
    m = int(level.edges.shape[0])
    indptr, order = csr_order(level)
    indptr = np.asarray(indptr, np.int64)
    order = np.asarray(order, np.int64)
    forward = order < m
    eid = np.where(forward, order, order - m)
    ends = np.ascontiguousarray(level.edges).reshape(-1)  # i0, j0, i1, j1, ...
    dst = ends[2 * eid + forward].astype(np.int64)
    w = np.asarray(level.edge_length_m, np.float64)[eid]
    src = np.repeat(np.arange(len(level), dtype=np.int64), np.diff(indptr))
    pos = np.empty(2 * m, np.int64)
    pos[order] = np.arange(2 * m)
    return Graph(
        indptr=indptr,
        indices=dst,
        weight=w,
        eid=eid,
        forward=forward,
        src=src,
        lat=np.radians(np.asarray(level.lat, float)),
        lon=np.radians(np.asarray(level.lon, float)),
        entry_fwd=pos[:m],
        entry_bwd=pos[m:],
    )
