"""The shortest flight over a route's corners that the automaton accepts, whatever its trace.

Thinning (:mod:`navchat.planner.thin`) and the visibility search
(:mod:`navchat.planner.visibility`) keep a route's *trace*, the collapsed
sequence of letters it reads, so that it satisfies the formula for the same
reason. Another trace can satisfy it too, and be shorter: after ``!c U b``
has seen ``b``, a straight line from ``b`` to the goal may cross ``c``, where
the route kept its trace by bending round it. A paper configuration whose
graph path already crossed ``c`` flies that line, and was then shorter than
the exact planner's route.

Here a state is ``(corner, DFA state)``, a move is a straight segment from a
corner to a later one, read letter by letter by the DFA (a repeated letter is
not read again, as in the product search), and a move may not leave the DFA's
live states. The shortest accepting chain over the route's own corners
(dynamic programming: the moves only go forward) is never longer than the
route, which is one such chain. Letters are read on the planner's regions,
so the places a formula forbids are dilated by the clearance here too; the
independent checker still judges the result.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from navchat.ltl.dfa import DFA
from navchat.maps.hmap import haversine_m
from navchat.planner.labels import Region
from navchat.planner.seglabels import letter_arrays, pack
from navchat.planner.thin import from_start

__all__ = ["shortest_accepted"]

_MAX_CORNERS = 64  # a route with more corners is kept (the pairs grow as its square)


def shortest_accepted(
    dfa: DFA,
    live: NDArray[np.bool_],
    regions: Sequence[Sequence[Region]],
    start: tuple[float, float],
    lat: NDArray[np.float64],
    lon: NDArray[np.float64],
) -> list[int]:
    """Indices of the corners of the shortest accepted flight over ``(lat, lon)``.

    Parameters
    ----------
    dfa : DFA
        The automaton; letters are masks over ``dfa.props``.
    live : ndarray of bool
        DFA states from which the task can still be done.
    regions : sequence of sequence of Region
        ``regions[i]`` makes bit ``i`` of a letter true (for ``dfa.props[i]``).
    start : (lat, lon)
        Where the flight begins (not a corner).
    lat, lon : ndarray
        The route's corners after the start, in order; the flight through all
        of them must be accepted.

    Returns
    -------
    list of int
        Increasing indices into ``lat``/``lon``, the last corner always kept:
        all of them when no accepted chain is shorter by a millimetre.

    Raises
    ------
    ValueError
        When the flight through every corner is not accepted (the route is not
        a plan of this task).
    """
    n = len(lat)
    keep = list(range(n))
    if n < 2 or n > _MAX_CORNERS:
        return keep
    plat, plon, node = from_start(regions, start, lat, lon)
    i, j = np.triu_indices(n + 1, 1)  # every segment from a point to a later one
    try:
        out, count = letter_arrays(pack(regions), plat[i], plon[i], plat[j], plon[j], node[i],
                                   node[j])  # fmt: skip
    except ValueError:  # a line through more letters than the reader keeps: keep the route
        return keep
    length = np.asarray(haversine_m(plat[i], plon[i], plat[j], plon[j]), np.float64)
    q0 = dfa.step(dfa.initial, int(node[0]))
    best, pred = _chains(dfa, live, q0, n + 1, (i, j, out, count, length))
    route_m = float(length[j == i + 1].sum())
    ends = [(best[n][q], q) for q in dfa.accepting if q in best[n]]
    if not ends:
        msg = "the route's own flight is not accepted by the task's automaton"
        raise ValueError(msg)
    cost, q = min(ends)
    if cost >= route_m - 1e-3:
        return keep
    chain = []
    k = n
    while k > 0:
        chain.append(k - 1)
        k, q = pred[k][q]
    return chain[::-1]


Segments = tuple[
    NDArray[np.int64], NDArray[np.int64], NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]
]


def _chains(
    dfa: DFA, live: NDArray[np.bool_], q0: int, n_points: int, segs: Segments
) -> tuple[list[dict[int, float]], list[dict[int, tuple[int, int]]]]:
    """Per point, the shortest flight to it in each DFA state, and where it came from.

    The segments run from a point to a later one only, so the points in order
    are a topological order and one forward pass settles them.
    """
    i, j, out, count, length = segs
    best: list[dict[int, float]] = [{} for _ in range(n_points)]
    pred: list[dict[int, tuple[int, int]]] = [{} for _ in range(n_points)]
    best[0][q0] = 0.0
    table = dfa.table
    first = np.searchsorted(i, np.arange(n_points))  # each point's segments are a run
    for a in range(n_points - 1):
        for q, d in sorted(best[a].items()):
            for k in range(int(first[a]), int(first[a + 1])):
                q2, prev = q, int(out[k, 0])
                for m in out[k, 1 : count[k]]:
                    if m != prev:
                        q2 = int(table[q2, m])
                    prev = int(m)
                if not live[q2]:
                    continue
                b, nd = int(j[k]), d + float(length[k])
                if nd < best[b].get(q2, np.inf) - 1e-9:
                    best[b][q2] = nd
                    pred[b][q2] = (a, q)
    return best, pred
