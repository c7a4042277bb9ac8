"""Semantic filtering (paper section III-D, Algorithm 1) and the A* it uses.

For a subtask, every salient location ``υ`` of every proposition ``α`` of its
stay and goal conditions gets a shortest path from the current location
``v0`` (``ω_to``) and, when other salient locations exist, one that avoids
them (``ω_avoid``). The filtered graph ``ζ`` is the union of those paths'
vertices and edges; the AL-MDP of the subtask is solved on it alone.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from navchat.planner.greatcircle import spread_m
from navchat.planner.kernels.semantic import nearest_astar

__all__ = ["astar", "filtered_entries"]


def astar(
    indptr: NDArray[np.int64],
    indices: NDArray[np.int64],
    weight: NDArray[np.float64],
    lat: NDArray[np.float64],
    lon: NDArray[np.float64],
    source: int,
    target: NDArray[np.bool_],
    *,
    entry_ok: NDArray[np.bool_] | None = None,
    node_ok: NDArray[np.bool_] | None = None,
) -> tuple[list[int], int]:
    """Shortest path from ``source`` to the nearest ``target`` location.

    ``lat``/``lon`` are in radians. Returns the path (empty when none) and the
    number of expansions.
    """
    n = indptr.shape[0] - 1
    entry_ok = np.ones(indices.shape[0], np.bool_) if entry_ok is None else entry_ok
    node_ok = np.ones(n, np.bool_) if node_ok is None else node_ok
    tgt = np.flatnonzero(target)
    if tgt.size == 0:
        return [], 0
    c_lat, c_lon = float(lat[tgt].mean()), float(lon[tgt].mean())
    radius = float(spread_m(c_lat, c_lon, lat[tgt], lon[tgt]).max()) * (1 + 1e-9) + 1e-6
    goal, pred, expanded = nearest_astar(
        indptr, indices, weight, entry_ok, node_ok, np.int64(source), target, lat, lon,
        c_lat, c_lon, radius,
    )  # fmt: skip
    if goal < 0:
        return [], int(expanded)
    path = [int(goal)]
    while pred[path[-1]] >= 0:
        path.append(int(pred[path[-1]]))
    return path[::-1], int(expanded)


def filtered_entries(
    indptr: NDArray[np.int64],
    indices: NDArray[np.int64],
    weight: NDArray[np.float64],
    lat: NDArray[np.float64],
    lon: NDArray[np.float64],
    source: int,
    salient: Sequence[tuple[int, NDArray[np.bool_]]],
    entry_ok: NDArray[np.bool_],
) -> tuple[NDArray[np.bool_], NDArray[np.bool_], int]:
    """Algorithm 1: the filtered graph ζ as entry and node masks.

    Parameters
    ----------
    salient : sequence of (proposition bit, location mask)
        One item per salient feature ``υ`` with the locations it covers.
    entry_ok : ndarray of bool
        Entries that may be used at all (edges not crossing ... are all fine:
        the AL-MDP's rewards judge them; this only excludes nothing by default).

    Returns
    -------
    entries, nodes : ndarray of bool
        The edges (both directions) and vertices of ζ.
    expanded : int
        A* expansions spent.
    """
    n = indptr.shape[0] - 1
    nodes = np.zeros(n, np.bool_)
    nodes[source] = True
    pairs: set[tuple[int, int]] = set()
    expanded = 0
    for bit, mask in salient:
        others = np.zeros(n, np.bool_)
        for b2, m2 in salient:
            if b2 != bit:
                others |= m2
        paths = []
        p, x = astar(indptr, indices, weight, lat, lon, source, mask, entry_ok=entry_ok)
        paths.append(p)
        expanded += x
        if others.any():
            ok = ~others | mask
            p, x = astar(
                indptr, indices, weight, lat, lon, source, mask, entry_ok=entry_ok, node_ok=ok
            )
            paths.append(p)
            expanded += x
        for path in paths:
            nodes[path] = True
            pairs.update(itertools.pairwise(path))
    src = np.repeat(np.arange(n), np.diff(indptr))
    keys = src * n + indices
    want = np.fromiter((min(a, b) * n + max(a, b) for a, b in pairs), np.int64, len(pairs))
    want = np.concatenate([want, (want % n) * n + want // n])
    return np.isin(keys, want), nodes, expanded
