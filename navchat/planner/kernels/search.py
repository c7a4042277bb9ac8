"""The exact planner's A* over the implicit product of a DFA and the landmark graph.

:func:`navchat.planner.search.product_search` prepares the arrays and reads
the path back; its docstring says why the heuristic is admissible and
consistent.
"""

from __future__ import annotations

import heapq

import numpy as np

from navchat.planner.kernels.compiled import kernel

__all__ = ["heuristic", "product_astar"]


@kernel(inline=True)
def heuristic(w, q, accepting, cl_ptr, cl_xyz, cl_rad, cl_k, xyz):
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


@kernel(
    "UniTuple(i8, 3)(i8[::1], i8[::1], f8[::1], i8[::1], i8[::1], i8[::1], i8[::1], b1[::1], "
    "i8[:, ::1], b1[::1], b1[::1], i8[::1], f8[:, ::1], f8[::1], f8[::1], f8[:, ::1], i8[::1], "
    "i8[::1], f8[::1], b1[::1], f8[::1], i8[::1], i1[::1], f8[::1], b1[::1])"
)
def product_astar(
    indptr, indices, weight, cr_entry, cr_ptr, cr_len, cr_flat, hot, delta, live, accepting,
    cl_ptr, cl_xyz, cl_rad, cl_k, xyz, src_node, src_q, src_cost, node_ok, g, pred, state, hs,
    final,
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
                hs[s] = heuristic(
                    src_node[i], src_q[i], accepting, cl_ptr, cl_xyz, cl_rad, cl_k, xyz
                )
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
                # a task done mid-edge (a corner of the goal clipped) whose end is not in
                # the goal is not done there: the flight would stop outside the place
                last = cr_flat[cr_ptr[k] + cr_len[k] - 1] if cr_len[k] > 0 else 0
                k += 1
                if final[q2] and not final[q] and cr_len[k - 1] > 0 and not final[delta[q, last]]:
                    continue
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
                    hs[t] = heuristic(w, q2, accepting, cl_ptr, cl_xyz, cl_rad, cl_k, xyz)
                state[t] = 1
                g[t] = ng
                pred[t] = s
                heapq.heappush(heap, (ng + hs[t], np.int64(t)))
    return np.int64(-1), expanded, touched
