"""Every OSM extract builds; counts agree with an independent pyosmium count; H is right."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import osmium
import pytest
import shapely

from navchat.maps.build import build_map
from navchat.maps.hmap import HierarchicalMap, Level
from navchat.maps.osm import read_osm
from navchat.maps.store import BUILTIN_MAPS, builtin_path, open_map

# More extracts to check, from outside the repository (optional): a folder of .osm.pbf files.
EXTRA_OSM = (
    Path(os.environ.get("NAVCHAT_EXTRA_OSM", "")) if os.environ.get("NAVCHAT_EXTRA_OSM") else None
)
PLACES = {"neighbourhood", "suburb", "quarter"}

# Measured with pyosmium by someone else, when the extracts were collected:
# admin_level=8 relations and how many of them assemble into areas.
STATS_ADMIN8 = {
    "andorra_2020-05-01.osm.pbf": (14, 3),
    "boston_ma_usa_small.osm.pbf": (0, 0),
    "harrisburg_pa_usa.osm.pbf": (11, 8),
    "helsinki_centre.osm.pbf": (1, 0),
    "liechtenstein-2015-07-27.osm.pbf": (22, 11),
    "litchfield_hudson_nh_usa.osm.pbf": (2, 0),
    "melun_france_communes_fixture.osm.pbf": (7, 7),
    "monaco.osm.pbf": (5, 0),
    "porto_portugal.osm.pbf": (6, 0),
}


def _extracts() -> list[Path]:
    """The shipped extracts, plus any in $NAVCHAT_EXTRA_OSM."""
    paths = {p.name: p for name in BUILTIN_MAPS if (p := builtin_path(name)) is not None}
    if EXTRA_OSM is not None and EXTRA_OSM.is_dir():
        for p in sorted(EXTRA_OSM.glob("*.osm.pbf")):
            paths.setdefault(p.name, p)
    return [paths[k] for k in sorted(paths)]


class _Count(osmium.SimpleHandler):
    """An independent count of the CONTRIBUTING.md levels, straight from pyosmium."""

    def __init__(self) -> None:
        super().__init__()
        self.landmark = 0
        self.neighbourhood = 0
        self.admin8: list[int] = []
        self.admin8_members: dict[int, list[tuple[str, int, str]]] = {}
        self.assembled: set[int] = set()
        self.area_candidates: dict[int, str] = {}
        self.nodes_seen: set[int] = set()
        self.admin8_placeable: set[int] = set()
        self.ways_seen: set[int] = set()

    def _level(self, tags: osmium.osm.TagList) -> str | None:
        if tags.get("place") in PLACES:
            return "neighbourhood"
        if "name" in tags and tags.get("boundary") != "administrative":
            return "landmark"
        return None

    def node(self, n: osmium.osm.Node) -> None:
        self.nodes_seen.add(n.id)
        level = self._level(n.tags)
        if level is not None and n.location.valid():
            setattr(self, level, getattr(self, level) + 1)

    def way(self, w: osmium.osm.Way) -> None:
        if not any(nd.location.valid() for nd in w.nodes):
            return
        self.ways_seen.add(w.id)
        level = self._level(w.tags)
        if level is not None:
            setattr(self, level, getattr(self, level) + 1)

    def relation(self, r: osmium.osm.Relation) -> None:
        t = r.tags
        if t.get("boundary") == "administrative" and t.get("admin_level") == "8":
            self.admin8.append(r.id)
            self.admin8_members[r.id] = [(m.type, m.ref, m.role) for m in r.members]
            return
        level = self._level(t)
        if level == "neighbourhood" or (level == "landmark" and t.get("type") == "multipolygon"):
            self.area_candidates[r.id] = level

    def area(self, a: osmium.osm.Area) -> None:
        if not a.from_way():
            self.assembled.add(a.orig_id())


def _count(path: Path) -> _Count:
    c = _Count()
    c.apply_file(str(path), locations=True)
    # A boundary can be placed when it assembles, or its admin centre or a member way is present.
    c.admin8_placeable = {
        rid
        for rid, members in c.admin8_members.items()
        if rid in c.assembled
        or any(
            (t == "n" and role == "admin_centre" and ref in c.nodes_seen)
            or (t == "w" and ref in c.ways_seen)
            for t, ref, role in members
        )
    }
    for rid, level in c.area_candidates.items():
        if rid in c.assembled:
            setattr(c, level, getattr(c, level) + 1)
    return c


@pytest.mark.parametrize("path", _extracts(), ids=lambda p: p.name)
def test_every_extract_builds_with_independent_counts(path: Path) -> None:
    data = read_osm(path, progress=False)
    hmap = build_map(data.features, report=data.stats, warnings=data.warnings)
    info = hmap.info()
    c = _count(path)
    assert info["levels"]["landmark"]["count"] == c.landmark
    assert info["levels"]["neighbourhood"]["count"] == c.neighbourhood
    closed = len([r for r in c.admin8 if r in c.assembled])
    placeable = len([r for r in c.admin8 if r in c.assembled or r in c.admin8_placeable])
    assert info["levels"]["city"]["count"] == placeable
    assert info["levels"]["city"]["closed"] == closed
    assert info["levels"]["city"]["approximated"] == placeable - closed
    if path.name in STATS_ADMIN8:
        assert (len(c.admin8), closed) == STATS_ADMIN8[path.name]
    # G: a Delaunay graph has at most 3n - 6 edges and is connected.
    for name, lv in hmap.levels.items():
        n = len(lv)
        assert lv.edges.shape[0] <= max(3 * n - 6, n - 1, 0), name
        if n >= 2:
            import scipy.sparse as sp
            from scipy.sparse.csgraph import connected_components

            indptr, indices, w = lv.csr
            graph = sp.csr_matrix((w + 1.0, indices, indptr), shape=(n, n))
            assert connected_components(graph, directed=False)[0] == 1, name
        assert np.all(lv.edge_length_m >= 0)


def test_osm_xml_and_bz2_read_like_pbf(tmp_path: Path) -> None:
    src = builtin_path("melun")
    assert src is not None
    expected = {(f.level, f.osm_type, f.osm_id) for f in read_osm(src, progress=False).features}
    for suffix in (".osm", ".osm.bz2"):
        out = tmp_path / f"melun{suffix}"
        writer = osmium.SimpleWriter(str(out))
        for obj in osmium.FileProcessor(str(src)):
            writer.add(obj)
        writer.close()
        got = {(f.level, f.osm_type, f.osm_id) for f in read_osm(out, progress=False).features}
        assert got == expected, suffix


def _index(lv: Level, name: str) -> list[int]:
    return [i for i, n in enumerate(lv.names) if n == name]


def test_liechtenstein_landmarks_inside_vaduz_map_to_vaduz(liechtenstein: HierarchicalMap) -> None:
    lm, ct = liechtenstein.landmarks, liechtenstein.levels["city"]
    vaduz = _index(ct, "Vaduz")
    assert len(vaduz) == 1 and not ct.approximated[vaduz[0]]
    v = vaduz[0]
    for name in (
        "Schloss Vaduz",
        "Liechtensteinisches Landesmuseum Vaduz",
        "Kunstmuseum Liechtenstein",
    ):
        hits = _index(lm, name)
        assert hits, name
        assert all(lm.parents["city"][i] == v for i in hits), name
    # Every landmark whose point lies in Vaduz's boundary (checked here with shapely) maps to it.
    inside = shapely.contains_xy(ct.geometry[v], lm.lon, lm.lat)
    assert inside.sum() > 300
    assert np.all(lm.parents["city"][inside] == v)
    # A neighbouring municipality keeps its own: Schaan Zentrum is in Schaan, not Vaduz.
    schaan = _index(ct, "Schaan")[0]
    assert _index(lm, "Schaan Zentrum")
    assert all(lm.parents["city"][i] == schaan for i in _index(lm, "Schaan Zentrum"))


def test_harrisburg_neighbourhoods_map_to_their_borough() -> None:
    hmap = open_map("harrisburg", progress=False)
    nb, ct = hmap.levels["neighbourhood"], hmap.levels["city"]
    beo = _index(ct, "Bressler-Enhaut-Oberlin")[0]
    assert not ct.approximated[beo]
    for name in ("Enhaut", "Bressler"):
        (i,) = _index(nb, name)
        assert nb.parents["city"][i] == beo, name
    # Swatara and Oakleigh lie in townships that are not admin_level=8 in this extract.
    for name in ("Swatara", "Oakleigh"):
        (i,) = _index(nb, name)
        assert nb.parents["city"][i] == -1, name
    # H agrees with geometry for every neighbourhood.
    for i in range(len(nb)):
        inside = [
            j for j in range(len(ct)) if ct.geometry[j].covers(shapely.Point(nb.lon[i], nb.lat[i]))
        ]
        assert (nb.parents["city"][i] in inside) if inside else nb.parents["city"][i] == -1
    # Landmarks of a closed borough: the Steelton place node is in Steelton.
    steelton = _index(ct, "Steelton")[0]
    assert lm_parent(hmap, "Steelton", "city") == steelton


def lm_parent(hmap: HierarchicalMap, name: str, level: str) -> int:
    """The ``level`` parent of the landmark node called ``name``."""
    lm = hmap.landmarks
    (i,) = [j for j, n in enumerate(lm.names) if n == name and lm.osm_type[j] == 0]
    return int(lm.parents[level][i])


def test_boston_small_has_empty_city_level_and_a_warning() -> None:
    hmap = open_map("boston-small", progress=False)
    assert len(hmap.levels["city"]) == 0
    assert len(hmap.landmarks) > 100
    assert any("city level is empty" in w for w in hmap.warnings)
    assert hmap.info()["warnings"] == hmap.warnings
    assert np.all(hmap.landmarks.parents["city"] == -1)


def test_landmarks_never_admin_boundaries_and_levels_disjoint() -> None:
    hmap = open_map("monaco", progress=False)
    seen: set[tuple[int, int]] = set()
    for lv in hmap.levels.values():
        keys = set(zip(lv.osm_type.tolist(), lv.osm_id.tolist(), strict=True))
        assert not keys & seen
        seen |= keys
    assert all(t.get("boundary") != "administrative" for t in hmap.landmarks.tags)
    assert all(t.get("place") in PLACES for t in hmap.levels["neighbourhood"].tags)
    # Cities use the admin_centre member's position: Monaco's centre is the Monaco place node.
    ct = hmap.levels["city"]
    m = _index(ct, "Monaco")[0]
    lm = hmap.landmarks
    places = [i for i in _index(lm, "Monaco") if lm.osm_type[i] == 0 and "place" in lm.tags[i]]
    assert places
    assert any((ct.lat[m], ct.lon[m]) == (lm.lat[i], lm.lon[i]) for i in places)
