"""Corner refinement: move a thinned route's corners to nearby landmarks that shorten it.

Thinning (:mod:`navchat.planner.thin`) chooses corners among the graph
path's own landmarks. Another landmark close to a corner (the one nearest to
the edge of the dilated town the route bends around, say) can shorten both
of its segments while the flight reads the same letters. Each corner in turn
(the last waypoint too) is replaced by the landmark among its nearest ones
that gives the shortest route with the same collapsed letter sequence, until
no corner moves; the route is then thinned again, since a moved corner can
make another one unnecessary. The route only gets shorter, its trace stays
the same, and the independent checker still judges it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from navchat.maps.hmap import Level, haversine_m
from navchat.planner.kernels.corners import first_same
from navchat.planner.labels import Region, letter_nodes, level_mask, point_mask
from navchat.planner.nearby import nearest_to_location, smallest
from navchat.planner.seglabels import Packed, pack
from navchat.planner.thin import thin_route

__all__ = ["refine_corners"]

_NEAREST = 96
_PASSES = 4
_TOUCH = 160


def refine_corners(
    level: Level,
    regions: Sequence[Sequence[Region]],
    start: tuple[float, float],
    nodes: Sequence[int],
) -> list[int]:
    """A route through landmarks of ``level``, never longer than ``nodes``, same letters.

    Parameters
    ----------
    level : Level
        Where the landmarks (and candidate corners) are.
    regions : sequence of sequence of Region
        ``regions[i]`` makes bit ``i`` of a letter true.
    start : (lat, lon)
    nodes : sequence of int
        The thinned route's landmarks after the start.
    """
    route = [int(v) for v in nodes]
    if not route:
        return route
    packed = pack(regions)
    mask = level_mask(level, regions)
    # the start is not a landmark: its letter is read from the regions
    start_letter = int(point_mask(regions, np.array([start[0]]), np.array([start[1]]))[0])
    # a corner's best move depends only on it and its two neighbours (-1: the start, or none):
    # a pass that finds them as a pass before left them reads that pass's answer
    done: dict[tuple[int, int, int], int] = {}
    for _ in range(_PASSES):
        moved = False
        for k in range(len(route)):
            key = (route[k - 1] if k else -1, route[k], route[k + 1] if k + 1 < len(route) else -1)
            if key not in done:
                near = nearest_to_location(level, route[k], _NEAREST)
                done[key] = _best_corner(level, regions, packed, (mask, start_letter), near,
                                         start, route, k)  # fmt: skip
            best = done[key]
            if best != route[k]:
                route[k] = best
                moved = True
        if not moved:
            break
    lat, lon = level.lat[route], level.lon[route]
    return [route[i] for i in thin_route(regions, start, lat, lon)]


def _best_corner(
    level: Level,
    regions: Sequence[Sequence[Region]],
    packed: Packed,
    masks: tuple[NDArray[np.int32], int],
    near: NDArray[np.int64],
    start: tuple[float, float],
    route: list[int],
    k: int,
) -> int:
    """The landmark that shortens the route most at corner ``k`` with the same letters.

    Candidates: the corner's nearest landmarks and, when the corner is inside
    a region, the landmarks with its letter that make the two segments
    shortest (where a route touches a place it must visit, the best touch
    point can be far from the graph path's).
    """
    lat, lon = np.asarray(level.lat), np.asarray(level.lon)
    mask, start_letter = masks
    p = (start[0], start[1]) if k == 0 else (float(lat[route[k - 1]]), float(lon[route[k - 1]]))
    c = route[k]
    last = k == len(route) - 1
    ends: list[tuple[float, float]] = [p] if last else [p, (float(lat[route[k + 1]]),
                                                            float(lon[route[k + 1]]))]  # fmt: skip
    e_lat = np.asarray([e[0] for e in ends])
    e_lon = np.asarray([e[1] for e in ends])
    pool = [np.asarray(near, np.int64)]
    if mask[c]:
        same = letter_nodes(level, regions, mask, int(mask[c]))
        via = sum(_metres(e_lat[i], e_lon[i], lat[same], lon[same]) for i in range(len(ends)))
        pool.append(same[smallest(np.asarray(via, np.float64), _TOUCH)])
    cand = np.unique(np.concatenate(pool))
    cand = np.concatenate([[c], cand[cand != c]])  # the current corner first: ties keep it
    first = start_letter if k == 0 else mask[route[k - 1]]
    e_mask = np.asarray([first, -1 if last else mask[route[k + 1]]], np.int64)
    length = _metres(e_lat[0], e_lon[0], lat[cand], lon[cand])
    if not last:
        length = length + _metres(lat[cand], lon[cand], e_lat[1], e_lon[1])
    order = np.argsort(length, kind="stable")
    # the shortest candidates first, up to the current corner's length: the first that
    # reads the same letters as the current corner is the move (most corners stay)
    order = order[length[order] < float(length[0]) - 1e-6]
    if order.size == 0:
        return c
    pick = np.concatenate([[0], order])
    e_lon2 = np.asarray([e_lon[0], e_lon[-1]], np.float64)
    e_lat2 = np.asarray([e_lat[0], e_lat[-1]], np.float64)
    hit = first_same(lon[cand[pick]], lat[cand[pick]], mask[cand[pick]].astype(np.int64),
                      e_lon2, e_lat2, e_mask, last, *packed.arrays())  # fmt: skip
    return int(cand[pick[hit]]) if hit > 0 else c


def _metres(
    a_lat: float | NDArray[np.float64],
    a_lon: float | NDArray[np.float64],
    b_lat: float | NDArray[np.float64],
    b_lon: float | NDArray[np.float64],
) -> NDArray[np.float64]:
    return np.asarray(haversine_m(a_lat, a_lon, b_lat, b_lon), dtype=np.float64)
