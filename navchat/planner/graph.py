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
    # The entry order is the map's (built with it and kept in its bundle).
    m = int(level.edges.shape[0])
    indptr, order = csr_order(level)
    src = np.concatenate([level.edges[:, 0], level.edges[:, 1]])[order].astype(np.int64)
    dst = np.concatenate([level.edges[:, 1], level.edges[:, 0]])[order].astype(np.int64)
    w = np.concatenate([level.edge_length_m, level.edge_length_m])[order].astype(np.float64)
    pos = np.empty(2 * m, np.int64)
    pos[order] = np.arange(2 * m)
    return Graph(
        indptr=np.asarray(indptr, np.int64),
        indices=dst,
        weight=w,
        eid=(order % max(m, 1)).astype(np.int64),
        forward=np.asarray(order < m),
        src=src,
        lat=np.radians(np.asarray(level.lat, float)),
        lon=np.radians(np.asarray(level.lon, float)),
        entry_fwd=pos[:m],
        entry_bwd=pos[m:],
    )
