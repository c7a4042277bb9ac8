"""The hierarchical map MP = (G, H, T, Z) of the paper, section III-B.

A :class:`HierarchicalMap` holds three :class:`Level` objects (landmark,
neighbourhood, city). Each level keeps its locations as parallel arrays, the
Delaunay graph over them (G), the containment links to the levels above (H),
and builds its Ball Tree (T) and R-trees over geometries and edges on first
use. The filtered graphs (Z) are made by the planner from these.

Geometries are shapely objects in lon/lat (x = lon, y = lat) degrees.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely
from numpy.typing import NDArray

from navchat.maps.derived import DerivedState
from navchat.maps.wkbgeoms import DeferredGeometries, Geometries

__all__ = [
    "EARTH_RADIUS_M",
    "LEVEL_NAMES",
    "OSM_TYPES",
    "Feature",
    "HierarchicalMap",
    "Level",
    "MapFeature",
    "haversine_m",
]

LEVEL_NAMES: tuple[str, str, str] = ("landmark", "neighbourhood", "city")
OSM_TYPES: tuple[str, str, str] = ("node", "way", "relation")
EARTH_RADIUS_M = 6_371_008.8


def haversine_m(
    lat1: NDArray[np.float64] | float,
    lon1: NDArray[np.float64] | float,
    lat2: NDArray[np.float64] | float,
    lon2: NDArray[np.float64] | float,
) -> NDArray[np.float64]:
    """Great-circle distance in metres between points given in degrees.

    Examples
    --------
    >>> round(float(haversine_m(41.0, -71.0, 42.0, -71.0)))
    111195
    """
    p1, p2 = np.radians(lat1), np.radians(lat2)
    dp = p2 - p1
    dl = np.radians(np.asarray(lon2) - np.asarray(lon1))
    a = np.sin(dp / 2) ** 2 + np.cos(p1) * np.cos(p2) * np.sin(dl / 2) ** 2
    return np.asarray(2 * EARTH_RADIUS_M * np.arcsin(np.sqrt(np.clip(a, 0.0, 1.0))))


@dataclass(frozen=True)
class MapFeature:
    """One location as read from OSM, before the map is built.

    Attributes
    ----------
    level : str
        One of :data:`LEVEL_NAMES`.
    osm_type : str
        ``"node"``, ``"way"`` or ``"relation"``.
    osm_id : int
        The OSM id.
    name : str
        The ``name`` tag (may be empty for unnamed admin boundaries).
    tags : Mapping[str, str]
        The OSM tags kept for grounding.
    geometry : shapely.Geometry
        Point, LineString, Polygon or MultiPolygon in lon/lat.
    lat, lon : float
        The point the map uses for this location: the admin centre for a
        city when present, else the centroid.
    approximated : bool
        True when the geometry is an approximation (a boundary that could not
        be closed from its OSM members).
    """

    level: str
    osm_type: str
    osm_id: int
    name: str
    tags: Mapping[str, str]
    geometry: Any
    lat: float
    lon: float
    approximated: bool = False


@dataclass(frozen=True)
class Feature:
    """A location of a built map, as handed to users (a small value type)."""

    level: str
    index: int
    osm_type: str
    osm_id: int
    name: str
    lat: float
    lon: float
    tags: Mapping[str, str] = field(default_factory=dict)
    #: The area the map uses, when it approximated it (a point neighbourhood's cell, a city
    #: whose boundary the extract cut); None when the feature's own geometry is used.
    approximated_area: Any = field(default=None, compare=False, repr=False)

    @property
    def ref(self) -> str:
        """The ``osm:TYPE/ID`` reference that ``--bind`` accepts."""
        return f"osm:{self.osm_type}/{self.osm_id}"

    def to_dict(self) -> dict[str, Any]:
        """Return the feature object of the JSON plan record.

        An approximated feature also carries ``"approximated": true`` and the
        ``"geometry"`` the map used (GeoJSON, simplified to about 10 m), so that
        anyone can check what a plan reached.
        """
        out: dict[str, Any] = {
            "osm_type": self.osm_type,
            "osm_id": self.osm_id,
            "name": self.name,
            "level": self.level,
            "lat": self.lat,
            "lon": self.lon,
        }
        if self.approximated_area is not None:
            area = shapely.simplify(self.approximated_area, 1e-4, preserve_topology=True)
            out["approximated"] = True
            out["geometry"] = shapely.geometry.mapping(area)
        return out


@dataclass(eq=False)
class Level:
    """The locations of one abstraction level, as parallel arrays.

    Attributes
    ----------
    name : str
        ``"landmark"``, ``"neighbourhood"`` or ``"city"``.
    osm_type : ndarray of uint8
        Index into :data:`OSM_TYPES`.
    osm_id : ndarray of int64
    lat, lon : ndarray of float64
        The point the map uses for each location.
    names : list of str
    tags : list of dict
    geometry : ndarray of object
        Shapely geometries (lon/lat); points for point features. A bundle's
        are decoded on first use (:class:`DeferredGeometries`).
    approximated : ndarray of bool
    edges : ndarray of int32, shape (E, 2)
        Delaunay edges ``(i, j)`` with ``i < j``.
    edge_length_m : ndarray of float64, shape (E,)
        Great-circle length of each edge.
    parents : dict of str to ndarray of int32
        For each higher level, the index of the location containing this one
        there, or -1 (H).
    derived : DerivedState
        What other parts build from this level once (graphs, edge boxes).
    """

    name: str
    osm_type: NDArray[np.uint8]
    osm_id: NDArray[np.int64]
    lat: NDArray[np.float64]
    lon: NDArray[np.float64]
    names: list[str]
    tags: Sequence[dict[str, str]]
    if TYPE_CHECKING:
        geometry: NDArray[np.object_]
    else:
        geometry: Geometries = Geometries()
    approximated: NDArray[np.bool_]
    edges: NDArray[np.int32]
    edge_length_m: NDArray[np.float64]
    parents: dict[str, NDArray[np.int32]] = field(default_factory=dict)
    derived: DerivedState = field(default_factory=DerivedState, repr=False, compare=False)

    def __len__(self) -> int:
        return int(self.lat.shape[0])

    def defer_geometry(self, geometries: DeferredGeometries) -> None:
        """Take the geometries as WKB, to be decoded when :attr:`geometry` is first read."""
        if len(geometries) != len(self):
            msg = f"{len(geometries)} geometries for {len(self)} {self.name} locations"
            raise ValueError(msg)
        self.__dict__["_geometry"] = geometries

    @property
    def geometry_decoded(self) -> bool:
        """True when :attr:`geometry` is an array already (nothing left to decode)."""
        return isinstance(self.__dict__["_geometry"], np.ndarray)

    def geometry_at(self, index: int) -> Any:
        """Geometry ``index``, without decoding the others while they wait as WKB."""
        value = self.__dict__["_geometry"]
        return value[int(index)] if isinstance(value, np.ndarray) else value.one(int(index))

    def feature(self, index: int) -> Feature:
        """Return location ``index`` as a :class:`Feature`."""
        i = int(index)
        return Feature(
            level=self.name,
            index=i,
            osm_type=OSM_TYPES[int(self.osm_type[i])],
            osm_id=int(self.osm_id[i]),
            name=self.names[i],
            lat=float(self.lat[i]),
            lon=float(self.lon[i]),
            tags=self.tags[i],
            approximated_area=self.geometry_at(i) if bool(self.approximated[i]) else None,
        )

    @cached_property
    def csr(self) -> tuple[NDArray[np.int64], NDArray[np.int32], NDArray[np.float64]]:
        """Symmetric adjacency of G as CSR arrays ``(indptr, indices, weights)``."""
        n = len(self)
        if self.edges.shape[0] == 0:
            return np.zeros(n + 1, np.int64), np.zeros(0, np.int32), np.zeros(0, np.float64)
        src = np.concatenate([self.edges[:, 0], self.edges[:, 1]])
        dst = np.concatenate([self.edges[:, 1], self.edges[:, 0]])
        w = np.concatenate([self.edge_length_m, self.edge_length_m])
        order = np.lexsort((dst, src))
        src, dst, w = src[order], dst[order], w[order]
        indptr = np.zeros(n + 1, np.int64)
        np.add.at(indptr, src + 1, 1)
        return np.cumsum(indptr), dst.astype(np.int32), w

    @cached_property
    def ball_tree(self) -> Any:
        """Haversine Ball Tree over the level's points (T)."""
        from sklearn.neighbors import BallTree

        pts = np.radians(np.column_stack([self.lat, self.lon])) if len(self) else np.zeros((1, 2))
        return BallTree(pts, metric="haversine")

    @cached_property
    def geometry_tree(self) -> shapely.STRtree:
        """R-tree (Sort-Tile-Recursive) over the level's geometries."""
        return shapely.STRtree(self.geometry)

    @cached_property
    def edge_lines(self) -> NDArray[np.object_]:
        """The edges of G as straight shapely LineStrings in lon/lat."""
        coords = np.stack(
            [
                np.column_stack([self.lon[self.edges[:, 0]], self.lat[self.edges[:, 0]]]),
                np.column_stack([self.lon[self.edges[:, 1]], self.lat[self.edges[:, 1]]]),
            ],
            axis=1,
        )
        return np.asarray(shapely.linestrings(coords), dtype=object)

    @cached_property
    def edge_tree(self) -> shapely.STRtree:
        """R-tree over the edges of G."""
        return shapely.STRtree(self.edge_lines)

    def nearest(
        self, lat: float, lon: float, k: int = 1
    ) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        """Return the ``k`` nearest locations and their distances in metres."""
        if len(self) == 0:
            return np.zeros(0, np.int64), np.zeros(0)
        k = min(k, len(self))
        dist, idx = self.ball_tree.query(np.radians([[lat, lon]]), k=k)
        return idx[0].astype(np.int64), dist[0] * EARTH_RADIUS_M

    def within(self, lat: float, lon: float, radius_m: float) -> NDArray[np.int64]:
        """Return the locations within ``radius_m`` metres of a point."""
        if len(self) == 0:
            return np.zeros(0, np.int64)
        idx = self.ball_tree.query_radius(np.radians([[lat, lon]]), r=radius_m / EARTH_RADIUS_M)
        return np.sort(idx[0].astype(np.int64))


@dataclass(eq=False)
class HierarchicalMap:
    """The three levels with their graphs, hierarchy and indexes.

    Attributes
    ----------
    levels : dict of str to Level
        Keyed by :data:`LEVEL_NAMES`, all three always present (maybe empty).
    center : tuple of float
        ``(lat, lon)`` the map is centred on.
    radius_km : float or None
        The clipping radius, or None when the whole source was kept.
    source : dict
        ``{"path": str, "sha256": str}`` of the OSM file it was built from.
    format_version : int
        The bundle format it is (or would be) stored as.
    report : dict
        Build facts, e.g. ``{"closed": C, "approximated": A}`` for cities.
    warnings : list of str
        Things a user should know about the build (empty city level, ...).
    derived : DerivedState
        What other parts build from this map once (name indexes, the resolver).
    water : tuple of shapely Polygon
        The map's water areas (lakes, bays, the sea), for pictures only.
    extras : dict
        Data other parts computed at build and the bundle keeps for them
        (numpy arrays and JSON values by name), e.g. ``"grounding"``.
    """

    levels: dict[str, Level]
    center: tuple[float, float]
    radius_km: float | None
    source: dict[str, str]
    format_version: int
    report: dict[str, Any] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    derived: DerivedState = field(default_factory=DerivedState, repr=False, compare=False)
    water: tuple[Any, ...] = ()
    extras: dict[str, Any] = field(default_factory=dict)

    def level(self, name: str) -> Level:
        """Return the level called ``name``."""
        return self.levels[name]

    @property
    def landmarks(self) -> Level:
        """Level 0."""
        return self.levels["landmark"]

    def feature(self, level: str, index: int) -> Feature:
        """Return location ``index`` of ``level`` as a :class:`Feature`."""
        return self.levels[level].feature(index)

    @cached_property
    def bbox(self) -> tuple[float, float, float, float]:
        """``(minlon, minlat, maxlon, maxlat)`` over all locations."""
        lons = np.concatenate([lv.lon for lv in self.levels.values()])
        lats = np.concatenate([lv.lat for lv in self.levels.values()])
        if lons.size == 0:
            return (0.0, 0.0, 0.0, 0.0)
        return (float(lons.min()), float(lats.min()), float(lons.max()), float(lats.max()))

    def landmarks_in(self, level: str, indices: Sequence[int]) -> NDArray[np.int64]:
        """Landmark indices contained (by H) in the given locations of ``level``."""
        if level == "landmark":
            return np.unique(np.asarray(indices, dtype=np.int64))
        parent = self.landmarks.parents[level]
        return np.flatnonzero(np.isin(parent, np.asarray(indices, dtype=np.int64)))

    def info(self) -> dict[str, Any]:
        """The ``map info --json`` record (docs/contract.md, section 6)."""
        levels: dict[str, dict[str, int]] = {}
        for name, lv in self.levels.items():
            levels[name] = {"count": len(lv), "edges": int(lv.edges.shape[0])}
        levels["city"]["closed"] = int(self.report.get("closed", 0))
        levels["city"]["approximated"] = int(self.report.get("approximated", 0))
        return {
            "levels": levels,
            "bbox": list(self.bbox),
            "center": list(self.center),
            "radius_km": self.radius_km,
            "format_version": self.format_version,
            "source": dict(self.source),
            "warnings": list(self.warnings),
        }
