"""The Providence twin: the paper's 30 km and 80 km environments as a real ``.osm.pbf``.

No machine here can download OpenStreetMap, so the paper's environment
(Berg et al., section IV: 80 km around Providence) is rebuilt from real seed
data (docs/contract.md, section 2):

- cities: the real towns (:mod:`navchat.maps.twin.places`) as closed
  ``boundary=administrative, admin_level=8`` relations over their Voronoi
  cells cut at the coast (:mod:`navchat.maps.twin.coast`), each with an
  ``admin_centre`` place node at the real town centre; every town whose cell
  meets the disc is kept, as the paper kept towns whose centre lies past the
  radius;
- neighbourhoods: real villages inside larger towns, plus generated ones
  where the paper's counts need them (the paper's Rhode Island is densely
  mapped, hence :data:`_RI_NEIGHBOURHOOD_WEIGHT`);
- landmarks: the 20 real protected areas, Ninigret Park, the region's real
  hospitals, colleges, airports and railway stations
  (:mod:`navchat.maps.twin.facilities`), and synthetic
  named nodes (92%), streets, streams, areas and multipolygons (8%) with
  names and tags from :mod:`navchat.maps.twin.names`. A town gets
  ``scale * land_km2**0.7 * (population/100)**0.3`` of them (times
  :data:`_MA_LANDMARK_WEIGHT` in Massachusetts), clustered around its centre
  and its neighbourhoods: the paper's counts imply about 16 named objects per
  km² of land both inside 30 km and in the 30-80 km ring, which holds Boston.

Same ``seed``, same bytes: every random draw comes from a generator seeded by
``(seed, town name)``, element ids are assigned in a fixed order, and the
file header carries no timestamp.
"""

from __future__ import annotations

import math
import os
import random
import sys
import zlib
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from navchat.errors import BadInputError, MapError
from navchat.maps.twin import TWIN_VERSION
from navchat.maps.twin.builder import ElementBuilder, TwinPlan
from navchat.maps.twin.categories import CATEGORIES, Category
from navchat.maps.twin.facilities import write_facilities
from navchat.maps.twin.names import Place, neighbourhood_name, street_name
from navchat.maps.twin.places import TWIN_CENTER, Town, TwinWorld, twin_world
from navchat.maps.twin.shapes import points_in, random_blob, random_line, random_rect

__all__ = ["TWIN_CENTER", "TWIN_RADII", "TWIN_VERSION", "TwinPlan", "plan_twin", "write_twin_pbf"]

#: The built-in twins and their radii in km.
TWIN_RADII: dict[str, float] = {"providence-30km": 30.0, "providence-80km": 80.0}

# Calibrated so that maps built from the twin match the paper's counts
# (80 km: 250,502 landmarks, 408 neighbourhoods; 30 km: 44,615 / 151).
_LANDMARKS_SCALE = 7.81
_LANDMARKS_POPULATION_EXPONENT = 0.3
_MA_LANDMARK_WEIGHT = 2.20
_NEIGHBOURHOODS_PER_RESIDENT = 3.75e-5
_RI_NEIGHBOURHOOD_WEIGHT = 4.05
_MAX_RADIUS_KM = 150.0

_PROTECTED_TAGS = {
    "state forest": ("6", "State Forest"),
    "state park": ("5", "State Park"),
    "management area": ("6", "Wildlife Management Area"),
    "reservation": ("5", "State Reservation"),
}
_OPERATORS = {
    "RI": "Rhode Island Department of Environmental Management",
    "MA": "Massachusetts Department of Conservation and Recreation",
    "CT": "Connecticut Department of Energy and Environmental Protection",
}


def _rng(seed: int, key: str) -> tuple[random.Random, np.random.Generator]:
    text = f"navchat-twin:{seed}:{key}"
    return random.Random(text), np.random.default_rng([seed, zlib.crc32(text.encode())])


def _stochastic_round(value: float, rng: random.Random) -> int:
    base = math.floor(value)
    return base + (1 if rng.random() < value - base else 0)


def _neighbourhoods(world: TwinWorld, seed: int) -> dict[int, list[tuple[str, float, float, int]]]:
    """Real parts and generated neighbourhoods of every town (independent of the radius)."""
    used = {t.name.lower() for t in world.towns} | {p.name.lower() for p in world.parts}
    out: dict[int, list[tuple[str, float, float, int]]] = {t.key: [] for t in world.towns}
    for p in world.parts:
        out[p.town].append((p.name, p.x, p.y, p.population))
    for t in world.towns:
        rng, nrng = _rng(seed, f"quarters:{t.name}")
        weight = _RI_NEIGHBOURHOOD_WEIGHT if t.state == "RI" else 1.0
        want = _stochastic_round(_NEIGHBOURHOODS_PER_RESIDENT * weight * t.population, rng)
        extra = max(0, want - len(out[t.key]))
        spread = max(600.0, math.sqrt(t.cell.area) / 3)
        pts = points_in(t.cell, nrng, extra, np.array([[t.x, t.y, spread]]))
        for x, y in pts:
            for _ in range(20):
                name = neighbourhood_name(rng, t.name)
                if name.lower() not in used:
                    used.add(name.lower())
                    out[t.key].append((name, float(x), float(y), 0))
                    break
    return out


def _town_landmarks(
    b: ElementBuilder, t: Town, quarters: list[tuple[str, float, float, int]], r_m: float
) -> int:
    rng, nrng = _rng(b.plan.seed, f"landmarks:{t.name}")
    # Landmarks grow with the town's land area and, more slowly, its population
    # (mapped detail follows people, but rural towns are mapped too).
    area_km2 = t.cell.area / 1e6
    beta = _LANDMARKS_POPULATION_EXPONENT
    # Massachusetts is mapped in more detail (statewide MassGIS imports).
    weight = _MA_LANDMARK_WEIGHT if t.state == "MA" else 1.0
    value = weight * _LANDMARKS_SCALE * area_km2 ** (1 - beta) * (t.population / 100.0) ** beta
    n = _stochastic_round(value, rng)
    place = Place(t.name, t.state, t.population, quarters=[q[0] for q in quarters])
    place.streets = [street_name(rng, t.population) for _ in range(max(8, n // 6))]
    core = max(500.0, 350.0 * (t.population / 10_000) ** 0.45)
    centres = [[t.x, t.y, core]] * max(1, len(quarters)) + [[q[1], q[2], 450.0] for q in quarters]
    pts = points_in(t.cell, nrng, n, np.array(centres))
    cats: list[Category] = rng.choices(
        CATEGORIES, weights=[c.weight for c in CATEGORIES], k=len(pts)
    )
    kept = 0
    for (x, y), cat in zip(pts, cats, strict=True):
        tags = cat.make(rng, place)
        if math.hypot(x, y) > r_m:
            continue  # outside the disc: drawn anyway, so other radii see the same world
        kept += 1
        if cat.shape == "node":
            b.node(x, y, tags)
        elif cat.shape == "line":
            b.way(random_line(nrng, x, y, cat.size), tags, closed=False)
        elif cat.shape == "area":
            ring = (
                random_rect(nrng, x, y, cat.size)
                if cat.size < 130
                else random_blob(nrng, x, y, cat.size / 2)
            )
            b.way(ring, tags, closed=True)
        else:
            outer = b.way(random_blob(nrng, x, y, cat.size / 2, 14), None, closed=True)
            members = [("w", outer, "outer")]
            if rng.random() < 0.4:
                members.append(
                    (
                        "w",
                        b.way(random_blob(nrng, x, y, cat.size / 10, 6), None, closed=True),
                        "inner",
                    )
                )
            b.plan.relations.append((members, tags))
    return kept


def plan_twin(radius_km: float, *, seed: int = 0, progress: bool = False) -> TwinPlan:
    """Generate the twin's elements for a radius around :data:`TWIN_CENTER`.

    Parameters
    ----------
    radius_km : float
        Radius of the map in km (0 < radius_km <= 150).
    seed : int
        Random seed of the synthetic parts.
    progress : bool
        Show a progress bar on stderr (only when it is a terminal).

    Returns
    -------
    TwinPlan

    Raises
    ------
    BadInputError
        When the radius is not a positive number of at most 150 km.
    """
    if not (isinstance(radius_km, int | float) and 0 < radius_km <= _MAX_RADIUS_KM):
        msg = f"twin radius must be between 0 and {_MAX_RADIUS_KM:g} km, got {radius_km!r}"
        raise BadInputError(msg)
    world = twin_world()
    plan = TwinPlan(float(radius_km), int(seed))
    b = ElementBuilder(plan, world)
    r_m = radius_km * 1000.0
    disc = shapely.Point(0.0, 0.0).buffer(r_m, quad_segs=64)
    towns = [t for t in world.towns if t.cell.intersects(disc)]
    quarters = _neighbourhoods(world, seed)
    for t in towns:
        place = "city" if t.population >= 25_000 else "town" if t.population >= 2_500 else "village"
        centre = b.node(
            t.x,
            t.y,
            {"name": t.name, "place": place, "population": str(t.population)}
            | {"is_in:state": t.state},
        )
        members: list[tuple[str, int, str]] = []
        for poly in shapely.get_parts(t.cell):
            ring = np.asarray(poly.exterior.coords)[:-1]
            members.append(("w", b.way(ring, None, closed=True), "outer"))
            for hole in poly.interiors:
                members.append(
                    ("w", b.way(np.asarray(hole.coords)[:-1], None, closed=True), "inner")
                )
        tags = {
            "type": "boundary",
            "boundary": "administrative",
            "admin_level": "8",
            "name": t.name,
            "border_type": "city" if place == "city" else "town",
            "is_in:state": t.state,
            "addr:state": t.state,
            # As OSM boundaries often carry it: which of two namesakes is the larger.
            "population": str(t.population),
        }
        plan.relations.append(([*members, ("n", centre, "admin_centre")], tags))
        plan.cities.append((t.name, t.lat, t.lon))
    plan.counts["city"] = len(towns)
    plan.counts["landmark"] = len(towns)  # the admin centres are named place nodes
    for t in world.towns:
        for name, x, y, pop in quarters[t.key]:
            if math.hypot(x, y) <= r_m:
                kind = "suburb" if pop >= 20_000 else "neighbourhood"
                tags = {"name": name, "place": kind, "is_in:state": t.state}
                b.node(x, y, tags | ({"population": str(pop)} if pop else {}))
                plan.counts["neighbourhood"] += 1
    plan.counts["landmark"] += _real_landmarks(b, world, r_m)
    plan.counts["landmark"] += write_facilities(b, r_m)
    with _progress(progress, len(towns)) as (bar, task):
        for t in towns:
            plan.counts["landmark"] += _town_landmarks(b, t, quarters[t.key], r_m)
            bar.advance(task)
    _water(b, world, disc)  # last, so every element before it keeps its id
    return plan


# Narragansett and Mount Hope Bays, with the Providence and Sakonnet Rivers (lon, lat box).
_BAY_BOX = (-71.48, 41.45, -71.15, 41.83)


def _water(b: ElementBuilder, world: TwinWorld, disc: Any) -> None:
    """The sea as unnamed water multipolygons: the bays ``natural=bay``, the rest the sea.

    Unnamed, so they are no landmark: the levels (and every plan) are what
    they were; the map reader keeps them as water for pictures.
    """
    if world.sea is None:
        return
    sea = shapely.intersection(world.sea, disc)
    lon, lat = _BAY_BOX[0::2], _BAY_BOX[1::2]
    x, y = world.proj.forward(np.asarray(lon), np.asarray(lat))
    bay_box = shapely.box(float(x[0]), float(y[0]), float(x[1]), float(y[1]))
    pieces = (
        (shapely.intersection(sea, bay_box), {"natural": "bay"}),
        (shapely.difference(sea, bay_box), {"natural": "water", "water": "sea"}),
    )
    for geom, tags in pieces:
        members: list[tuple[str, int, str]] = []
        for poly in shapely.get_parts(geom):
            if poly.geom_type != "Polygon" or poly.is_empty:
                continue
            members.append(("w", b.way(np.asarray(poly.exterior.coords)[:-1], None, True), "outer"))
            for hole in poly.interiors:
                members.append(("w", b.way(np.asarray(hole.coords)[:-1], None, True), "inner"))
        if members:
            b.plan.relations.append((members, {"type": "multipolygon", **tags}))


def _real_landmarks(b: ElementBuilder, world: TwinWorld, r_m: float) -> int:
    n = 0
    for a in world.protected:
        if math.hypot(a.x, a.y) > r_m:
            continue
        _, nrng = _rng(b.plan.seed, f"protected:{a.name}")
        pclass, title = _PROTECTED_TAGS[a.kind]
        state = min(world.towns, key=lambda t: math.hypot(t.x - a.x, t.y - a.y)).state
        tags = {
            "boundary": "protected_area",
            "leisure": "nature_reserve",
            "protect_class": pclass,
            "protection_title": title,
            "ownership": "state",
            "operator": _OPERATORS.get(state, _OPERATORS["MA"]),
            "name": a.name,
        }
        if a.kind == "state forest":
            tags["landuse"] = "forest"
        b.way(
            random_blob(nrng, a.x, a.y, math.sqrt(a.area_km2 * 1e6 / math.pi), 16),
            tags,
            closed=True,
        )
        n += 1
    for name, kind, lat, lon in world.extras:
        x, y = world.proj.forward(np.array([lon]), np.array([lat]))
        if math.hypot(x[0], y[0]) > r_m:
            continue
        _, nrng = _rng(b.plan.seed, f"extra:{name}")
        ring = random_blob(nrng, float(x[0]), float(y[0]), 470.0, 12)
        ring -= ring.mean(axis=0) - np.array([x[0], y[0]])  # centroid on the real point
        b.way(ring, {"leisure": kind, "name": name}, closed=True)
        n += 1
    return n


class _progress:  # noqa: N801 (a context manager used like a function)
    def __init__(self, enabled: bool, total: int) -> None:
        from rich.console import Console
        from rich.progress import Progress

        self.bar = Progress(
            console=Console(stderr=True),
            disable=not (enabled and sys.stderr.isatty()),
            transient=True,
        )
        self.total = total

    def __enter__(self) -> tuple[Any, Any]:
        self.bar.start()
        return self.bar, self.bar.add_task("generating the Providence twin", total=self.total)

    def __exit__(self, *exc: object) -> None:
        self.bar.stop()


def write_twin_pbf(path: Path, *, radius_km: float, seed: int = 0, progress: bool = True) -> Path:
    """Generate the twin and write it as an ``.osm.pbf`` file.

    Parameters
    ----------
    path : Path
        Where to write (``.osm.pbf``); replaced atomically if it exists.
    radius_km : float
        Radius around :data:`TWIN_CENTER` in km (see :data:`TWIN_RADII`).
    seed : int
        Random seed; the same seed gives the same bytes.
    progress : bool
        Show a progress bar on stderr (only when it is a terminal).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    BadInputError
        When the radius is out of range or the path does not end in ``.osm.pbf``.
    MapError
        When the file cannot be written.
    """
    import osmium
    from osmium.osm.mutable import Node, Relation, Way

    path = Path(path)
    if not path.name.endswith(".osm.pbf"):
        msg = f"twin output must be an .osm.pbf file, got {path.name}"
        raise BadInputError(msg)
    plan = plan_twin(radius_km, seed=seed, progress=progress)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp.osm.pbf")
    header = osmium.io.Header()
    header.set("generator", "nav-chat providence twin")
    lons = [n[0] for n in plan.nodes]
    lats = [n[1] for n in plan.nodes]
    header.add_box(
        osmium.osm.Box(
            osmium.osm.Location(min(lons), min(lats)), osmium.osm.Location(max(lons), max(lats))
        )
    )
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with osmium.SimpleWriter(str(tmp), header=header, overwrite=True) as w:
            for i, (lon, lat, tags) in enumerate(plan.nodes, start=1):
                w.add_node(Node(id=i, location=(lon, lat), tags=tags or {}))
            for i, (refs, tags) in enumerate(plan.ways, start=1):
                w.add_way(Way(id=i, nodes=[r + 1 for r in refs], tags=tags or {}))
            for i, (members, tags) in enumerate(plan.relations, start=1):
                w.add_relation(
                    Relation(id=i, members=[(t, m + 1, r) for t, m, r in members], tags=tags)
                )
        os.replace(tmp, path)
    except (OSError, RuntimeError) as err:
        tmp.unlink(missing_ok=True)
        msg = f"cannot write the twin to {path}: {err}"
        raise MapError(msg) from None
    return path
