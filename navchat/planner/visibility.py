"""The shortest flight over a set of candidate corners with the same trace: A* on visibility.

Thinning and corner moves choose corners near the graph path. The shortest
flight may bend elsewhere: around another corner of a place it must avoid,
or into a place it must visit at another point. A shortest path around
polygons bends only at their corners, so the candidates are the landmarks
nearest to every corner of every region (regions dilated by the clearance
where the formula forbids them), the ends of the edges across
the boundary of every place the trace enters (where a flight touches or clips
it), the route's own corners and their neighbours, and the landmarks around
its end. :func:`navchat.planner.core._flown` then moves the corners found to
better landmarks nearby (:mod:`navchat.planner.corners`).

A state is ``(candidate, position in the route's collapsed trace)``; a straight
segment between any two candidates is a move when the compiled reader reads
exactly the next letters of the trace on it, and it advances the position to
its last letter. A lazy A* from the start to the end of the trace (the
heuristic: the distance to the next place the trace enters, then on to an
end; the route's own length bounds every key) returns the shortest flight
over the candidates; the route is one of them, so the result is never longer
and its trace is the same. After a budget of segment readings the search
stops and keeps the route, which bounds its cost.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray

from navchat.maps.hmap import Level
from navchat.planner.kernels.greatcircle import distance_m
from navchat.planner.kernels.visibility import nearest_of, visibility_search
from navchat.planner.labels import Region, boundary_landmarks, level_mask, lon_order, point_mask
from navchat.planner.nearby import nearest_many, nearest_to_location, smallest
from navchat.planner.regions import DEG_M
from navchat.planner.seglabels import pack, segment_letters

__all__ = ["visibility_route"]

_PER_VERTEX = 16  # landmarks nearest to each corner of a region
# landmarks nearest to each corner of the route, and with the last letter to its end
# (the corner moves after the search try 96 more around each corner it found)
_PER_CORNER = 24
_AT_END = 16
_END_WINDOW = 0.03  # degrees of latitude: a wider window reads a strip as slow as every landmark
_VERTICES = 96  # corners per region at most
# segments read at most, fewer where the regions have more vertices
# (a reading costs in proportion); then the route stays as it was
_BUDGET = 150_000
_BUDGET_VERTICES = 100


def _vertex_landmarks(level: Level, reg: Region) -> NDArray[np.int64]:
    """Landmarks nearest to each corner of a region's polygon (cached on the level)."""

    def build() -> NDArray[np.int64]:
        if reg.polygon is None:
            return np.zeros(0, np.int64)
        # a real town has thousands of vertices: the corners of its outline simplified
        # until at most _VERTICES remain are where a shortest flight can bend
        outline, tol = shapely.boundary(reg.polygon), 1e-5
        xy = shapely.get_coordinates(outline)
        while xy.shape[0] > _VERTICES:
            xy = shapely.get_coordinates(shapely.simplify(outline, tol))
            tol *= 2
        near = nearest_many(level, xy[:, 1], xy[:, 0], _PER_VERTEX)
        return np.unique(np.concatenate(near)) if near else np.zeros(0, np.int64)

    return level.derived.get(f"planner.vertex_landmarks.{reg.key}", build)


def _touch_landmarks(
    level: Level, regions: Sequence[Sequence[Region]], want: Sequence[int]
) -> list[NDArray[np.int64]]:
    """The ends of the edges across the boundary of every place the trace enters.

    A flight touches such a place at a landmark just inside, or clips it
    between two just outside; round a place it never enters it bends only at a
    corner (:func:`_vertex_landmarks`).
    """
    entered = 0
    for m in want:
        entered |= int(m)
    return [boundary_landmarks(level, r) for b, group in enumerate(regions) if entered >> b & 1
            for r in group]  # fmt: skip


def visibility_route(
    level: Level,
    regions: Sequence[Sequence[Region]],
    start: tuple[float, float],
    nodes: Sequence[int],
) -> list[int]:
    """A route through landmarks of ``level``, never longer than ``nodes``, same trace.

    Parameters
    ----------
    level : Level
        Where the landmarks are.
    regions : sequence of sequence of Region
        ``regions[i]`` makes bit ``i`` of a letter true.
    start : (lat, lon)
    nodes : sequence of int
        The route's corners (landmarks after the start).
    """
    route = [int(v) for v in nodes]
    if not route:
        return route
    packed = pack(regions)
    mask = level_mask(level, regions)
    s_letter = int(point_mask(regions, np.array([start[0]]), np.array([start[1]]))[0])
    lat, lon = np.asarray(level.lat, np.float64), np.asarray(level.lon, np.float64)
    pts_lat = np.concatenate([[start[0]], lat[route]])
    pts_lon = np.concatenate([[start[1]], lon[route]])
    pts_letter = np.concatenate([[s_letter], mask[route]]).astype(np.int64)
    seqs = segment_letters(packed, pts_lat[:-1], pts_lon[:-1], pts_lat[1:], pts_lon[1:],
                           pts_letter[:-1], pts_letter[1:])  # fmt: skip
    want = [seqs[0][0]]
    for q in seqs:
        for m in q[1:]:
            if m != want[-1]:
                want.append(m)
    pool = [np.asarray(route, np.int64)]
    # where the flight enters a place or skirts it: the ends of the edges across its boundary
    pool += _touch_landmarks(level, regions, want)
    pool += [_vertex_landmarks(level, r) for group in regions for r in group]
    pool += [nearest_to_location(level, c, _PER_CORNER) for c in route]
    pool.append(_near_end(level, mask, route[-1], _AT_END))
    cand = np.unique(np.concatenate(pool))
    cand = cand[np.isin(mask[cand], want)]
    c_lat = np.concatenate([[start[0]], lat[cand]])
    c_lon = np.concatenate([[start[1]], lon[cand]])
    c_letter = np.concatenate([[s_letter], mask[cand]]).astype(np.int64)
    w = np.asarray(want, np.int64)
    h = _to_nearest(c_lat, c_lon, np.flatnonzero(c_letter == w[-1]))
    bound = float(_length(pts_lat, pts_lon)) + 1e-6
    # a corner of a shorter flight lies in the ellipse: from the start, then to an end
    keep = _to_nearest(c_lat, c_lon, np.array([0])) + h < bound
    keep[0] = True
    cand, c_lat, c_lon, c_letter = cand[keep[1:]], c_lat[keep], c_lon[keep], c_letter[keep]
    st = _staged(regions, c_lat, c_lon, c_letter, w, h[keep])
    budget = _BUDGET * _BUDGET_VERTICES // max(_BUDGET_VERTICES, int(packed.x.size))
    chain = visibility_search(c_lat, c_lon, st.px, st.py, c_letter, w, bound, st.h_stay, st.h_pass,
                    st.d_pass, st.h_state, budget, *packed.arrays())  # fmt: skip
    if chain.size == 0:
        return route
    return [int(cand[k - 1]) for k in chain]


def _near_end(level: Level, mask: NDArray[np.int32], end: int, k: int) -> NDArray[np.int64]:
    """The ``k`` landmarks of ``end``'s letter nearest to it (in a local plane), nearest first.

    Read from a window that grows around ``end`` (in longitude order) until
    it holds ``k`` of them closer than any landmark outside it can be: the
    same landmarks, in the same order, as ranking every landmark of that
    letter, whose count is the map's when the route ends outside every place.
    """
    lat, lon = np.asarray(level.lat, np.float64), np.asarray(level.lon, np.float64)
    order, lon_sorted = lon_order(level)
    c = np.cos(np.radians(lat[end]))
    half = 0.005  # degrees of latitude
    while True:
        lo = np.searchsorted(lon_sorted, lon[end] - half / c)
        hi = np.searchsorted(lon_sorted, lon[end] + half / c, "right")
        wide = hi - lo >= len(level) or half > _END_WINDOW
        if wide:  # few of them near: rank them all
            box = np.flatnonzero(mask == mask[end])
        else:
            box = order[lo:hi]
            # in index order: ties rank as among all the letter's landmarks
            box = np.sort(box[(np.abs(lat[box] - lat[end]) <= half) & (mask[box] == mask[end])])
        d = (lat[box] - lat[end]) ** 2 + ((lon[box] - lon[end]) * c) ** 2
        best = smallest(d, k)
        # a landmark outside the window is farther than ``half`` (a hair spared for rounding)
        if wide or (best.size == k and d[best[-1]] < 0.999 * half * half):
            return box[best]
        half *= 2


def _to_nearest(
    lat: NDArray[np.float64], lon: NDArray[np.float64], goal: NDArray[np.int64]
) -> NDArray[np.float64]:
    """Metres from every point to the nearest of ``goal`` (a hair less: a lower bound)."""
    d = nearest_of(np.radians(lat), np.radians(lon), np.asarray(goal, np.int64))
    return np.asarray(d * (1 - 1e-9) - 1e-6, np.float64)


@dataclass(frozen=True)
class _Bounds:
    """Lower bounds of the flight left, per candidate and trace position (see :func:`_staged`)."""

    px: NDArray[np.float64]
    py: NDArray[np.float64]
    h_state: NDArray[np.float64]
    h_stay: NDArray[np.float64]
    h_pass: NDArray[np.float64]
    d_pass: NDArray[np.float64]


def _staged(
    regions: Sequence[Sequence[Region]],
    lat: NDArray[np.float64],
    lon: NDArray[np.float64],
    letter: NDArray[np.int64],
    want: NDArray[np.int64],
    h: NDArray[np.float64],
) -> _Bounds:
    """Lower bounds of the flight left from candidate ``j`` at trace position ``t``.

    ``h_state[j, t]`` is the larger of the distance to the nearest end, and the
    distance to the next place the trace must still enter plus that place's
    distance to the nearest end (both in a local plane, shrunk by 2 % to stay
    below the great circle over the map); infinite where ``j`` cannot be at
    ``t``. A segment read from position ``t`` ends at a position not known
    before: ``h_stay`` is the smallest bound over those before the next place
    entered, ``h_pass`` over those from it on. In the plane a straight segment
    through a place is at least as long as its ends' distances to the place
    (``d_pass``, shrunk too, with a metre to spare; the search
    (:func:`~navchat.planner.kernels.visibility.visibility_search`) compares
    them with the plane coordinates ``px, py``), so most segments keep the
    bound of staying before the place.
    """
    nt = want.shape[0]
    lat0 = float(np.mean(lat))
    sx, sy = np.cos(np.radians(lat0)) * DEG_M, DEG_M
    pts = shapely.points(lon * sx, lat * sy)
    ends = pts[letter == want[-1]]
    per_t = np.tile(h[:, None], (1, nt))
    d_pass = np.zeros((lat.shape[0], nt))
    nxt = np.full(nt, nt)
    for t in range(nt - 1):
        later = [k for k in range(t + 1, nt - 1) if want[k] != 0]
        if not later or not ends.size:
            continue
        nxt[t] = later[0]
        bit = int(want[later[0]]).bit_length() - 1
        shapes = [shapely.transform(r.polygon, lambda c: c * [sx, sy]) if r.polygon is not None
                  else shapely.Point(r.lon * sx, r.lat * sy).buffer(r.radius_m)
                  for r in regions[bit]]  # fmt: skip
        place = shapely.union_all(shapes)
        to_end = float(shapely.distance(ends, place).min())
        to_place = np.asarray(shapely.distance(pts, place))
        per_t[:, t] = np.maximum(h, 0.98 * (to_place + to_end))
        # a disk is read as a circle but measured here as a polygon inside it
        spare = 1.0 + max([0.01 * r.radius_m for r in regions[bit] if r.polygon is None] or [0])
        d_pass[:, t] = np.maximum(0.98 * to_place - spare, 0.0)
    ok = letter[:, None] == want[None, :]
    vals = np.where(ok, per_t, np.inf)
    after = np.minimum.accumulate(vals[:, ::-1], axis=1)[:, ::-1]  # the best from t onwards
    h_stay = np.full_like(vals, np.inf)
    h_pass = np.full_like(vals, np.inf)
    for t in range(nt):
        h_stay[:, t] = vals[:, t : nxt[t]].min(axis=1)
        if nxt[t] < nt:
            h_pass[:, t] = after[:, nxt[t]]
    return _Bounds(
        px=np.ascontiguousarray(lon * sx),
        py=np.ascontiguousarray(lat * sy),
        h_state=np.ascontiguousarray(vals),
        h_stay=h_stay,
        h_pass=h_pass,
        d_pass=d_pass,
    )


def _length(lat: NDArray[np.float64], lon: NDArray[np.float64]) -> float:
    rl, ro = np.radians(lat), np.radians(lon)
    return float(sum(distance_m(rl[k], ro[k], rl[k + 1], ro[k + 1]) for k in range(len(rl) - 1)))
