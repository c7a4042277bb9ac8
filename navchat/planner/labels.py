"""Where each proposition is true: regions, landmark labels and edge letter sequences.

A proposition bound to map features is true wherever the robot is inside one
of them (polygons) or within the accept radius of one (every other feature,
taken at the point the map uses for it). A landmark's label is the set of
propositions true at its point, so a landmark inside Pawtucket carries
Pawtucket's proposition whatever level the landmark sits at.

A straight edge can enter and leave regions between its two ends, and reading
it as one letter loses the order of those changes. Each edge that meets a
region boundary therefore gets its exact sequence of letters, computed from
the intervals of the segment inside each region; all other edges read only
their end's label. Segments are straight in lon/lat, the same reading the
plan checker uses.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray

from navchat.maps.derived import KeptValues
from navchat.maps.edgeboxes import box_index, edges_meeting_box
from navchat.maps.hmap import Level
from navchat.planner.boundgrid import near_boundary
from navchat.planner.regions import DEG_M, Region, RegionKey, region_of

__all__ = [
    "EdgeLetters",
    "Region",
    "boundary_landmarks",
    "boxes_meeting_legs",
    "edge_letters",
    "letter_nodes",
    "point_mask",
    "region_of",
    "segment_sequences",
]


def point_mask(
    regions: Sequence[Sequence[Region]], lat: NDArray[np.float64], lon: NDArray[np.float64]
) -> NDArray[np.int32]:
    """Letter bit masks of points: bit ``i`` when inside any region of ``regions[i]``."""
    lat, lon = np.atleast_1d(np.asarray(lat, float)), np.atleast_1d(np.asarray(lon, float))
    mask = np.zeros(lat.shape[0], np.int32)
    flat, box = _flat_bounds(regions)
    if not flat or lat.shape[0] == 0:
        return mask
    order = np.argsort(lon, kind="stable")
    lon_sorted = lon[order]
    # each region's longitude strip of the points at once: most regions of a long list
    # ('every school') hold none of a route's few points
    lo = np.searchsorted(lon_sorted, box[:, 0])
    hi = np.searchsorted(lon_sorted, box[:, 2], "right")
    for k in np.flatnonzero(hi > lo):
        bit, reg = flat[k]
        strip = order[lo[k] : hi[k]]
        sel = strip[(lat[strip] >= box[k, 1]) & (lat[strip] <= box[k, 3])]
        if sel.size:
            hit = sel[reg.contains(lat[sel], lon[sel])]
            mask[hit] |= 1 << bit
    return mask


def boxes_meeting_legs(
    box: NDArray[np.float64],
    a_lat: NDArray[np.float64],
    a_lon: NDArray[np.float64],
    b_lat: NDArray[np.float64],
    b_lon: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """``(region, leg)``: whether region box ``box[r]`` meets the box of leg ``a→b``.

    Only those regions can hold a point of the leg: a proposition bound to
    thousands of places ("avoid every school") is read near each leg alone.
    """
    lo_x, hi_x = np.minimum(a_lon, b_lon), np.maximum(a_lon, b_lon)
    lo_y, hi_y = np.minimum(a_lat, b_lat), np.maximum(a_lat, b_lat)
    x0, y0, x1, y1 = (box[:, i : i + 1] for i in range(4))
    return np.asarray((lo_x <= x1) & (hi_x >= x0) & (lo_y <= y1) & (hi_y >= y0))


def _flat_bounds(
    regions: Sequence[Sequence[Region]],
) -> tuple[list[tuple[int, Region]], NDArray[np.float64]]:
    """Every region with its letter bit, and their bounds as an (R, 4) array."""
    flat = [(bit, reg) for bit, group in enumerate(regions) for reg in group]
    box = np.asarray([reg.bounds() for _, reg in flat], np.float64).reshape(-1, 4)
    return flat, box


def segment_sequences(
    regions: Sequence[Sequence[Region]],
    a_lat: NDArray[np.float64],
    a_lon: NDArray[np.float64],
    b_lat: NDArray[np.float64],
    b_lon: NDArray[np.float64],
) -> list[list[int]]:
    """The collapsed letter sequence along each segment ``a→b``, ends included."""
    a_lat, a_lon = np.atleast_1d(a_lat).astype(float), np.atleast_1d(a_lon).astype(float)
    b_lat, b_lon = np.atleast_1d(b_lat).astype(float), np.atleast_1d(b_lon).astype(float)
    n = a_lat.shape[0]
    spans: list[list[tuple[float, float, int]]] = [[] for _ in range(n)]
    flat, box = _flat_bounds(regions)
    meets = boxes_meeting_legs(box, a_lat, a_lon, b_lat, b_lon)
    for r in np.flatnonzero(meets.any(axis=1)):
        bit, reg = flat[r]
        near = np.flatnonzero(meets[r])
        ivs = reg.intervals(a_lon[near], a_lat[near], b_lon[near], b_lat[near])
        for k, iv in zip(near, ivs, strict=True):
            spans[k].extend((t0, t1, bit) for t0, t1 in iv)
    start = point_mask(regions, a_lat, a_lon)
    end = point_mask(regions, b_lat, b_lon)
    return [_sequence(spans[k], int(start[k]), int(end[k])) for k in range(n)]


def _sequence(spans: list[tuple[float, float, int]], first: int, last: int) -> list[int]:
    seq = [first]
    if spans:
        cuts = sorted({0.0, 1.0, *(t for s in spans for t in s[:2])})
        for t0, t1 in itertools.pairwise(cuts):
            if t1 - t0 <= 1e-12:
                continue
            mid = 0.5 * (t0 + t1)
            m = 0
            for s0, s1, bit in spans:
                if s0 <= mid <= s1:
                    m |= 1 << bit
            if m != seq[-1]:
                seq.append(m)
    if last != seq[-1]:
        seq.append(last)
    return seq


@dataclass(frozen=True, eq=False)
class EdgeLetters:
    """Letters of a landmark graph for one binding of propositions.

    Attributes
    ----------
    node : ndarray of int32
        Letter mask of every location.
    edges : dict of int to list of int
        For each undirected edge that meets a region boundary, its collapsed
        letter sequence from ``edges[e, 0]`` to ``edges[e, 1]``.
    letters : frozenset of int
        Every letter the map can produce (node letters and those inside edges):
        DFA transitions on other letters are infeasible here (paper Fig. 4).
    """

    node: NDArray[np.int32]
    edges: dict[int, list[int]]
    letters: frozenset[int]


_Crossings = dict[RegionKey, NDArray[np.int64]]


def _crossings_cache(level: Level) -> _Crossings:
    """Region key → edges meeting its boundary, kept on the level."""
    cache: _Crossings = level.derived.get("planner.crossings", dict)
    return cache


def _edge_boxes(level: Level) -> NDArray[np.float64]:
    """``(minlon, minlat, maxlon, maxlat)`` of every edge, as an (E, 4) array (the map's)."""
    from navchat.maps.indexes import edge_boxes

    return edge_boxes(level)


def _crossing_edges(level: Level, reg: Region) -> NDArray[np.int64]:
    """Edges of ``level`` that meet the region's boundary (cached per region).

    Edges are first filtered by bounding box (vectorised, no geometry), then
    only the candidates become segments for shapely's exact test: cheaper than
    an R-tree over every edge of a 250k-landmark map, which must first build
    all 750k segments.
    """
    cache = _crossings_cache(level)
    if reg.key not in cache:
        if level.edges.shape[0] == 0:
            cache[reg.key] = np.zeros(0, np.int64)
            return cache[reg.key]
        x0, y0, x1, y1 = reg.bounds()
        bb = _edge_boxes(level)
        cand = edges_meeting_box(level, x0, y0, x1, y1)
        if reg.polygon is not None:  # most of a big city's edges are nowhere near its boundary
            cand = cand[near_boundary(reg.polygon, bb[cand])]
        e = level.edges[cand]
        a_lon, a_lat = level.lon[e[:, 0]], level.lat[e[:, 0]]
        b_lon, b_lat = level.lon[e[:, 1]], level.lat[e[:, 1]]
        if reg.polygon is not None:
            lines = shapely.linestrings(
                np.stack([np.column_stack([a_lon, a_lat]), np.column_stack([b_lon, b_lat])], axis=1)
            )
            boundary = shapely.boundary(reg.polygon)
            shapely.prepare(boundary)
            hit = np.asarray(shapely.intersects(lines, boundary), dtype=bool)
        else:
            ivs = reg.intervals(a_lon, a_lat, b_lon, b_lat)
            hit = np.asarray([bool(x) for x in ivs], dtype=bool)
        cache[reg.key] = cand[hit] if len(cand) else cand
    return cache[reg.key]


_BULK = 8  # more uncached regions than this: one query of the edge R-tree for all of them
# ... once the R-tree is built. A process without it (a one-shot command) builds it (0.7 s
# on the 80 km twin) only for more regions than this, and reads fewer one by one, about
# 1 ms each, by the box index (a fifth of a second to make) when more than _INDEXED
_BULK_COLD = 500
_INDEXED = 30


def _bulk_crossings(level: Level, regs: Sequence[Region]) -> None:
    """Fill the crossing cache of many regions with one query of the edge R-tree."""
    cache = _crossings_cache(level)
    polys = [r for r in regs if r.polygon is not None]
    disks = [r for r in regs if r.polygon is None]
    found: dict[RegionKey, list[NDArray[np.int64]]] = {r.key: [] for r in regs}
    if polys:
        bounds = np.asarray([shapely.boundary(r.polygon) for r in polys], dtype=object)
        ri, ei = level.edge_tree.query(bounds, predicate="intersects")
        for r, hit in zip(polys, _by_query(ri, ei, len(polys)), strict=True):
            found[r.key].append(hit)
    if disks:
        boxes = shapely.box(*np.asarray([r.bounds() for r in disks]).T)
        ri, ei = level.edge_tree.query(boxes)
        c_lat = np.asarray([r.lat for r in disks])[ri]
        c_lon = np.asarray([r.lon for r in disks])[ri]
        rad = np.asarray([r.radius_m for r in disks])[ri]
        e = level.edges[ei]
        c = np.cos(np.radians(c_lat)) * DEG_M
        ax, ay = (level.lon[e[:, 0]] - c_lon) * c, (level.lat[e[:, 0]] - c_lat) * DEG_M
        dx = (level.lon[e[:, 1]] - level.lon[e[:, 0]]) * c
        dy = (level.lat[e[:, 1]] - level.lat[e[:, 0]]) * DEG_M
        qa = np.maximum(dx * dx + dy * dy, 1e-18)
        t = np.clip(-(ax * dx + ay * dy) / qa, 0.0, 1.0)  # closest approach
        close = (ax + t * dx) ** 2 + (ay + t * dy) ** 2 <= rad**2
        for r, hit in zip(disks, _by_query(ri[close], ei[close], len(disks)), strict=True):
            found[r.key].append(hit)
    for key, parts in found.items():
        cache[key] = np.unique(np.concatenate(parts)) if parts else np.zeros(0, np.int64)


def _by_query(ri: NDArray[np.int64], ei: NDArray[np.int64], n: int) -> list[NDArray[np.int64]]:
    """``ei`` split by query ``ri``, each part in its order: one sort, not a scan per region.

    >>> [p.tolist() for p in _by_query(np.array([1, 0, 1]), np.array([5, 6, 7]), 3)]
    [[6], [5, 7], []]
    """
    order = np.argsort(ri, kind="stable")
    cut = np.searchsorted(ri[order], np.arange(n + 1))
    return [ei[order[cut[k] : cut[k + 1]]] for k in range(n)]


def boundary_landmarks(level: Level, reg: Region) -> NDArray[np.int64]:
    """Locations at the ends of the edges of ``level`` that meet the region's boundary."""
    cache: dict[RegionKey, NDArray[np.int64]] = level.derived.get("planner.boundary", dict)
    if reg.key not in cache:
        cache[reg.key] = np.unique(level.edges[_crossing_edges(level, reg)].ravel())
    return cache[reg.key]


def lon_order(level: Level) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """The locations of ``level`` in longitude order, and their longitudes (kept on it)."""

    def build() -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        order = np.argsort(level.lon, kind="stable")
        return order, np.asarray(level.lon)[order]

    return level.derived.get("planner.lon_order", build)


def _inside_nodes(level: Level, reg: Region) -> NDArray[np.int64]:
    """Locations of ``level`` inside ``reg`` (cached per level and region)."""
    cache: dict[RegionKey, NDArray[np.int64]] = level.derived.get("planner.inside", dict)
    if reg.key not in cache:
        order, lon_sorted = lon_order(level)
        x0, y0, x1, y1 = reg.bounds()
        strip = order[np.searchsorted(lon_sorted, x0) : np.searchsorted(lon_sorted, x1, "right")]
        sel = strip[(level.lat[strip] >= y0) & (level.lat[strip] <= y1)]
        hit = sel[reg.contains(level.lat[sel], level.lon[sel])] if sel.size else sel
        cache[reg.key] = np.sort(hit)
    return cache[reg.key]


def level_mask(level: Level, regions: Sequence[Sequence[Region]]) -> NDArray[np.int32]:
    """:func:`point_mask` of every location of ``level`` (regions' contents cached)."""
    mask = np.zeros(len(level), np.int32)
    for bit, group in enumerate(regions):
        for reg in group:
            mask[_inside_nodes(level, reg)] |= 1 << bit
    return mask


def letter_nodes(
    level: Level, regions: Sequence[Sequence[Region]], mask: NDArray[np.int32], letter: int
) -> NDArray[np.int64]:
    """The locations whose ``mask`` (:func:`level_mask`) is ``letter`` (not 0), increasing.

    Read among the locations inside the regions of one of its bits (cached per
    region), not over the whole level.
    """
    bit = (letter & -letter).bit_length() - 1
    sets = [_inside_nodes(level, reg) for reg in regions[bit]]
    cand = sets[0] if len(sets) == 1 else np.unique(np.concatenate(sets))
    return cand[mask[cand] == letter]


def edge_letters(level: Level, regions: Sequence[Sequence[Region]]) -> EdgeLetters:
    """Node letters and exact edge letter sequences for ``regions`` on ``level``.

    Edges that meet a region's boundary (found once per region, cached) are
    read by the compiled reader of :mod:`navchat.planner.seglabels`. The edge
    letters and the letters of a set of regions are kept on the level (the
    ``edges`` dict is then shared: read only); the node letters are made anew.
    """
    node = level_mask(level, regions)
    kept: KeptValues[tuple[tuple[RegionKey, ...], ...], tuple[dict[int, list[int]], frozenset[int]]]
    kept = level.derived.get("planner.edge_letters", lambda: KeptValues(_SETS_KEPT))
    key = tuple(tuple(r.key for r in group) for group in regions)
    edges, letters = kept.get(key, lambda: _edge_sequences(level, regions, node))
    return EdgeLetters(node=node, edges=edges, letters=letters)


_SETS_KEPT = 512  # sets of regions whose edge letters are kept at most (some 60 kB each)


def _edge_sequences(
    level: Level, regions: Sequence[Sequence[Region]], node: NDArray[np.int32]
) -> tuple[dict[int, list[int]], frozenset[int]]:
    """The letters along the edges that change letters, and every letter the map produces."""
    from navchat.planner.seglabels import letter_arrays, pack

    cache = _crossings_cache(level)
    todo = [r for group in regions for r in group if r.key not in cache]
    built = "edge_tree" in vars(level)
    if len(todo) > (_BULK if built else _BULK_COLD) and level.edges.shape[0]:
        _bulk_crossings(level, todo)
    elif len(todo) > _INDEXED:
        box_index(level)
    cand = [_crossing_edges(level, reg) for group in regions for reg in group]
    crossing = np.unique(np.concatenate(cand)) if cand else np.zeros(0, np.int64)
    e = level.edges[crossing]
    a, b = e[:, 0], e[:, 1]
    # the ends agree with the node labels, whatever a boundary point says
    out, count = letter_arrays(pack(regions), level.lat[a], level.lon[a], level.lat[b],
                               level.lon[b], node[a], node[b])  # fmt: skip
    changes = (count > 2) | ((count == 2) & (out[:, 0] != out[:, 1]))
    rows = out[:, : int(count.max(initial=0))].tolist()  # a few columns: one conversion
    edges = {c: row[:m] for c, row, m, x in zip(crossing.tolist(), rows, count.tolist(),
                                                 changes.tolist(), strict=True) if x}  # fmt: skip
    read = {v for row, m in zip(rows, count.tolist(), strict=True) for v in row[:m]}
    return edges, frozenset(_node_letters(level, regions, node) | read)


def _node_letters(
    level: Level, regions: Sequence[Sequence[Region]], node: NDArray[np.int32]
) -> set[int]:
    """The letters of the locations: those inside some region's, and 0 if any is in none."""
    inside = [_inside_nodes(level, reg) for group in regions for reg in group]
    if not inside:
        return {0} if len(level) else set()
    found = set(np.flatnonzero(np.bincount(node[np.concatenate(inside)])).tolist())
    return found | {0} if np.count_nonzero(node) < len(level) else found
