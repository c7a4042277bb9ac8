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

This module deliberately shares no code with the planners: it is the judge.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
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


def _polygonal(geom: Any) -> bool:
    return geom is not None and int(shapely.get_dimensions(geom)) == 2


def _cuts(
    area: Area, a: NDArray[np.float64], b: NDArray[np.float64], radius_m: float
) -> list[float]:
    """Parameters along ``a→b`` where the segment enters or leaves the area."""
    if _polygonal(area.geometry):
        seg = shapely.LineString([tuple(a), tuple(b)])
        inter = shapely.intersection(seg, shapely.boundary(area.geometry))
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
    """
    pts = np.asarray([start, *waypoints], dtype=float).reshape(-1, 2)  # lat, lon
    lonlat = pts[:, ::-1]
    flat = [(p, area) for p, group in areas.items() for area in group]
    # bounding boxes (lon/lat), widened by the accept radius, to skip far features quickly
    pad = accept_m / 111_195.0 * 1.5
    boxes = np.asarray([_box(area, pad) for _, area in flat]).reshape(-1, 4)
    samples: list[NDArray[np.float64]] = [lonlat[:1]]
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
        cuts = {t for k in near for t in _cuts(flat[k][1], a, b, accept_m)}
        # Sample between boundary crossings, not on them: a point exactly on a shared
        # boundary belongs to both sides and is not a place the robot stays.
        every = np.unique(np.concatenate([uniform, np.fromiter(cuts, float, len(cuts))]))
        grid = np.unique(np.concatenate([uniform, 0.5 * (every[1:] + every[:-1])]))
        grid = grid[grid > 0.0]
        samples.append(a + grid[:, None] * (b - a))
    xy = np.concatenate(samples)
    inside = {p: np.zeros(xy.shape[0], bool) for p in areas}
    for k, (p, area) in enumerate(flat):
        x0, y0, x1, y1 = boxes[k]
        sel = np.flatnonzero(
            (xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0) & (xy[:, 1] <= y1)
        )
        if sel.size:
            inside[p][sel[_inside(area, xy[sel, 0], xy[sel, 1], accept_m)]] = True
    trace: list[frozenset[str]] = []
    for k in range(xy.shape[0]):
        letter = frozenset(p for p, col in inside.items() if col[k])
        if not trace or trace[-1] != letter:
            trace.append(letter)
    return CheckResult(ok=evaluate(formula, trace), trace=trace, length_m=length)
