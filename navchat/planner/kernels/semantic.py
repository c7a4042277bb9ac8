"""The semantic filter's A*: a shortest path to the nearest target location."""

from __future__ import annotations

import heapq

import numpy as np

from navchat.planner.kernels.compiled import kernel
from navchat.planner.kernels.greatcircle import distance_m

__all__ = ["nearest_astar"]


@kernel(
    "Tuple((i8, i8[::1], i8))(i8[::1], i8[::1], f8[::1], b1[::1], b1[::1], i8, b1[::1], f8[::1], "
    "f8[::1], f8, f8, f8)"
)
def nearest_astar(
    indptr, indices, weight, entry_ok, node_ok, source, target, lat, lon, c_lat, c_lon, rad
):
    # A* to the nearest target. Heuristic: great-circle distance to the centre of the
    # targets minus the radius that holds them all (admissible and consistent).
    n = indptr.shape[0] - 1
    dist = np.full(n, np.inf)
    pred = np.full(n, -1, np.int64)
    closed = np.zeros(n, np.bool_)
    dist[source] = 0.0
    heap = [(0.0, np.int64(source))]
    expanded = 0
    while len(heap) > 0:
        _, v = heapq.heappop(heap)
        if closed[v]:
            continue
        closed[v] = True
        expanded += 1
        if target[v]:
            return v, pred, expanded
        for e in range(indptr[v], indptr[v + 1]):
            w = indices[e]
            if not entry_ok[e] or not node_ok[w] or closed[w]:
                continue
            nd = dist[v] + weight[e]
            if nd < dist[w]:
                dist[w] = nd
                pred[w] = v
                h = distance_m(lat[w], lon[w], c_lat, c_lon) - rad
                heapq.heappush(heap, (nd + max(h, 0.0), np.int64(w)))
    return np.int64(-1), pred, expanded
