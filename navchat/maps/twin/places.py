"""The real places the Providence twin is built on: towns, their parts, protected areas.

Reads the seed tables shipped in ``navchat/data/places/`` (GeoNames populated places within
100 km of the start, hand-placed extras, 20 protected areas) into the twin's skeleton, in the
twin's local metric projection:

- towns (the future ``admin_level=8`` cities): every municipality under its
  own name, namesakes in two states both kept (Scituate, RI and Scituate,
  MA), with their state. A town's area is the union of the Voronoi cells of
  its centre and of its villages (so Chepachet lies in Glocester), each
  piece cut to :data:`TOWN_MAX_RADIUS_M` around the seed so that coastal
  towns do not run out to sea forever;
- parts: GeoNames places that are villages or neighbourhoods of a municipality (``Dorchester``
  in Boston; ``providence_villages.csv`` names their town): ``place=neighbourhood`` nodes;
- the protected areas with a rough polygon of their real area.

Everything here is deterministic and independent of the twin's radius: the 30 km twin is a
window onto the same world as the 80 km one.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any

import numpy as np
import shapely

from navchat.errors import InternalError
from navchat.maps.geo import LocalProjection, voronoi_cells
from navchat.maps.twin.coast import sea_polygon
from navchat.maps.twin.facilities import facilities

__all__ = [
    "TOWN_MAX_RADIUS_M",
    "TWIN_CENTER",
    "Part",
    "ProtectedArea",
    "Town",
    "TwinWorld",
    "twin_world",
]

#: The start point of the paper's LongRangeLTLTasks (lat, lon).
TWIN_CENTER: tuple[float, float] = (41.82616165, -71.40328014)
#: No town reaches further than this from its centre (New England towns are 50-150 km²).
TOWN_MAX_RADIUS_M = 9_000.0
#: Land kept around every real place centre where the coast trace is coarse.
_KEEP_LAND_M = 600.0
#: Towns' own counts: GeoNames gives a New England town its main village's (Scituate, MA: 5,245).
_MUNICIPAL = "providence_municipal_populations.csv"
#: Pieces of a town cell cut off by the sea smaller than this are dropped.
_MIN_PIECE_M2 = 300_000.0
#: A small place this close to a much larger town centre is part of that town.
_PART_RADIUS_M = 1_500.0


#: A village this close to its town's centre adds no Voronoi seed of its own.
_SAME_POINT_M = 300.0


@dataclass(frozen=True)
class Town:
    """A municipality of the twin (an ``admin_level=8`` city)."""

    key: int
    name: str
    state: str
    population: int
    lat: float
    lon: float
    x: float
    y: float
    cell: shapely.Polygon | shapely.MultiPolygon


@dataclass(frozen=True)
class Part:
    """A real village or neighbourhood inside a town (a neighbourhood node)."""

    key: int
    name: str
    population: int
    lat: float
    lon: float
    x: float
    y: float
    town: int
    state: str = ""


@dataclass(frozen=True)
class ProtectedArea:
    """A real state forest, park, management area or reservation."""

    name: str
    kind: str
    area_km2: float
    lat: float
    lon: float
    x: float
    y: float


@dataclass(frozen=True)
class TwinWorld:
    """Everything real the twin is made of, in metres around :data:`TWIN_CENTER`."""

    proj: LocalProjection
    towns: tuple[Town, ...]
    parts: tuple[Part, ...]
    protected: tuple[ProtectedArea, ...]
    #: Real named landmarks that are not towns (name, kind, lat, lon).
    extras: tuple[tuple[str, str, float, float], ...]
    #: The sea the towns stop at (metres), written as water so pictures show the coast.
    sea: Any = None

    def town_named(self, name: str) -> Town:
        """The town with this name (case-insensitive).

        Raises
        ------
        KeyError
            When no town has that name.
        """
        low = name.lower()
        for t in self.towns:
            if t.name.lower() == low:
                return t
        raise KeyError(name)


def _table(name: str) -> list[dict[str, str]]:
    text = resources.files("navchat.data.places").joinpath(name).read_text(encoding="utf-8")
    return list(csv.DictReader(io.StringIO(text)))


def _seed_places() -> list[dict[str, str]]:
    rows = [r for r in _table("providence_100km_geonames.csv") if "," not in r["name"]]
    for r in _table("providence_extras.csv"):
        if r["kind"] == "town":
            # Sprague, CT (about 2,970 residents; cities500 lacks it).
            rows.append(dict(r, geonameid="-1", population="2970", state="CT"))
    # Real municipalities whose centres cities500 lacks (it lists their villages instead).
    for r in _table("providence_towns_extra.csv"):
        rows.append(dict(r, geonameid="-1", km_from_start="0"))
    pop = {(r["name"], r["state"]): r["population"] for r in _table(_MUNICIPAL)}
    return [dict(r, population=pop.get((r["name"], r["state"]), r["population"])) for r in rows]


def _villages() -> dict[tuple[str, str], str]:
    """(village, state) → its town's name ("" when the nearest town centre owns it)."""
    return {(r["name"], r["state"]): r["town"] for r in _table("providence_villages.csv")}


def _dedupe(rows: list[dict[str, str]], dist: np.ndarray, keep: list[bool]) -> list[bool]:
    """One place per name and state: the one nearest the start wins, parts never shadow a town.

    Namesakes in two states (Lincoln, RI and Lincoln, MA) are both kept:
    the map stores their state, and grounding asks which one is meant.
    """
    order = sorted(range(len(rows)), key=lambda i: (not keep[i], float(dist[i]), rows[i]["name"]))
    seen: set[tuple[str, str]] = set()
    alive = [False] * len(rows)
    for i in order:
        key = (rows[i]["name"].lower(), rows[i]["state"])
        if key not in seen:
            seen.add(key)
            alive[i] = True
    return alive


def _classify(
    rows: list[dict[str, str]], x: np.ndarray, y: np.ndarray, pop: np.ndarray
) -> list[bool]:
    """True where a place is a town, False where it is part of a larger one."""
    villages = _villages()
    is_town = [True] * len(rows)
    order = sorted(range(len(rows)), key=lambda i: (-int(pop[i]), rows[i]["name"]))
    towns: list[int] = []
    for i in order:
        if (rows[i]["name"], rows[i]["state"]) in villages:
            is_town[i] = False
            continue
        near = [
            j
            for j in towns
            if math.hypot(x[i] - x[j], y[i] - y[j]) < _PART_RADIUS_M and pop[i] * 3 < pop[j]
        ]
        if near:
            is_town[i] = False
        else:
            towns.append(i)
    return is_town


def _owners(
    rows: list[dict[str, str]], ti: list[int], alive: list[bool], is_town: list[bool]
) -> dict[int, int]:
    """Row of each village named in ``providence_villages.csv`` → the row of its town.

    Raises
    ------
    InternalError
        When a village names a town the tables do not hold (a broken table).
    """
    villages = _villages()
    town_row = {(rows[i]["name"], rows[i]["state"]): i for i in ti}
    out: dict[int, int] = {}
    for i, r in enumerate(rows):
        town = villages.get((r["name"], r["state"]), "")
        if is_town[i] or not alive[i] or not town:
            continue
        if (town, r["state"]) not in town_row:
            msg = f"twin: {r['name']}, {r['state']} names a town {town!r} that is not in the tables"
            raise InternalError(msg)
        out[i] = town_row[(town, r["state"])]
    return out


def _protected_areas(proj: LocalProjection) -> tuple[ProtectedArea, ...]:
    out = []
    for r in _table("providence_protected_areas.csv"):
        lat, lon = float(r["lat"]), float(r["lon"])
        x, y = proj.forward(np.array([lon]), np.array([lat]))
        out.append(
            ProtectedArea(
                r["name"],
                r["kind"],
                float(r["approx_area_km2"]),
                lat,
                lon,
                float(x[0]),
                float(y[0]),
            )
        )
    return tuple(out)


def _town(
    k: int,
    row: dict[str, str],
    pop: float,
    seeds: list[tuple[float, float, Any]],
    sea: shapely.Geometry,
    where: tuple[float, float],
) -> Town:
    """Town ``k``: the cells of its seeds (centre first) within reach of each, less the sea."""
    x, y, _ = seeds[0]
    pieces_in = [
        shapely.intersection(cell, shapely.Point(sx, sy).buffer(TOWN_MAX_RADIUS_M, quad_segs=8))
        for sx, sy, cell in seeds
    ]
    land = shapely.difference(shapely.union_all(pieces_in), sea)
    centre = shapely.Point(x, y)
    # Keep the piece holding the centre and any real island or peninsula piece.
    pieces = [
        g
        for g in shapely.get_parts(land)
        if isinstance(g, shapely.Polygon) and (g.area >= _MIN_PIECE_M2 or g.covers(centre))
    ]
    if not any(g.covers(centre) for g in pieces):
        msg = f"twin: the cell of {row['name']} lost its centre"
        raise InternalError(msg)
    poly = pieces[0] if len(pieces) == 1 else shapely.MultiPolygon(pieces)
    return Town(
        k,
        row["name"],
        row["state"],
        int(pop),
        where[0],
        where[1],
        float(x),
        float(y),
        shapely.normalize(poly),
    )


def _towns(
    rows: list[dict[str, str]],
    where: list[tuple[float, float, int]],
    sx: np.ndarray,
    sy: np.ndarray,
    seed_town: list[int],
    sea: shapely.Geometry,
) -> list[Town]:
    """The towns over the Voronoi cells of their seeds (the first of each is its centre)."""
    box = shapely.box(-400_000.0, -400_000.0, 400_000.0, 400_000.0)
    seeds: list[list[tuple[float, float, Any]]] = [[] for _ in rows]
    for px, py, k, cell in zip(sx, sy, seed_town, voronoi_cells(sx, sy, box), strict=True):
        seeds[k].append((float(px), float(py), cell))
    return [
        _town(k, row, float(pop), seeds[k], sea, (la, lo))
        for k, (row, (la, lo, pop)) in enumerate(zip(rows, where, strict=True))
    ]


def _facility_seeds(proj: LocalProjection, towns: list[Town]) -> tuple[Any, Any, list[int]]:
    """Points of the facilities that lie outside their town's cell, and their town.

    Raises
    ------
    InternalError
        When a facility names a town the tables do not hold.
    """
    key = {(t.name, t.state): t.key for t in towns}
    fx: list[float] = []
    fy: list[float] = []
    ft: list[int] = []
    for f in facilities():
        if (f.town, f.state) not in key:
            msg = f"twin: {f.name} names a town {f.town}, {f.state} that is not in the tables"
            raise InternalError(msg)
        k = key[(f.town, f.state)]
        x, y = proj.forward(np.array([f.lon]), np.array([f.lat]))
        if not towns[k].cell.covers(shapely.Point(float(x[0]), float(y[0]))):
            fx.append(float(x[0]))
            fy.append(float(y[0]))
            ft.append(k)
    return np.asarray(fx), np.asarray(fy), ft


@lru_cache(maxsize=1)
def twin_world() -> TwinWorld:
    """Build (once per process) the real skeleton of the Providence twin.

    Returns
    -------
    TwinWorld

    Raises
    ------
    InternalError
        When the shipped seed tables are missing or inconsistent (a broken install).
    """
    proj = LocalProjection(*TWIN_CENTER)
    try:
        rows = _seed_places()
    except (OSError, KeyError, ValueError) as err:
        msg = f"the twin's seed tables in navchat/data/places are unreadable ({err}); reinstall"
        raise InternalError(msg) from None
    lat = np.array([float(r["lat"]) for r in rows])
    lon = np.array([float(r["lon"]) for r in rows])
    pop = np.array([int(r["population"]) for r in rows])
    x, y = proj.forward(lon, lat)
    is_town = _classify(rows, x, y, pop)
    alive = _dedupe(rows, np.hypot(x, y), is_town)
    ti = [i for i in range(len(rows)) if is_town[i] and alive[i]]
    owner = _owners(rows, ti, alive, is_town)
    # A village of a named town seeds a cell of that town: the town holds its villages.
    vi = [v for v, t in owner.items() if math.hypot(x[v] - x[t], y[v] - y[t]) > _SAME_POINT_M]
    seed_rows = ti + vi
    sx, sy = x[seed_rows], y[seed_rows]
    seed_town = list(range(len(ti))) + [ti.index(owner[v]) for v in vi]
    alive_i = [i for i in range(len(rows)) if alive[i]]
    sea = sea_polygon(proj, np.column_stack([x[alive_i], y[alive_i]]), _KEEP_LAND_M)
    where = [(float(lat[i]), float(lon[i]), int(pop[i])) for i in ti]
    towns = _towns([rows[i] for i in ti], where, sx, sy, seed_town, sea)
    # A hospital, college or station outside its town's cell seeds one: it is in its town.
    fx, fy, ft = _facility_seeds(proj, towns)
    if ft:
        sx, sy = np.concatenate([sx, fx]), np.concatenate([sy, fy])
        seed_town += ft
        towns = _towns([rows[i] for i in ti], where, sx, sy, seed_town, sea)
    parts: list[Part] = []
    for i in range(len(rows)):
        if is_town[i] or not alive[i]:
            continue
        # A village the table does not place belongs to the town whose cell holds it.
        town = (
            ti.index(owner[i])
            if i in owner
            else seed_town[int(np.argmin(np.hypot(sx - x[i], sy - y[i])))]
        )
        parts.append(
            Part(
                len(parts),
                rows[i]["name"],
                int(pop[i]),
                float(lat[i]),
                float(lon[i]),
                float(x[i]),
                float(y[i]),
                town,
                rows[i]["state"],
            )
        )
    extras = tuple(
        (r["name"], r["kind"], float(r["lat"]), float(r["lon"]))
        for r in _table("providence_extras.csv")
        if r["kind"] != "town"
    )
    return TwinWorld(proj, tuple(towns), tuple(parts), _protected_areas(proj), extras, sea)
