"""Small geometry helpers shared by the OSM reader and the map builder.

Geometries are kept in lon/lat degrees; metric work (Delaunay, Voronoi,
buffers) is done in a local equirectangular projection around a centre,
which is accurate to well under 1% over the 80 km maps nav-chat uses.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from numpy.typing import NDArray

from navchat.maps.hmap import EARTH_RADIUS_M

__all__ = [
    "LocalProjection",
    "contained_in",
    "disc",
    "extract_bbox",
    "feature_points",
    "voronoi_cells",
    "voronoi_fill",
]


@dataclass(frozen=True)
class LocalProjection:
    """Equirectangular projection in metres around ``(lat0, lon0)``.

    Examples
    --------
    >>> p = LocalProjection(41.8, -71.4)
    >>> x, y = p.forward(np.array([-71.4]), np.array([41.8]))
    >>> float(x[0]), float(y[0])
    (0.0, 0.0)
    """

    lat0: float
    lon0: float

    @property
    def _kx(self) -> float:
        return float(np.radians(1.0) * EARTH_RADIUS_M * np.cos(np.radians(self.lat0)))

    @property
    def _ky(self) -> float:
        return float(np.radians(1.0) * EARTH_RADIUS_M)

    def forward(
        self, lon: NDArray[np.float64], lat: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Project lon/lat degrees to x/y metres."""
        return (np.asarray(lon) - self.lon0) * self._kx, (np.asarray(lat) - self.lat0) * self._ky

    def inverse(
        self, x: NDArray[np.float64], y: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Unproject x/y metres to lon/lat degrees."""
        return np.asarray(x) / self._kx + self.lon0, np.asarray(y) / self._ky + self.lat0

    def to_metric(self, geoms: NDArray[np.object_]) -> NDArray[np.object_]:
        """Project an array of lon/lat shapely geometries to metres."""

        def fwd(c: NDArray[np.float64]) -> NDArray[np.float64]:
            x, y = self.forward(c[:, 0], c[:, 1])
            return np.column_stack([x, y])

        return np.asarray(shapely.transform(geoms, fwd), dtype=object)

    def to_lonlat(self, geoms: NDArray[np.object_]) -> NDArray[np.object_]:
        """Unproject an array of metric shapely geometries to lon/lat."""

        def inv(c: NDArray[np.float64]) -> NDArray[np.float64]:
            lon, lat = self.inverse(c[:, 0], c[:, 1])
            return np.column_stack([lon, lat])

        return np.asarray(shapely.transform(geoms, inv), dtype=object)


def disc(lat: float, lon: float, radius_m: float, quad_segs: int = 32) -> shapely.Polygon:
    """A circle of ``radius_m`` metres around a point, as a lon/lat polygon."""
    proj = LocalProjection(lat, lon)
    circle = shapely.buffer(shapely.Point(0.0, 0.0), radius_m, quad_segs=quad_segs)
    return proj.to_lonlat(np.asarray([circle], dtype=object))[0]


def voronoi_cells(
    x: NDArray[np.float64], y: NDArray[np.float64], clip: shapely.Geometry
) -> NDArray[np.object_]:
    """Voronoi cell of each point (in the same metric coordinates), clipped to ``clip``.

    Points at the same place share one cell. The result is aligned with the
    input: ``cells[i]`` is the cell of point ``i``.
    """
    n = int(np.asarray(x).shape[0])
    out = np.empty(n, dtype=object)
    if n == 0:
        return out
    # Round to the centimetre so exact and near-exact duplicates share a generator.
    pts = np.round(np.column_stack([x, y]), 2)
    uniq, inverse = np.unique(pts, axis=0, return_inverse=True)
    inverse = np.asarray(inverse).reshape(-1)
    if uniq.shape[0] == 1:
        cells = np.asarray([clip], dtype=object)
    else:
        env = shapely.box(*shapely.bounds(shapely.union(clip, shapely.multipoints(uniq))))
        env = shapely.buffer(env, 1000.0, join_style="mitre")
        coll = shapely.voronoi_polygons(shapely.multipoints(uniq), extend_to=env, ordered=True)
        cells = np.asarray(shapely.get_parts(coll), dtype=object)
        cells = np.asarray(shapely.intersection(cells, clip), dtype=object)
    out[:] = cells[inverse]
    return out


def contained_in(
    lon: NDArray[np.float64],
    lat: NDArray[np.float64],
    geoms: NDArray[np.object_],
    tree: shapely.STRtree | None = None,
    area: NDArray[np.float64] | None = None,
) -> NDArray[np.int32]:
    """For each point, the index of the smallest geometry containing it, or -1.

    ``tree`` (an R-tree over ``geoms``) and ``area`` (their areas) may be given
    by a caller that asks often (they are built here otherwise); the test is
    faster still when the geometries are prepared (``shapely.prepare``).
    """
    out = np.full(np.asarray(lon).shape[0], -1, np.int32)
    if out.size == 0 or len(geoms) == 0:
        return out
    polys = np.asarray(geoms, dtype=object)
    lon, lat = np.asarray(lon, float), np.asarray(lat, float)
    tree = shapely.STRtree(polys) if tree is None else tree
    # boxes first, then the exact test with the polygon first: the predicate query would
    # test each point (prepared) against an unprepared polygon
    pi, gi = tree.query(shapely.points(lon, lat))
    hit = np.asarray(shapely.intersects_xy(polys[gi], lon[pi], lat[pi]), dtype=bool)
    pi, gi = pi[hit], gi[hit]
    if pi.size == 0:
        return out
    size = (shapely.area(polys) if area is None else area)[gi]
    # Smallest containing area first; ties broken by index for determinism.
    order = np.lexsort((gi, size, pi))
    pi, gi = pi[order], gi[order]
    keep = np.r_[True, pi[1:] != pi[:-1]]
    out[pi[keep]] = gi[keep]
    return out


def feature_points(geoms: NDArray[np.object_]) -> NDArray[np.object_]:
    """The point of each way/area: centroid, or on the geometry when it falls outside."""
    cent = shapely.centroid(geoms)
    out = cent.copy()
    poly = shapely.get_type_id(geoms) >= 3
    line = np.isin(shapely.get_type_id(geoms), (1, 2))
    if poly.any():
        inside = shapely.contains_xy(
            geoms[poly], shapely.get_x(cent[poly]), shapely.get_y(cent[poly])
        )
        idx = np.flatnonzero(poly)[~inside]
        out[idx] = shapely.point_on_surface(geoms[idx])
    if line.any():
        idx = np.flatnonzero(line)
        out[idx] = shapely.line_interpolate_point(geoms[idx], 0.5, normalized=True)
    return np.asarray(out, dtype=object)


def voronoi_fill(
    lon: NDArray[np.float64],
    lat: NDArray[np.float64],
    approx: NDArray[np.bool_],
    closed: list[Any],
    bbox: tuple[float, float, float, float],
) -> NDArray[np.object_]:
    """Areas for the points flagged ``approx``: their Voronoi cells within ``bbox``, less the
    ``closed`` areas already known (a cell left empty by them stays whole)."""
    proj = LocalProjection(float(lat.mean()), float(lon.mean()))
    x, y = proj.forward(lon, lat)
    box = proj.to_metric(np.asarray([shapely.box(*bbox)], dtype=object))[0]
    cells = proj.to_lonlat(voronoi_cells(x, y, box))
    taken = shapely.union_all(closed) if closed else None
    for i in np.flatnonzero(approx):
        if taken is not None:
            rest = shapely.difference(cells[i], taken)
            cells[i] = rest if not rest.is_empty else cells[i]
    return cells


def extract_bbox(
    geoms: NDArray[np.object_], header: tuple[float, float, float, float] | None
) -> tuple[float, float, float, float]:
    """``(minlon, minlat, maxlon, maxlat)`` over the geometries and the file header's box."""
    bounds = [shapely.total_bounds(geoms)]
    if header is not None:
        bounds.append(np.asarray(header, dtype=float))
    b = np.vstack([x for x in bounds if np.all(np.isfinite(x))] or [np.zeros(4)])
    return (float(b[:, 0].min()), float(b[:, 1].min()), float(b[:, 2].max()), float(b[:, 3].max()))
