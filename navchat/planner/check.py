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

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import shapely
from numpy.typing import NDArray

from navchat.ltl.formula import Formula, evaluate
from navchat.maps.hmap import haversine_m

__all__ = ["Area", "CheckResult", "check_route"]


@dataclass(frozen=True)
class Area:
    """Where one feature makes its proposition true.

    ``geometry`` is a shapely geometry in lon/lat; when it has no area, the
    feature counts as the disk of the accept radius around ``(lat, lon)``.
    """

    geometry: Any
    lat: float
    lon: float


@dataclass(frozen=True)
class CheckResult:
    """The verdict on a route."""

    ok: bool
    trace: list[frozenset[str]]
    length_m: float
    formula_ok: bool = True
    min_clearance_m: float | None = None  # None: no place had to be avoided
    closest: str | None = None  # the proposition of that closest avoided place


def _polygonal(geom: Any) -> bool:
    return geom is not None and int(shapely.get_dimensions(geom)) == 2


class _View:
    """What one check derives from an area, computed once per check: its outline, its plane."""

    def __init__(self, area: Area) -> None:
        self.area = area
        self.polygonal = _polygonal(area.geometry)
        self.plane = np.array([np.cos(np.radians(area.lat)), 1.0]) * 111_195.0

    @cached_property
    def boundary(self) -> Any:
        """The outline in lon/lat."""
        return shapely.boundary(self.area.geometry)

    @cached_property
    def scaled(self) -> Any:
        """The geometry in the area's local metric plane (metres)."""
        s = self.plane
        out = shapely.transform(self.area.geometry, lambda c: c * s)
        shapely.prepare(out)
        return out


def _cuts(
    view: _View, a: NDArray[np.float64], b: NDArray[np.float64], radius_m: float
) -> list[float]:
    """Parameters along ``a→b`` where the segment enters or leaves the area."""
    area = view.area
    if view.polygonal:
        seg = shapely.LineString([tuple(a), tuple(b)])
        inter = shapely.intersection(seg, view.boundary)
        pts = shapely.get_coordinates(inter)
        d = b - a
        nn = float(d @ d)
        if nn == 0.0 or pts.shape[0] == 0:
            return []
        return [float(t) for t in ((pts - a) @ d) / nn if 0.0 <= t <= 1.0]
    # disk: sample at the closest approach and where the distance equals the radius
    lat0 = np.radians(area.lat)
    scale = np.array([np.cos(lat0), 1.0])
    pa, pb = (a - [area.lon, area.lat]) * scale, (b - [area.lon, area.lat]) * scale
    d = pb - pa
    nn = float(d @ d)
    if nn == 0.0:
        return []
    t_close = float(np.clip(-(pa @ d) / nn, 0.0, 1.0))
    r_deg = radius_m / 111_195.0
    qb, qc = 2 * float(pa @ d), float(pa @ pa) - r_deg**2
    disc = qb * qb - 4 * nn * qc
    out = [t_close]
    if disc > 0:
        out += [
            t for t in ((-qb - disc**0.5) / (2 * nn), (-qb + disc**0.5) / (2 * nn)) if 0 <= t <= 1
        ]
    return out


def _box(area: Area, pad: float) -> NDArray[np.float64]:
    """The area's bounding box, widened by ``pad`` degrees of latitude."""
    if _polygonal(area.geometry):
        x0, y0, x1, y1 = shapely.bounds(area.geometry)
        return np.asarray([x0 - pad, y0 - pad, x1 + pad, y1 + pad])
    pad_x = pad / max(float(np.cos(np.radians(area.lat))), 1e-6)
    return np.asarray([area.lon - pad_x, area.lat - pad, area.lon + pad_x, area.lat + pad])


def _inside(
    area: Area, lon: NDArray[np.float64], lat: NDArray[np.float64], radius_m: float
) -> NDArray[np.bool_]:
    if _polygonal(area.geometry):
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
    views = [_View(area) for _, area in flat]
    # bounding boxes (lon/lat), widened by the accept radius, to skip far features quickly
    pad = accept_m / 111_195.0 * 1.5
    boxes = np.asarray([_box(area, pad) for _, area in flat]).reshape(-1, 4)
    pad_clear = max(4 * clearance_m, 1000.0) / 111_195.0
    samples: list[NDArray[np.float64]] = [lonlat[:1]]
    seg_of: list[NDArray[np.int64]] = [np.zeros(1, np.int64)]
    length = 0.0
    for i in range(len(pts) - 1):
        a, b = lonlat[i], lonlat[i + 1]
        seg_m = float(haversine_m(pts[i, 0], pts[i, 1], pts[i + 1, 0], pts[i + 1, 1]))
        length += seg_m
        uniform = np.linspace(0.0, 1.0, max(2, int(np.ceil(seg_m / step_m)) + 1))
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        near = np.flatnonzero(
            (boxes[:, 0] <= hi[0])
            & (boxes[:, 2] >= lo[0])
            & (boxes[:, 1] <= hi[1])
            & (boxes[:, 3] >= lo[1])
        )
        cuts = {t for k in near for t in _cuts(views[k], a, b, accept_m)}
        cuts |= _closest(views, boxes, a, b, pad_clear)
        # Sample between boundary crossings, not on them: a point exactly on a shared
        # boundary belongs to both sides and is not a place the robot stays.
        every = np.unique(np.concatenate([uniform, np.fromiter(cuts, float, len(cuts))]))
        grid = np.unique(np.concatenate([uniform, 0.5 * (every[1:] + every[:-1])]))
        grid = grid[grid > 0.0]
        samples.append(a + grid[:, None] * (b - a))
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
    inside = {p: np.zeros(xy.shape[0], bool) for p in names}
    for k, (p, area) in enumerate(flat):
        x0, y0, x1, y1 = boxes[k]
        sel = np.flatnonzero(
            (xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0) & (xy[:, 1] <= y1)
        )
        if sel.size:
            inside[p][sel[_inside(area, xy[sel, 0], xy[sel, 1], accept_m)]] = True
    code = np.zeros(xy.shape[0], np.int64)
    for j, p in enumerate(names):
        code |= inside[p].astype(np.int64) << j
    change = np.r_[True, code[1:] != code[:-1]]
    pos = np.cumsum(change) - 1  # the trace position of each sample
    trace = [frozenset(p for j, p in enumerate(names) if int(c) >> j & 1) for c in code[change]]
    return trace, pos


def _must_avoid(formula: Formula, trace: list[frozenset[str]], props: Sequence[str]) -> Any:
    """``must[i, j]``: being inside ``props[j]`` at step ``i`` would fail the formula."""
    must = np.zeros((len(trace), len(props)), bool)
    for i, letter in enumerate(trace):
        for j, p in enumerate(props):
            if p not in letter:
                # a moment inside p, inserted in the stay at step i
                probe = [*trace[: i + 1], letter | {p}, *trace[i:]]
                must[i, j] = not evaluate(formula, probe)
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
    views: list[_View],
    accept_m: float,
) -> tuple[float | None, str | None]:
    """The smallest distance to a place while it must be avoided, and its proposition."""
    props = sorted({p for p, _ in flat})
    must = _must_avoid(formula, trace, props)
    best: float | None = None
    who: str | None = None
    for (p, _), view in zip(flat, views, strict=True):
        sel = np.flatnonzero(must[pos, props.index(p)])
        if sel.size == 0:
            continue
        d = min(_distance_m(view, line, accept_m) for line in flight.stretches(sel))
        if best is None or d < best:
            best, who = d, p
    return best, who


def _distance_m(view: _View, line: NDArray[np.float64], accept_m: float) -> float:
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


def _closest(
    views: list[_View],
    boxes: NDArray[np.float64],
    a: NDArray[np.float64],
    b: NDArray[np.float64],
    pad: float,
) -> set[float]:
    """Parameters along ``a→b`` of its closest approach to each nearby polygon."""
    lo, hi = np.minimum(a, b) - pad, np.maximum(a, b) + pad
    out: set[float] = set()
    d = b - a
    hit = (boxes[:, 0] <= hi[0]) & (boxes[:, 2] >= lo[0])
    hit &= (boxes[:, 1] <= hi[1]) & (boxes[:, 3] >= lo[1])
    for k in np.flatnonzero(hit):
        view = views[k]
        if not view.polygonal:
            continue  # the disk cuts already hold the closest approach
        s = view.plane
        seg = shapely.LineString([tuple(a * s), tuple(b * s)])
        ends = shapely.get_coordinates(shapely.shortest_line(seg, view.scaled))
        if ends.shape[0] == 0:
            continue
        p = ends[0] / s
        nn = float(d @ d)
        if nn > 0:
            out.add(float(np.clip(((p - a) @ d) / nn, 0.0, 1.0)))
    return out
