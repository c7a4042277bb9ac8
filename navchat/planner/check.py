"""Plan checking, as docs/contract.md (section 4) defines a correct plan.

The robot flies straight segments (straight in lon/lat) from the start through
every waypoint. A proposition is true wherever the robot is inside one of its
features' areas, or within the accept radius of a feature without an area
(taken at the feature's point). The positions along the flight are sampled
densely (at most ``step_m`` apart, plus the middle of every stretch between
two places where the segment crosses a feature's boundary, so that no visit
is missed however short), labelled, collapsed where consecutive labels are
equal, and the formula is evaluated on that trace with finite-trace LTLf
semantics.

Clearance: the robot must be outside a place at a moment when being inside it
there (and only there) would make the formula fail on the flown trace; at
such moments the flight must keep ``clearance_m`` metres from the place. The
distance is measured from the flown polyline of every stretch of such moments
(from its first sample to its last, through the route's corners between) to
the place, in a local metric plane per feature.

This module deliberately shares no code with the planners: it is the judge.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray

from navchat.ltl.formula import Formula, evaluate
from navchat.maps.hmap import haversine_m
from navchat.planner.checkcuts import Area, View, merged, polygonal, segment_cuts

__all__ = ["Area", "CheckResult", "check_route"]


@dataclass(frozen=True)
class CheckResult:
    """The verdict on a route."""

    ok: bool
    trace: list[frozenset[str]]
    length_m: float
    formula_ok: bool = True
    min_clearance_m: float | None = None  # None: no place had to be avoided
    closest: str | None = None  # the proposition of that closest avoided place


def _box(area: Area, pad: float) -> NDArray[np.float64]:
    """The area's bounding box, widened by ``pad`` degrees of latitude."""
    if polygonal(area.geometry):
        x0, y0, x1, y1 = shapely.bounds(area.geometry)
        return np.asarray([x0 - pad, y0 - pad, x1 + pad, y1 + pad])
    pad_x = pad / max(float(np.cos(np.radians(area.lat))), 1e-6)
    return np.asarray([area.lon - pad_x, area.lat - pad, area.lon + pad_x, area.lat + pad])


def _inside(
    area: Area, lon: NDArray[np.float64], lat: NDArray[np.float64], radius_m: float
) -> NDArray[np.bool_]:
    if polygonal(area.geometry):
        return np.asarray(shapely.intersects_xy(area.geometry, lon, lat))
    return np.asarray(haversine_m(lat, lon, area.lat, area.lon) <= radius_m)


def check_route(
    formula: Formula,
    areas: Mapping[str, Sequence[Area]],
    start: tuple[float, float],
    waypoints: Sequence[tuple[float, float]],
    *,
    accept_m: float = 50.0,
    step_m: float = 10.0,
    clearance_m: float = 0.0,
) -> CheckResult:
    """Whether flying ``start → waypoints`` satisfies ``formula``.

    Parameters
    ----------
    formula : Formula
        Grounded formula over the keys of ``areas``.
    areas : mapping of str to sequence of Area
        Each proposition's features.
    start : (lat, lon)
    waypoints : sequence of (lat, lon)
    accept_m : float
        Radius around features without an area.
    step_m : float
        Largest distance between two samples of a segment.
    clearance_m : float
        Distance to keep from every place while the formula requires the
        robot to be outside it; ``ok`` is False when the flight comes closer
        (by more than 2 %, the spread of the local metric planes).
    """
    pts = np.asarray([start, *waypoints], dtype=float).reshape(-1, 2)  # lat, lon
    lonlat = pts[:, ::-1]
    flat = [(p, area) for p, group in areas.items() for area in group]
    views = [View(area) for _, area in flat]
    # bounding boxes (lon/lat), widened by the accept radius, to skip far features quickly
    pad = accept_m / 111_195.0 * 1.5
    boxes = np.asarray([_box(area, pad) for _, area in flat]).reshape(-1, 4)
    pad_clear = max(4 * clearance_m, 1000.0) / 111_195.0
    cuts = segment_cuts(views, boxes, lonlat, accept_m, pad_clear)
    samples: list[NDArray[np.float64]] = [lonlat[:1]]
    seg_of: list[NDArray[np.int64]] = [np.zeros(1, np.int64)]
    length = 0.0
    for i in range(len(pts) - 1):
        a, b = lonlat[i], lonlat[i + 1]
        seg_m = float(haversine_m(pts[i, 0], pts[i, 1], pts[i + 1, 0], pts[i + 1, 1]))
        length += seg_m
        uniform = np.linspace(0.0, 1.0, max(2, int(np.ceil(seg_m / step_m)) + 1))
        # Sample between boundary crossings, not on them: a point exactly on a shared
        # boundary belongs to both sides and is not a place the robot stays.
        every = merged(uniform, np.fromiter(cuts[i], float, len(cuts[i])))
        grid = merged(uniform, 0.5 * (every[1:] + every[:-1]))
        grid = grid[grid > 0.0]
        # a + t (b - a), a column at a time (a broadcast over pairs is several times slower)
        d = b - a
        samples.append(np.column_stack([a[0] + grid * d[0], a[1] + grid * d[1]]))
        seg_of.append(np.full(grid.shape[0], i, np.int64))
    xy = np.concatenate(samples)
    trace, pos = _trace(xy, list(areas), flat, boxes, accept_m)
    formula_ok = evaluate(formula, trace)
    flight = _Flight(xy, np.concatenate(seg_of), lonlat)
    clear, closest = _clearance(formula, trace, pos, flight, flat, views, accept_m)
    clear_ok = clear is None or clear >= clearance_m * 0.98 - 1e-6
    return CheckResult(
        ok=formula_ok and clear_ok,
        trace=trace,
        length_m=length,
        formula_ok=formula_ok,
        min_clearance_m=clear,
        closest=closest,
    )


def _trace(
    xy: NDArray[np.float64],
    names: list[str],
    flat: list[tuple[str, Area]],
    boxes: NDArray[np.float64],
    accept_m: float,
) -> tuple[list[frozenset[str]], NDArray[np.int64]]:
    """The collapsed trace of label sets along the samples, and each sample's position in it."""
    x, y = np.ascontiguousarray(xy[:, 0]), np.ascontiguousarray(xy[:, 1])
    code = np.zeros(xy.shape[0], np.int64)
    for k, (p, area) in enumerate(flat):
        x0, y0, x1, y1 = boxes[k]
        sel = np.flatnonzero((x >= x0) & (x <= x1) & (y >= y0) & (y <= y1))
        if sel.size:
            code[sel[_inside(area, x[sel], y[sel], accept_m)]] |= 1 << names.index(p)
    change = np.empty(code.shape[0], bool)
    change[:1] = True
    np.not_equal(code[1:], code[:-1], out=change[1:])
    pos = np.cumsum(change) - 1  # the trace position of each sample
    trace = [frozenset(p for j, p in enumerate(names) if int(c) >> j & 1) for c in code[change]]
    return trace, pos


@functools.lru_cache(maxsize=1024)
def _must_avoid(
    formula: Formula, trace: tuple[frozenset[str], ...], props: tuple[str, ...]
) -> NDArray[np.bool_]:
    """``must[i, j]``: being inside ``props[j]`` at step ``i`` would fail the formula.

    Kept for the formula and trace: routes of one task, or of tasks alike, read the same
    trace, and its probes are most of a short check's formula work.
    """
    must = np.zeros((len(trace), len(props)), bool)
    for i, letter in enumerate(trace):
        for j, p in enumerate(props):
            if p not in letter:
                # a moment inside p, inserted in the stay at step i
                probe = [*trace[: i + 1], letter | {p}, *trace[i:]]
                must[i, j] = not evaluate(formula, probe)
    must.flags.writeable = False  # shared by every check of this formula and trace
    return must


@dataclass(frozen=True)
class _Flight:
    """The samples (lon/lat), the segment each lies on, and the route's corners."""

    xy: NDArray[np.float64]
    seg: NDArray[np.int64]
    corners: NDArray[np.float64]

    def stretches(self, sel: NDArray[np.int64]) -> list[NDArray[np.float64]]:
        """The flown polylines through each run of consecutive samples in ``sel``.

        A run's polyline starts and ends at its first and last sample and bends
        at the route's corners between them, so it is the flight itself, not
        only its samples.
        """
        if sel.size == 0:
            return []
        breaks = np.flatnonzero(np.diff(sel) != 1)
        firsts, lasts = np.r_[sel[0], sel[breaks + 1]], np.r_[sel[breaks], sel[-1]]
        return [
            np.vstack([self.xy[i : i + 1], self.corners[self.seg[i] + 1 : self.seg[j] + 1],
                       self.xy[j : j + 1]])
            for i, j in zip(firsts, lasts, strict=True)
        ]  # fmt: skip


def _clearance(
    formula: Formula,
    trace: list[frozenset[str]],
    pos: NDArray[np.int64],
    flight: _Flight,
    flat: list[tuple[str, Area]],
    views: list[View],
    accept_m: float,
) -> tuple[float | None, str | None]:
    """The smallest distance to a place while it must be avoided, and its proposition."""
    props = sorted({p for p, _ in flat})
    must = _must_avoid(formula, tuple(trace), tuple(props))
    best: float | None = None
    who: str | None = None
    # nearest first by a bound no larger than the distance: the rest cannot be closer
    # ("avoid every school" is some 9,000 places, nearly all of them kilometres away)
    bound = _lower_bounds(views, flight.corners, accept_m)
    for k in np.argsort(bound, kind="stable"):
        if best is not None and bound[k] >= best:
            break
        (p, _), view = flat[k], views[k]
        sel = np.flatnonzero(must[pos, props.index(p)])
        if sel.size == 0:
            continue
        d = min(_distance_m(view, line, accept_m) for line in flight.stretches(sel))
        if best is None or d < best:
            best, who = d, p
    return best, who


def _lower_bounds(
    views: Sequence[View], corners: NDArray[np.float64], accept_m: float
) -> NDArray[np.float64]:
    """Per area, metres from the whole flight to a disk holding the area (in its plane).

    Never more than :func:`_distance_m` of any stretch of the flight: the
    stretches lie on the flight, and the area in the disk (a point feature's
    disk is its accept radius; a polygon's holds its bounding box).
    """
    if not views:
        return np.zeros(0)
    n = len(views)
    centre, radius, plane = np.empty((n, 2)), np.empty(n), np.empty((n, 2))
    for k, v in enumerate(views):
        plane[k] = v.plane
        if v.polygonal:
            x0, y0, x1, y1 = shapely.bounds(v.area.geometry)
            centre[k] = (x0 + x1) / 2, (y0 + y1) / 2
            radius[k] = np.hypot((x1 - x0) / 2 * v.plane[0], (y1 - y0) / 2 * v.plane[1])
        else:
            centre[k], radius[k] = (v.area.lon, v.area.lat), accept_m
    pts = corners[None, :, :] * plane[:, None, :]  # (area, corner, xy) in each area's plane
    c = (centre * plane)[:, None, :]
    if pts.shape[1] == 1:
        gap = np.hypot(*(pts[:, 0, :] - c[:, 0, :]).T)
    else:
        a, d = pts[:, :-1, :], pts[:, 1:, :] - pts[:, :-1, :]
        t = np.clip(((c - a) * d).sum(-1) / np.maximum((d * d).sum(-1), 1e-18), 0.0, 1.0)
        gap = np.hypot(*np.moveaxis(a + t[..., None] * d - c, -1, 0)).min(axis=1)
    # a hair below: the same arithmetic as _distance_m, so rounding cannot lift it above
    return np.maximum(gap - radius, 0.0) * (1 - 1e-9) - 1e-6


def _distance_m(view: View, line: NDArray[np.float64], accept_m: float) -> float:
    """Metres from a flown polyline (lon/lat) to the area (0 where it enters)."""
    area = view.area
    if view.polygonal:
        s = view.plane
        pts = line * s
        geom = shapely.LineString(pts) if pts.shape[0] > 1 else shapely.Point(pts[0])
        return float(shapely.distance(geom, view.scaled))
    # a disk: the polyline's closest approach to its centre, in its local plane
    s = view.plane
    c = np.array([area.lon, area.lat]) * s
    pts = line * s
    if pts.shape[0] == 1:
        return max(float(np.hypot(*(pts[0] - c))) - accept_m, 0.0)
    a, d = pts[:-1], pts[1:] - pts[:-1]
    nn = np.maximum((d * d).sum(1), 1e-18)
    t = np.clip(((c - a) * d).sum(1) / nn, 0.0, 1.0)
    gap = np.hypot(*(a + t[:, None] * d - c).T)
    return max(float(gap.min()) - accept_m, 0.0)
