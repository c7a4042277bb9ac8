"""The real places the Providence twin is built on: towns, their parts, protected areas.

Reads the seed tables shipped in ``navchat/data/places/`` (GeoNames populated
places within 100 km of the start, two hand-placed extras, 20 protected
areas) and turns them into the twin's skeleton, in the twin's local metric
projection:

- towns (the future ``admin_level=8`` cities) and their Voronoi cells, each
  cut to :data:`TOWN_MAX_RADIUS_M` around its centre so that coastal towns do
  not run out to sea forever;
- parts: GeoNames places that are villages or neighbourhoods of a larger
  municipality (``Dorchester`` in Boston, ``Valley Falls`` in Cumberland),
  which become ``place=neighbourhood|suburb`` nodes of the town whose cell
  holds them;
- the protected areas with a rough polygon of their real area.

Everything here is deterministic and independent of the twin's radius, so
the 30 km twin is a window onto the same world as the 80 km one.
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
#: Pieces of a town cell cut off by the sea smaller than this are dropped.
_MIN_PIECE_M2 = 300_000.0
#: A small place this close to a much larger town centre is part of that town.
_PART_RADIUS_M = 1_500.0


def _names(text: str) -> frozenset[str]:
    return frozenset(text.split("|"))


# GeoNames places that are villages, CDPs or neighbourhoods inside a larger
# municipality (from public maps of the municipalities). Dense around Boston,
# where GeoNames lists neighbourhoods as populated places.
_PART_NAMES = _names(
    "Valley Falls|North Seekonk|Greenville|Cumberland Hill|Ocean Grove|Melville|Norton Center"
    "|Mansfield Center|Assonet|Raynham Center|Greene|Newport East|Head of Westport"
    "|East Douglas|Millis-Clicquot|Whitinsville|Killingly Center|Kingston|Middleborough Center"
    "|East Brooklyn|Moosup|Wauregan|Wakefield-Peacedale|Hope Valley|Narragansett Pier"
    "|Acushnet Center|North Grosvenor Dale|Bliss Corner|Plainfield Village|Carolina|Cordaville"
    "|Quinebaug|Readville|Mattapoisett Center|Fairmount|Hyde Park|West Roxbury|Milton Center"
    "|Milton Upper Mills|Milton Village|Marion Center|Ashaway|Clarendon Hills|Bradford"
    "|Oak Hill Park|Cochituate|Brook Farm|Bellevue|Mattapan|Newton Upper Falls"
    "|Newton Lower Falls|Newton Highlands|Newton Center|Newton Corner|Wareham Center|Weweantic"
    "|Roslindale|Ashmont|Jamaica Plain|Dorchester|Auburndale|Chestnut Hill|West Newton"
    "|Newtonville|Nonantum|Reservoir|Grove Hall|Beaconsfield|Back of the Hill|Baltic"
    "|Savin Hill|Aberdeen|Pawcatuck|Uphams Corner|Mission Hill|Brighton|Roxbury Crossing"
    "|North Plymouth|Coolidge Corner|Onset|Bemis|Watertown Square|White Island Shores"
    "|South Duxbury|Faneuil|Allston/Brighton|West Fens|Fenway/Kenmore|North Brighton|Allston"
    "|South Boston|Back Bay|Lower Allston|Cambridgeport|Boston Seaport"
    "|West Cambridge/Harvard Square|Kendall Square|Mid-Cambridge|East Cambridge|Beacon Hill"
    "|North End|Jeffries Point|East Boston|Orient Heights|Suffolk Downs Station"
    "|Marshfield Hills|Buzzards Bay|South Windham|Union Square|Spring Hill|Winter Hill"
    "|Ten Hills|East Somerville|West Somerville/Davis Square|Tufts University|Monument Beach"
    "|Pocasset|The Pinehills|Fiskdale|Old Mystic|Green Harbor-Cedar Crest"
    "|Ocean Bluff-Brant Rock|Willimantic|North Falmouth|West Falmouth|Woods Hole|Teaticket"
    "|East Falmouth|Storrs|West Concord|Mystic|South Lancaster|Sagamore|Uncasville"
    "|Oxoboxo River|Noank|Conning Towers-Nautilus Park|Poquonock Bridge|Groton Long Point"
    "|Long Hill|Gales Ferry|Coventry Lake|Stafford Springs|Forestdale|East Sandwich|Pinehurst"
    "|Central Waterford|Mashpee Neck|New Seabury|South Peabody|Cotuit|Marstons Mills"
    "|West Barnstable|Osterville|Centerville|Hyannis|Three Rivers|Bondsville|Beverly Cove"
    "|Lake Pocotopaug|Hazardville|Yarmouth Port|West Yarmouth|Southwood Acres|Sherwood Manor"
    "|East Pepperell|South Ashburnham|Framingham Center|Hamilton Worcester|Monson Center"
    "|Devens|Harrisville|Thompsonville|Highland|Sunderland"
)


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
    return rows


def _dedupe(rows: list[dict[str, str]], dist: np.ndarray, keep: list[bool]) -> list[bool]:
    """One place per name: the town nearest the start wins, parts never shadow a town.

    The paper's tasks name places without a state ("lincoln" is Lincoln, RI);
    duplicated names would make them ambiguous.
    """
    order = sorted(range(len(rows)), key=lambda i: (not keep[i], float(dist[i]), rows[i]["name"]))
    seen: set[str] = set()
    alive = [False] * len(rows)
    for i in order:
        low = rows[i]["name"].lower()
        if low not in seen:
            seen.add(low)
            alive[i] = True
    return alive


def _classify(
    rows: list[dict[str, str]], x: np.ndarray, y: np.ndarray, pop: np.ndarray
) -> list[bool]:
    """True where a place is a town, False where it is part of a larger one."""
    is_town = [True] * len(rows)
    order = sorted(range(len(rows)), key=lambda i: (-int(pop[i]), rows[i]["name"]))
    towns: list[int] = []
    for i in order:
        if rows[i]["name"] in _PART_NAMES:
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
    lat: float,
    lon: float,
    x: float,
    y: float,
    cell: shapely.Geometry,
    sea: shapely.Geometry,
) -> Town:
    """Town ``k``: its Voronoi cell within reach of its centre, less the sea."""
    reach = shapely.Point(x, y).buffer(TOWN_MAX_RADIUS_M, quad_segs=8)
    land = shapely.difference(shapely.intersection(cell, reach), sea)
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
        lat,
        lon,
        float(x),
        float(y),
        shapely.normalize(poly),
    )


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
    box = shapely.box(-400_000.0, -400_000.0, 400_000.0, 400_000.0)
    cells = voronoi_cells(x[ti], y[ti], box)
    alive_i = [i for i in range(len(rows)) if alive[i]]
    sea = sea_polygon(proj, np.column_stack([x[alive_i], y[alive_i]]), _KEEP_LAND_M)
    towns = [
        _town(k, rows[i], float(pop[i]), float(lat[i]), float(lon[i]), x[i], y[i], cell, sea)
        for k, (i, cell) in enumerate(zip(ti, cells, strict=True))
    ]
    tx = np.array([t.x for t in towns])
    ty = np.array([t.y for t in towns])
    parts: list[Part] = []
    for i in range(len(rows)):
        if is_town[i] or not alive[i]:
            continue
        # The nearest centre owns the Voronoi cell the part lies in.
        owner = int(np.argmin(np.hypot(tx - x[i], ty - y[i])))
        parts.append(
            Part(
                len(parts),
                rows[i]["name"],
                int(pop[i]),
                float(lat[i]),
                float(lon[i]),
                float(x[i]),
                float(y[i]),
                owner,
            )
        )
    extras = tuple(
        (r["name"], r["kind"], float(r["lat"]), float(r["lon"]))
        for r in _table("providence_extras.csv")
        if r["kind"] != "town"
    )
    return TwinWorld(proj, tuple(towns), tuple(parts), _protected_areas(proj), extras, sea)
