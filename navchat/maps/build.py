"""Build a :class:`~navchat.maps.hmap.HierarchicalMap` from map features.

G is the Delaunay triangulation of each level's points in a local metric
projection (edge weight: great-circle metres). H links each location to the
location of every higher level whose geometry contains its point (the
smallest one when several do). Point neighbourhoods (``place=neighbourhood``
nodes, the common case) get an approximated polygon -- their Voronoi cell
among the neighbourhood points, within :data:`NEIGHBOURHOOD_MAX_RADIUS_M` of
the point and inside the city that contains it -- so that geometric
containment and H agree everywhere.

Clipping with ``center``/``radius_km`` keeps landmarks and neighbourhoods
whose point lies within the radius, and cities whose geometry meets the
disc (a town half inside the radius is still a town the robot can enter).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy.spatial import Delaunay, QhullError

from navchat.errors import MapError
from navchat.maps.bundle import FORMAT_VERSION
from navchat.maps.geo import LocalProjection, contained_in, disc, voronoi_cells
from navchat.maps.hmap import (
    LEVEL_NAMES,
    OSM_TYPES,
    HierarchicalMap,
    Level,
    MapFeature,
    haversine_m,
)
from navchat.maps.water import clip_water

__all__ = ["NEIGHBOURHOOD_MAX_RADIUS_M", "build_map", "delaunay_edges"]

NEIGHBOURHOOD_MAX_RADIUS_M = 1500.0


def delaunay_edges(x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.int32]:
    """Edges ``(i, j)``, ``i < j``, of the Delaunay triangulation of metric points.

    Levels with fewer than three points, or with all points on a line, get
    a chain in order along the line; points at the same place as another are
    joined to it (Qhull leaves them out of the triangulation).
    """
    n = int(np.asarray(x).shape[0])
    if n < 2:
        return np.zeros((0, 2), np.int32)
    pts = np.column_stack([x, y])
    uniq, first, inverse = np.unique(pts, axis=0, return_index=True, return_inverse=True)
    inverse = np.asarray(inverse).reshape(-1)
    pairs: list[NDArray[np.int64]] = []
    # Duplicates: join each repeated point to the first point at that place.
    dup = np.flatnonzero(first[inverse] != np.arange(n))
    if dup.size:
        pairs.append(np.column_stack([first[inverse[dup]], dup]))
    if uniq.shape[0] >= 2:
        pairs.append(first[_unique_edges(uniq)])
    if not pairs:
        return np.zeros((0, 2), np.int32)
    e = np.sort(np.vstack(pairs), axis=1)
    e = np.unique(e, axis=0)
    return e.astype(np.int32)


def _unique_edges(pts: NDArray[np.float64]) -> NDArray[np.int64]:
    """Delaunay edges of distinct points, with a chain fallback for degenerate sets."""
    centred = pts - pts.mean(axis=0)
    if pts.shape[0] >= 3:
        _, sv, vt = np.linalg.svd(centred, full_matrices=False)
        if sv[1] > 1e-9 * max(sv[0], 1e-12):
            try:
                tri = Delaunay(pts)
                s = tri.simplices.astype(np.int64)
                e = np.vstack([s[:, [0, 1]], s[:, [1, 2]], s[:, [0, 2]]])
                if tri.coplanar.size:
                    # Points Qhull could not place (numerically coincident): join them.
                    cp = tri.coplanar.astype(np.int64)
                    e = np.vstack([e, cp[:, [0, 2]]])
                return e
            except QhullError:
                pass
        axis = vt[0]
    else:
        axis = centred[1] - centred[0]
    order = np.argsort(centred @ axis, kind="stable")
    return np.column_stack([order[:-1], order[1:]]).astype(np.int64)


def _level(name: str, feats: Sequence[MapFeature]) -> Level:
    n = len(feats)
    geometry = np.empty(n, dtype=object)
    # A feature made without a geometry (tests, other readers) stands at its point.
    geometry[:] = [shapely.Point(f.lon, f.lat) if f.geometry is None else f.geometry for f in feats]
    return Level(
        name=name,
        osm_type=np.asarray([OSM_TYPES.index(f.osm_type) for f in feats], np.uint8),
        osm_id=np.asarray([f.osm_id for f in feats], np.int64),
        lat=np.asarray([f.lat for f in feats], np.float64),
        lon=np.asarray([f.lon for f in feats], np.float64),
        names=[f.name for f in feats],
        tags=[dict(f.tags) for f in feats],
        geometry=geometry,
        approximated=np.asarray([f.approximated for f in feats], np.bool_),
        edges=np.zeros((0, 2), np.int32),
        edge_length_m=np.zeros(0, np.float64),
    )


def _neighbourhood_cells(
    nb: list[MapFeature], cities: list[MapFeature], proj: LocalProjection
) -> list[MapFeature]:
    """Give point neighbourhoods a polygon: Voronoi cell ∩ max-radius disc ∩ their city."""
    is_point = [f.geometry is None or shapely.get_type_id(f.geometry) in (0, 4) for f in nb]
    if not any(is_point):
        return nb
    lon = np.asarray([f.lon for f in nb])
    lat = np.asarray([f.lat for f in nb])
    x, y = proj.forward(lon, lat)
    pad = 2 * NEIGHBOURHOOD_MAX_RADIUS_M
    box = shapely.box(x.min() - pad, y.min() - pad, x.max() + pad, y.max() + pad)
    cells = voronoi_cells(x, y, box)
    circles = shapely.buffer(shapely.points(x, y), NEIGHBOURHOOD_MAX_RADIUS_M, quad_segs=16)
    cells = proj.to_lonlat(np.asarray(shapely.intersection(cells, circles), dtype=object))
    city_geoms = np.asarray([c.geometry for c in cities], dtype=object)
    home = contained_in(lon, lat, city_geoms)
    out = []
    for i, f in enumerate(nb):
        if not is_point[i]:
            out.append(f)
            continue
        cell = cells[i]
        if home[i] >= 0:
            clipped = shapely.intersection(cell, city_geoms[home[i]])
            if not clipped.is_empty and clipped.area > 0:
                cell = clipped
        out.append(
            MapFeature(
                f.level, f.osm_type, f.osm_id, f.name, f.tags, cell, f.lat, f.lon, approximated=True
            )
        )
    return out


def _clip(
    by_level: dict[str, list[MapFeature]], center: tuple[float, float], radius_km: float
) -> dict[str, list[MapFeature]]:
    out: dict[str, list[MapFeature]] = {}
    r_m = radius_km * 1000.0
    for name, feats in by_level.items():
        if not feats:
            out[name] = []
            continue
        lat = np.asarray([f.lat for f in feats])
        lon = np.asarray([f.lon for f in feats])
        keep = haversine_m(center[0], center[1], lat, lon) <= r_m
        if name == "city":
            circle = disc(center[0], center[1], r_m)
            geoms = np.asarray([f.geometry for f in feats], dtype=object)
            keep |= shapely.intersects(geoms, circle)
        out[name] = [f for f, k in zip(feats, keep, strict=True) if k]
    return out


def _by_level(features: Sequence[MapFeature]) -> dict[str, list[MapFeature]]:
    """Features per level, in a canonical order (type, id) that no reader order changes."""
    by_level: dict[str, list[MapFeature]] = {name: [] for name in LEVEL_NAMES}
    for f in features:
        if f.level not in by_level:
            msg = f"feature osm:{f.osm_type}/{f.osm_id} has unknown level {f.level!r}"
            raise MapError(msg)
        by_level[f.level].append(f)
    for name in LEVEL_NAMES:
        by_level[name].sort(key=lambda f: (OSM_TYPES.index(f.osm_type), f.osm_id))
    return by_level


def _levels_with_graphs(
    by_level: dict[str, list[MapFeature]], proj: LocalProjection
) -> dict[str, Level]:
    """The levels with their Delaunay graphs (G) and containment links (H)."""
    levels = {name: _level(name, by_level[name]) for name in LEVEL_NAMES}
    for lv in levels.values():
        x, y = proj.forward(lv.lon, lv.lat)
        lv.edges = delaunay_edges(x, y)
        e = lv.edges
        lv.edge_length_m = haversine_m(
            lv.lat[e[:, 0]], lv.lon[e[:, 0]], lv.lat[e[:, 1]], lv.lon[e[:, 1]]
        )
    lm, nb, ct = levels["landmark"], levels["neighbourhood"], levels["city"]
    lm.parents = {
        "neighbourhood": contained_in(lm.lon, lm.lat, nb.geometry),
        "city": contained_in(lm.lon, lm.lat, ct.geometry),
    }
    nb.parents = {"city": contained_in(nb.lon, nb.lat, ct.geometry)}
    return levels


def _facts(
    report: Mapping[str, Any] | None, warnings: Sequence[str], nb: Level, ct: Level, clipped: bool
) -> tuple[dict[str, Any], list[str]]:
    """The build report (closed and approximated counts) and the warnings a user should see."""
    rep: dict[str, Any] = dict(report or {})
    rep["closed"] = int((~ct.approximated).sum())
    rep["approximated"] = int(ct.approximated.sum())
    rep["neighbourhoods_approximated"] = int(nb.approximated.sum())
    warns = list(warnings)
    if len(ct) == 0:
        warns.append(
            "the map has no city (no admin_level=8 boundary"
            + (" within the radius" if clipped else " in the source")
            + "): the city level is empty; landmarks and neighbourhoods still work"
        )
    return rep, warns


def build_map(
    features: Sequence[MapFeature],
    *,
    center: tuple[float, float] | None = None,
    radius_km: float | None = None,
    source: dict[str, str] | None = None,
    report: Mapping[str, Any] | None = None,
    warnings: Sequence[str] = (),
    water: Sequence[Any] = (),
) -> HierarchicalMap:
    """Build the hierarchical map (G, H, T) from features.

    Parameters
    ----------
    features : sequence of MapFeature
        What :func:`navchat.maps.osm.read_osm` (or a test) produced.
    center : (lat, lon), optional
        The map's centre; defaults to the median of the features' points.
    radius_km : float, optional
        Keep only locations within this distance of ``center`` (see module
        docstring for cities).
    source : dict, optional
        ``{"path": ..., "sha256": ...}`` of the OSM file.
    report, warnings : optional
        Reader facts and warnings to carry into the map.
    water : sequence of shapely geometry, optional
        Water areas, clipped to the map's extent (:mod:`navchat.maps.water`).

    Returns
    -------
    HierarchicalMap

    Raises
    ------
    MapError
        When ``radius_km`` is not positive, a feature has an unknown level,
        or no location is left after clipping.
    """
    if radius_km is not None and not (np.isfinite(radius_km) and radius_km > 0):
        msg = f"--radius-km must be a positive number of kilometres, got {radius_km}"
        raise MapError(msg)
    by_level = _by_level(features)
    if center is None:
        # The median, not the bbox middle: a few far-off centroids would drag it away.
        lat = np.asarray([f.lat for f in features]) if features else np.zeros(1)
        lon = np.asarray([f.lon for f in features]) if features else np.zeros(1)
        center = (float(np.median(lat)), float(np.median(lon)))
    center = (float(center[0]), float(center[1]))
    proj = LocalProjection(*center)
    by_level["neighbourhood"] = _neighbourhood_cells(
        by_level["neighbourhood"], by_level["city"], proj
    )
    if radius_km is not None:
        by_level = _clip(by_level, center, float(radius_km))
    if not any(by_level.values()):
        where = f" within {radius_km} km of {center}" if radius_km is not None else ""
        msg = f"no landmark, neighbourhood or city{where}: nothing to build a map from"
        raise MapError(msg)
    levels = _levels_with_graphs(by_level, proj)
    nb, ct = levels["neighbourhood"], levels["city"]
    rep, warns = _facts(report, warnings, nb, ct, clipped=radius_km is not None)
    hmap = HierarchicalMap(
        levels=levels,
        center=center,
        radius_km=None if radius_km is None else float(radius_km),
        source=dict(source or {}),
        format_version=FORMAT_VERSION,
        report=rep,
        warnings=warns,
    )
    if water:
        b = hmap.bbox  # a margin: a plan's picture is padded beyond its points
        hmap.water = tuple(clip_water(water, (b[0] - 0.1, b[1] - 0.1, b[2] + 0.1, b[3] + 0.1)))
    return hmap
