"""Read OpenStreetMap files (.osm, .osm.pbf, .osm.bz2) into map features.

The level definitions of CONTRIBUTING.md are applied here:

- city: a relation with ``boundary=administrative`` and ``admin_level=8``;
  its point is the ``admin_centre`` member node when present in the file,
  else the centroid of its geometry. When libosmium cannot assemble the area
  (members cut off by the extract), the geometry is approximated by the
  Voronoi cell of its point among all city points, clipped to the extract's
  bounding box and minus the boundaries that did close; the seed point is
  the admin centre or, failing that, the centroid of the member ways present.
- neighbourhood: a node, way or relation with ``place`` in
  {neighbourhood, suburb, quarter}.
- landmark: every other named node, named way, and named
  ``type=multipolygon`` relation, never one with ``boundary=administrative``.

Ways and areas are placed at their centroid, or on the geometry when the
centroid falls outside it (a point on the surface for areas, the midpoint
along the line for lines).
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import osmium
import shapely

from navchat.errors import MapError
from navchat.maps.cities import city_features
from navchat.maps.geo import extract_bbox, feature_points
from navchat.maps.hmap import MapFeature
from navchat.maps.osmfiles import OSM_SUFFIXES, check_osm_path
from navchat.maps.water import is_water

__all__ = ["OSM_SUFFIXES", "OsmData", "check_osm_path", "read_features", "read_osm"]

NEIGHBOURHOOD_PLACES = frozenset({"neighbourhood", "suburb", "quarter"})
# Keys that carry no meaning for grounding and only bloat the bundle.
_DROP_PREFIXES = ("name:", "tiger:", "source", "note", "fixme", "FIXME", "created_by", "gnis:")
# Keys that make a closed way a line (a roundabout, a fence) unless it says area=yes.
_LINE_KEYS = frozenset({"highway", "barrier", "railway", "waterway", "power", "route"})


@dataclass
class OsmData:
    """What :func:`read_osm` found in a file.

    Attributes
    ----------
    features : list of MapFeature
    bbox : tuple of float
        ``(minlon, minlat, maxlon, maxlat)`` of the extract (header box and
        every geometry read).
    stats : dict
        Counts: ``closed`` / ``approximated`` / ``dropped`` admin boundaries,
        features dropped for missing geometry, objects read.
    warnings : list of str
    water : list of shapely geometry
        Water areas (lakes, bays, the sea), named or not (:mod:`navchat.maps.water`).
    """

    features: list[MapFeature]
    bbox: tuple[float, float, float, float]
    stats: dict[str, int] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    water: list[Any] = field(default_factory=list)


def _keep_tags(tags: Any) -> dict[str, str]:
    # name:en is kept: English commands often use the English name of a foreign place.
    return {t.k: t.v for t in tags if t.k == "name:en" or not t.k.startswith(_DROP_PREFIXES)}


def _level_of(tags: Any, osm_type: str) -> str | None:
    """The level an element belongs to, or None (CONTRIBUTING.md definitions)."""
    boundary = tags.get("boundary")
    if osm_type == "relation" and boundary == "administrative" and tags.get("admin_level") == "8":
        return "city"
    if tags.get("place") in NEIGHBOURHOOD_PLACES:
        return "neighbourhood"
    if "name" not in tags or boundary == "administrative":
        return None
    if osm_type == "relation" and tags.get("type") != "multipolygon":
        return None
    return "landmark"


def _is_area_way(tags: dict[str, str]) -> bool:
    area = tags.get("area")
    if area == "no":
        return False
    return area == "yes" or not (_LINE_KEYS & tags.keys())


def _progress(path: Path, enabled: bool) -> Any:
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    return Progress(
        SpinnerColumn(),
        TextColumn(f"reading {path.name}: {{task.completed:,}} objects"),
        TimeElapsedColumn(),
        disable=not (enabled and sys.stderr.isatty()),
        transient=True,
    )


def _scan_relations(path: Path) -> tuple[set[int], dict[int, int]]:
    """First pass: member ways of admin_level=8 relations, and their admin centres."""
    ways: set[int] = set()
    centres: dict[int, int] = {}
    rel: Any
    for rel in osmium.FileProcessor(str(path), osmium.osm.RELATION):
        t = rel.tags
        if t.get("boundary") == "administrative" and t.get("admin_level") == "8":
            for m in rel.members:
                if m.type == "w":
                    ways.add(m.ref)
                elif m.type == "n" and m.role == "admin_centre" and rel.id not in centres:
                    centres[rel.id] = m.ref
    return ways, centres


@dataclass
class _Pending:
    """A way or relation whose point is computed once all geometries are known."""

    level: str
    osm_type: str
    osm_id: int
    name: str
    tags: dict[str, str]
    geometry: Any = None
    members: list[int] = field(default_factory=list)


def _processor(path: Path) -> Any:
    # Untagged nodes are only needed for way geometry (the location table keeps
    # them); skipping them in Python is most of the reading speed.
    untagged = osmium.filter.EmptyTagFilter()
    untagged.enable_for(osmium.osm.NODE)
    return osmium.FileProcessor(str(path)).with_locations().with_areas().with_filter(untagged)


def read_osm(path: str | os.PathLike[str], *, progress: bool = True) -> OsmData:
    """Read an OSM file into :class:`~navchat.maps.hmap.MapFeature` objects.

    Parameters
    ----------
    path : str or PathLike
        A ``.osm``, ``.osm.pbf`` or ``.osm.bz2`` file.
    progress : bool
        Show a progress spinner on stderr (only when it is a terminal).

    Returns
    -------
    OsmData

    Raises
    ------
    MapError
        When the file is missing, empty, not OSM, truncated, or holds no
        location of any level.
    """
    p = check_osm_path(path)
    try:
        return _read(p, progress)
    except MapError:
        raise
    except (RuntimeError, ValueError, OSError, osmium.InvalidLocationError) as err:
        first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
        msg = f"cannot read OSM file {p.name}: {first} (is it a complete .osm/.osm.pbf file?)"
        raise MapError(msg) from None


def read_features(path: str | os.PathLike[str], *, progress: bool = True) -> list[MapFeature]:
    """Read an OSM file and return only its features (see :func:`read_osm`)."""
    return read_osm(path, progress=progress).features


def _node_row(obj: Any, level: str) -> tuple[str, int, str, dict[str, str], float, float]:
    loc = obj.location
    return level, obj.id, obj.tags.get("name", ""), _keep_tags(obj.tags), loc.lon, loc.lat


def _node_features(rows: list[tuple[str, int, str, dict[str, str], float, float]]) -> list[Any]:
    # One call makes all the points: shapely.Point per node was a fifth of the reading time.
    points = shapely.points(np.asarray([(r[4], r[5]) for r in rows], dtype=float).reshape(-1, 2))
    return [
        MapFeature(level=level, osm_type="node", osm_id=osm_id, name=name, tags=tags,
                   geometry=point, lat=lat, lon=lon)
        for (level, osm_id, name, tags, lon, lat), point in zip(rows, points, strict=True)
    ]  # fmt: skip


def _way_geometry(obj: Any, coords: list[tuple[float, float]], tags: dict[str, str]) -> Any:
    """An area for a closed way that is an area, else a line (or a point)."""
    closed = len(obj.nodes) >= 4 and obj.nodes[0].ref == obj.nodes[-1].ref
    if closed and len(coords) >= 4 and _is_area_way(tags):
        return shapely.Polygon(coords)
    if len(coords) >= 2:
        return shapely.LineString(coords)
    return shapely.Point(coords[0])


def _read(p: Path, progress: bool) -> OsmData:
    member_ways, centre_ids = _scan_relations(p)
    wkb = osmium.geom.WKBFactory()
    nodes: list[tuple[str, int, str, dict[str, str], float, float]] = []
    pending: list[_Pending] = []
    relations: dict[int, _Pending] = {}
    areas: dict[int, str] = {}
    way_means: dict[int, tuple[float, float]] = {}
    water: list[Any] = []
    water_relations: set[int] = set()
    stats = {"dropped_features": 0, "objects": 0}
    fp = _processor(p)
    with _progress(p, progress) as bar:
        task = bar.add_task("read", total=None)
        for obj in fp:
            stats["objects"] += 1
            if stats["objects"] % 20000 == 0:
                bar.update(task, completed=stats["objects"])
            if obj.is_node():
                level = _level_of(obj.tags, "node")
                if level is None or not obj.location.valid():
                    continue
                nodes.append(_node_row(obj, level))
            elif obj.is_way():
                level = _level_of(obj.tags, "way")
                wet = is_water(obj.tags)
                if level is None and obj.id not in member_ways and not wet:
                    continue
                coords = [(n.lon, n.lat) for n in obj.nodes if n.location.valid()]
                if wet and len(coords) >= 4 and obj.nodes[0].ref == obj.nodes[-1].ref:
                    water.append(shapely.Polygon(coords))
                if obj.id in member_ways and coords:
                    c = np.asarray(coords)
                    way_means[obj.id] = (float(c[:, 0].mean()), float(c[:, 1].mean()))
                if level is None:
                    continue
                if not coords:
                    stats["dropped_features"] += 1
                    continue
                tags = _keep_tags(obj.tags)
                geom = _way_geometry(obj, coords, tags)
                pending.append(_Pending(level, "way", obj.id, tags.get("name", ""), tags, geom))
            elif obj.is_relation():
                level = _level_of(obj.tags, "relation")
                if is_water(obj.tags) and obj.tags.get("type") == "multipolygon":
                    water_relations.add(obj.id)
                if level is None:
                    continue
                tags = _keep_tags(obj.tags)
                members = [m.ref for m in obj.members if m.type == "w"]
                relations[obj.id] = _Pending(
                    level, "relation", obj.id, tags.get("name", ""), tags, None, members
                )
            elif obj.is_area() and not obj.from_way():
                try:
                    areas[obj.orig_id()] = wkb.create_multipolygon(obj)
                except RuntimeError:
                    continue  # an invalid ring: treated as not assembled
    if stats["objects"] == 0:
        msg = f"OSM file {p.name} contains no OSM objects (empty or not an OSM file)"
        raise MapError(msg)
    header_box = fp.header.box() if fp is not None else None
    features: list[MapFeature] = _node_features(nodes)
    data = _finish(
        p, features, pending, relations, areas, way_means, centre_ids, fp, header_box, stats
    )
    data.water = water + [
        shapely.from_wkb(areas[r]) for r in sorted(water_relations & areas.keys())
    ]
    return data


def _finish(
    p: Path,
    features: list[MapFeature],
    pending: list[_Pending],
    relations: dict[int, _Pending],
    areas: dict[int, str],
    way_means: dict[int, tuple[float, float]],
    centre_ids: dict[int, int],
    fp: Any,
    header_box: Any,
    stats: dict[str, int],
) -> OsmData:
    warnings: list[str] = []
    cities: list[tuple[_Pending, tuple[float, float] | None]] = []
    for rid, rel in relations.items():
        if rid in areas:
            rel.geometry = shapely.from_wkb(areas[rid])
        if rel.level == "city":
            centre = None
            if rid in centre_ids and fp is not None:
                try:
                    loc = fp.node_location_storage.get(centre_ids[rid])
                    centre = (loc.lon, loc.lat)
                except KeyError:
                    centre = None
            cities.append((rel, centre))
        elif rel.geometry is not None:
            pending.append(rel)
        else:
            stats["dropped_features"] += 1
    # Ways and assembled relations: repair invalid rings, then place their points.
    if pending:
        geoms = np.asarray([q.geometry for q in pending], dtype=object)
        bad = ~shapely.is_valid(geoms)
        if bad.any():
            geoms[bad] = shapely.make_valid(geoms[bad])
        points = feature_points(geoms)
        xs, ys = shapely.get_x(points), shapely.get_y(points)
        for q, g, x, y in zip(pending, geoms, xs, ys, strict=True):
            if not (np.isfinite(x) and np.isfinite(y)):
                stats["dropped_features"] += 1
                continue
            features.append(
                MapFeature(q.level, q.osm_type, q.osm_id, q.name, q.tags, g, float(y), float(x))
            )
    box = header_box if header_box is not None and header_box.valid() else None
    corners = None if box is None else (box.bottom_left, box.top_right)
    bbox = extract_bbox(
        np.asarray([f.geometry for f in features], dtype=object),
        None
        if corners is None
        else (corners[0].lon, corners[0].lat, corners[1].lon, corners[1].lat),
    )
    features.extend(city_features(cities, way_means, bbox, stats, warnings))
    if not features:
        msg = f"OSM file {p.name} has no named place, neighbourhood or city to build a map from"
        raise MapError(msg)
    return OsmData(features, bbox, stats, warnings)
