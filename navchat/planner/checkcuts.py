"""The checker's geometry: where a flown segment meets an area, or comes closest to one.

Part of the judge (:mod:`navchat.planner.check`), so it shares no code with
the planners: areas are read with shapely, each area's segments in one call.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import shapely
from numpy.typing import NDArray

__all__ = ["Area", "View", "merged", "polygonal", "segment_cuts"]


@dataclass(frozen=True)
class Area:
    """Where one feature makes its proposition true.

    ``geometry`` is a shapely geometry in lon/lat; when it has no area, the
    feature counts as the disk of the accept radius around ``(lat, lon)``.
    """

    geometry: Any
    lat: float
    lon: float


def polygonal(geom: Any) -> bool:
    """Whether ``geom`` is an area (a polygon or multipolygon), not a point or line."""
    return geom is not None and int(shapely.get_dimensions(geom)) == 2


class View:
    """What one check derives from an area, computed once per check: its outline, its plane."""

    def __init__(self, area: Area) -> None:
        self.area = area
        self.polygonal = polygonal(area.geometry)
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


def merged(sorted_: NDArray[np.float64], more: NDArray[np.float64]) -> NDArray[np.float64]:
    """``np.unique`` of both, the first already sorted: the sort merges two runs."""
    z = np.concatenate([sorted_, np.sort(more)])
    z.sort(kind="stable")
    keep = np.empty(z.shape[0], bool)
    keep[:1] = True
    np.not_equal(z[1:], z[:-1], out=keep[1:])
    return z[keep]


def segment_cuts(
    views: list[View],
    boxes: NDArray[np.float64],
    lonlat: NDArray[np.float64],
    radius_m: float,
    pad: float,
) -> list[set[float]]:
    """For each segment, the parameters where it meets an area's boundary, or comes
    closest to a polygon within ``pad`` degrees (each area's segments in one shapely call)."""
    n = lonlat.shape[0] - 1
    out: list[set[float]] = [set() for _ in range(n)]
    if n <= 0:
        return out
    a_all, b_all = lonlat[:-1], lonlat[1:]
    lo, hi = np.minimum(a_all, b_all), np.maximum(a_all, b_all)
    lo_p, hi_p = lo - pad, hi + pad
    near_to: list[tuple[NDArray[np.int64], int]] = []  # (segments, polygon) to cross
    close_to: list[tuple[NDArray[np.int64], int]] = []  # (segments, polygon) to approach
    for k, view in enumerate(views):
        x0, y0, x1, y1 = boxes[k]
        near = np.flatnonzero((x0 <= hi[:, 0]) & (x1 >= lo[:, 0]) & (y0 <= hi[:, 1])
                              & (y1 >= lo[:, 1]))  # fmt: skip
        if not view.polygonal:  # the disk cuts hold the closest approach too
            for i in near:
                out[i].update(_disk_cuts(view.area, a_all[i], b_all[i], radius_m))
            continue
        near_to.append((near, k))
        close_to.append((np.flatnonzero((x0 <= hi_p[:, 0]) & (x1 >= lo_p[:, 0])
                                        & (y0 <= hi_p[:, 1]) & (y1 >= lo_p[:, 1])), k))  # fmt: skip
    # every (segment, polygon) pair in one shapely call each
    _crossings(views, (a_all, b_all), _pairs(near_to), out)
    _closest(views, (a_all, b_all), _pairs(close_to), out)
    return out


def _pairs(
    groups: list[tuple[NDArray[np.int64], int]],
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """The segments and the polygon of each pair, flat."""
    if not groups:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    seg = np.concatenate([g for g, _ in groups])
    return seg, np.concatenate([np.full(g.shape[0], k, np.int64) for g, k in groups])


def _runs(which: NDArray[np.intp], n: int) -> NDArray[np.intp]:
    """Where each of ``n`` geometries' coordinates start in ``get_coordinates``'s output (which
    lists them in order), and the end: no scan of all coordinates per geometry."""
    return np.searchsorted(which, np.arange(n + 1))


def _objects(values: list[Any]) -> NDArray[np.object_]:
    out = np.empty(len(values), dtype=object)
    out[:] = values
    return out


def _lines(a: NDArray[np.float64], b: NDArray[np.float64]) -> Any:
    """Straight segments ``a[i] → b[i]`` as shapely lines."""
    coords = np.empty((a.shape[0], 2, 2))
    coords[:, 0], coords[:, 1] = a, b
    return shapely.linestrings(coords)


def _crossings(
    views: list[View],
    ends: tuple[NDArray[np.float64], NDArray[np.float64]],
    pairs: tuple[NDArray[np.int64], NDArray[np.int64]],
    out: list[set[float]],
) -> None:
    """Parameters along segment ``seg[j]`` where it meets polygon ``poly[j]``'s boundary
    (``ends``: the segments' starts and ends, ``pairs``: ``seg, poly``)."""
    (a_all, b_all), (seg, poly) = ends, pairs
    if seg.size == 0:
        return
    outline = _objects([views[k].boundary for k in poly.tolist()])
    inter = shapely.intersection(_lines(a_all[seg], b_all[seg]), outline)
    pts, which = shapely.get_coordinates(inter, return_index=True)
    at = _runs(which, seg.size)
    for j, i in enumerate(seg):
        a, b = a_all[i], b_all[i]
        d = b - a
        nn = float(d @ d)
        on = pts[at[j] : at[j + 1]]
        if nn == 0.0 or on.shape[0] == 0:
            continue
        out[i].update(float(t) for t in ((on - a) @ d) / nn if 0.0 <= t <= 1.0)


def _disk_cuts(
    area: Area, a: NDArray[np.float64], b: NDArray[np.float64], radius_m: float
) -> list[float]:
    """Parameters along ``a→b`` of the closest approach to a disk and where it meets it."""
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


def _closest(
    views: list[View],
    ends: tuple[NDArray[np.float64], NDArray[np.float64]],
    pairs: tuple[NDArray[np.int64], NDArray[np.int64]],
    out: list[set[float]],
) -> None:
    """Parameters along segment ``seg[j]`` of its closest approach to polygon ``poly[j]``."""
    (a_all, b_all), (seg, poly) = ends, pairs
    if seg.size == 0:
        return
    s = np.asarray([views[k].plane for k in poly.tolist()])  # each polygon's metric plane
    lines = _lines(a_all[seg] * s, b_all[seg] * s)
    shapes = _objects([views[k].scaled for k in poly.tolist()])
    tips, which = shapely.get_coordinates(shapely.shortest_line(lines, shapes),
                                          return_index=True)  # fmt: skip
    at = _runs(which, seg.size)
    for j, i in enumerate(seg):
        mine = tips[at[j] : at[j + 1]]
        if mine.shape[0] == 0:
            continue
        a, d = a_all[i], b_all[i] - a_all[i]
        p = mine[0] / s[j]
        nn = float(d @ d)
        if nn > 0:
            out[i].add(float(np.clip(((p - a) @ d) / nn, 0.0, 1.0)))
