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
    for k, view in enumerate(views):
        x0, y0, x1, y1 = boxes[k]
        near = np.flatnonzero((x0 <= hi[:, 0]) & (x1 >= lo[:, 0]) & (y0 <= hi[:, 1])
                              & (y1 >= lo[:, 1]))  # fmt: skip
        if not view.polygonal:  # the disk cuts hold the closest approach too
            for i in near:
                out[i].update(_disk_cuts(view.area, a_all[i], b_all[i], radius_m))
        else:
            _crossings(view, a_all, b_all, near, out)
            close = np.flatnonzero((x0 <= hi_p[:, 0]) & (x1 >= lo_p[:, 0]) & (y0 <= hi_p[:, 1])
                                   & (y1 >= lo_p[:, 1]))  # fmt: skip
            _closest(view, a_all, b_all, close, out)
    return out


def _lines(a: NDArray[np.float64], b: NDArray[np.float64]) -> Any:
    """Straight segments ``a[i] → b[i]`` as shapely lines."""
    coords = np.empty((a.shape[0], 2, 2))
    coords[:, 0], coords[:, 1] = a, b
    return shapely.linestrings(coords)


def _crossings(
    view: View,
    a_all: NDArray[np.float64],
    b_all: NDArray[np.float64],
    near: NDArray[np.int64],
    out: list[set[float]],
) -> None:
    """Parameters along the ``near`` segments where they meet the polygon's boundary."""
    if near.size == 0:
        return
    inter = shapely.intersection(_lines(a_all[near], b_all[near]), view.boundary)
    pts, which = shapely.get_coordinates(inter, return_index=True)
    for j, i in enumerate(near):
        a, b = a_all[i], b_all[i]
        d = b - a
        nn = float(d @ d)
        on = pts[which == j]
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
    view: View,
    a_all: NDArray[np.float64],
    b_all: NDArray[np.float64],
    close: NDArray[np.int64],
    out: list[set[float]],
) -> None:
    """Parameters along the ``close`` segments of their closest approach to the polygon."""
    if close.size == 0:
        return
    s = view.plane
    lines = _lines(a_all[close] * s, b_all[close] * s)
    ends, which = shapely.get_coordinates(shapely.shortest_line(lines, view.scaled),
                                          return_index=True)  # fmt: skip
    for j, i in enumerate(close):
        mine = ends[which == j]
        if mine.shape[0] == 0:
            continue
        a, d = a_all[i], b_all[i] - a_all[i]
        p = mine[0] / s
        nn = float(d @ d)
        if nn > 0:
            out[i].add(float(np.clip(((p - a) @ d) / nn, 0.0, 1.0)))
