"""Regions: where one bound feature makes its proposition true, and where a segment is in it.

A polygon feature's region is its area; every other feature's is the disk of
the accept radius around the point the map uses for it (dilated by the
clearance where the formula forbids it, :mod:`navchat.planner.clearance`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import shapely
from numpy.typing import NDArray

from navchat.maps.derived import KeptValues
from navchat.maps.hmap import EARTH_RADIUS_M, Level

__all__ = ["DEG_M", "Region", "RegionKey", "region_of"]

DEG_M = np.pi / 180.0 * EARTH_RADIUS_M
RegionKey = tuple[str, int, float, float]  # level, index, accept radius, clearance


@dataclass(frozen=True, eq=False)
class Region:
    """Where one bound feature makes its proposition true.

    Attributes
    ----------
    polygon : shapely geometry or None
        The feature's area (lon/lat) when it has one.
    lat, lon : float
        The feature's point, used with ``radius_m`` when ``polygon`` is None.
    radius_m : float
        Accept radius for point features.
    key : tuple
        Identity used for caching: ``(level, index, accept radius, clearance)``.
    """

    polygon: Any
    lat: float
    lon: float
    radius_m: float
    key: RegionKey

    def contains(self, lat: NDArray[np.float64], lon: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Whether each point is inside the region."""
        lat, lon = np.asarray(lat, float), np.asarray(lon, float)
        if self.polygon is not None:
            return np.asarray(shapely.intersects_xy(self.polygon, lon, lat))
        dx = (lon - self.lon) * np.cos(np.radians(self.lat)) * DEG_M
        dy = (lat - self.lat) * DEG_M
        return np.asarray(dx * dx + dy * dy <= self.radius_m**2)

    @cached_property
    def rings(self) -> list[NDArray[np.float64]]:
        """The polygon's rings as (n, 2) lon/lat arrays (none for a disk), read once."""
        out: list[NDArray[np.float64]] = []
        if self.polygon is None:
            return out
        for poly in shapely.get_parts(self.polygon):
            if shapely.get_dimensions(poly) != 2:
                continue
            rings = [shapely.get_exterior_ring(poly)]
            rings += [shapely.get_interior_ring(poly, k)
                      for k in range(shapely.get_num_interior_rings(poly))]  # fmt: skip
            out += [np.asarray(shapely.get_coordinates(r), np.float64) for r in rings]
        return out

    @cached_property
    def packs(self) -> KeptValues[Any, Any]:
        """Packed sets of regions led by this one (filled by ``seglabels.pack``; 64 at most)."""
        return KeptValues(64)

    @cached_property
    def dilations(self) -> dict[float, Region]:
        """This region grown by each clearance asked so far (filled by ``clearance.dilate``)."""
        return {}

    def bounds(self) -> tuple[float, float, float, float]:
        """``(minlon, minlat, maxlon, maxlat)``."""
        return self._bounds

    @cached_property
    def _bounds(self) -> tuple[float, float, float, float]:
        # read by every labelling of every task that binds this place
        if self.polygon is not None:
            b = self.polygon.bounds
            return (b[0], b[1], b[2], b[3])
        dlat = self.radius_m / DEG_M * 1.01
        dlon = dlat / max(np.cos(np.radians(self.lat)), 1e-6)
        return (self.lon - dlon, self.lat - dlat, self.lon + dlon, self.lat + dlat)

    def intervals(
        self,
        a_lon: NDArray[np.float64],
        a_lat: NDArray[np.float64],
        b_lon: NDArray[np.float64],
        b_lat: NDArray[np.float64],
    ) -> list[list[tuple[float, float]]]:
        """Parameter intervals ``[t0, t1]`` of each segment ``a→b`` inside the region."""
        if self.polygon is not None:
            return _polygon_intervals(self.polygon, a_lon, a_lat, b_lon, b_lat)
        return _disk_intervals(self, a_lon, a_lat, b_lon, b_lat)


def region_of(level: Level, index: int, accept_m: float) -> Region:
    """The region of location ``index`` of ``level`` (kept on the level, so what a
    region derives -- its rings, its dilations -- is derived once per map)."""
    cache: dict[tuple[int, float], Region] = level.derived.get("planner.regions", dict)
    key = (int(index), float(accept_m))
    if key not in cache:
        cache[key] = _new_region(level, index, accept_m)
    return cache[key]


def _new_region(level: Level, index: int, accept_m: float) -> Region:
    geom = level.geometry_at(int(index))
    poly = geom if geom is not None and shapely.get_dimensions(geom) == 2 else None
    if poly is not None:
        shapely.prepare(poly)
    return Region(
        polygon=poly,
        lat=float(level.lat[index]),
        lon=float(level.lon[index]),
        radius_m=float(accept_m),
        key=(level.name, int(index), float(accept_m), 0.0),
    )


def _polygon_intervals(
    poly: Any,
    a_lon: NDArray[np.float64],
    a_lat: NDArray[np.float64],
    b_lon: NDArray[np.float64],
    b_lat: NDArray[np.float64],
) -> list[list[tuple[float, float]]]:
    coords = np.stack([np.column_stack([a_lon, a_lat]), np.column_stack([b_lon, b_lat])], axis=1)
    lines = shapely.linestrings(coords)
    inside = shapely.intersection(lines, poly)
    out: list[list[tuple[float, float]]] = []
    for k, piece in enumerate(inside):
        spans: list[tuple[float, float]] = []
        ax, ay = a_lon[k], a_lat[k]
        dx, dy = b_lon[k] - ax, b_lat[k] - ay
        norm = dx * dx + dy * dy
        for part in shapely.get_parts(piece):
            if shapely.get_dimensions(part) != 1 or norm == 0.0:
                continue  # touching points carry no length
            xy = shapely.get_coordinates(part)
            if xy.shape[0] == 0:
                continue
            ts = ((xy[:, 0] - ax) * dx + (xy[:, 1] - ay) * dy) / norm
            spans.append((float(np.clip(ts.min(), 0, 1)), float(np.clip(ts.max(), 0, 1))))
        out.append(sorted(spans))
    return out


def _disk_intervals(
    reg: Region,
    a_lon: NDArray[np.float64],
    a_lat: NDArray[np.float64],
    b_lon: NDArray[np.float64],
    b_lat: NDArray[np.float64],
) -> list[list[tuple[float, float]]]:
    # local tangent plane at the centre: |A + t(B - A) - C|^2 = r^2, a quadratic in t
    c = np.cos(np.radians(reg.lat)) * DEG_M
    ax, ay = (a_lon - reg.lon) * c, (a_lat - reg.lat) * DEG_M
    dx, dy = (b_lon - a_lon) * c, (b_lat - a_lat) * DEG_M
    qa = dx * dx + dy * dy
    qb = 2 * (ax * dx + ay * dy)
    qc = ax * ax + ay * ay - reg.radius_m**2
    out: list[list[tuple[float, float]]] = []
    for k in range(len(ax)):
        if qa[k] == 0.0:
            out.append([(0.0, 1.0)] if qc[k] <= 0 else [])
            continue
        disc = qb[k] ** 2 - 4 * qa[k] * qc[k]
        if disc <= 0:
            out.append([])
            continue
        r = np.sqrt(disc)
        t0, t1 = (-qb[k] - r) / (2 * qa[k]), (-qb[k] + r) / (2 * qa[k])
        t0, t1 = max(t0, 0.0), min(t1, 1.0)
        out.append([(float(t0), float(t1))] if t1 > t0 else [])
    return out
