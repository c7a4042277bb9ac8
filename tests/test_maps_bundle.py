"""Bundles round-trip exactly, refuse newer formats and damage; the store caches safely."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import shapely

from navchat.errors import MapError
from navchat.maps import FORMAT_VERSION
from navchat.maps.bundle import MANIFEST, _manifest_digest, load_bundle, save_bundle, sha256_file
from navchat.maps.hmap import HierarchicalMap, Level
from navchat.maps.indexes import csr_order, edge_boxes, name_index
from navchat.maps.store import build_osm, builtin_path, cache_dir, known_maps, open_map
from navchat.maps.tagstore import LazyTags


def _assert_same(a: HierarchicalMap, b: HierarchicalMap) -> None:
    assert a.info() == b.info()
    assert a.report == b.report and a.warnings == b.warnings
    for name, la in a.levels.items():
        lb = b.levels[name]
        for attr in ("osm_type", "osm_id", "lat", "lon", "approximated", "edges", "edge_length_m"):
            x, y = getattr(la, attr), getattr(lb, attr)
            assert x.dtype == y.dtype and np.array_equal(x, y), (name, attr)
        assert la.names == lb.names and la.tags == lb.tags
        assert la.parents.keys() == lb.parents.keys()
        for p in la.parents:
            assert np.array_equal(la.parents[p], lb.parents[p])
        assert len(la.geometry) == len(lb.geometry)
        assert all(shapely.equals_exact(la.geometry, lb.geometry, 0.0))


_FIELDS = ("name", "osm_type", "osm_id", "lat", "lon", "names", "tags", "geometry",
           "approximated", "edges", "edge_length_m", "parents")  # fmt: skip


@pytest.fixture(scope="module")
def harrisburg() -> HierarchicalMap:
    path = builtin_path("harrisburg")
    assert path is not None
    return build_osm(path, progress=False)


def test_round_trip_is_exact(harrisburg: HierarchicalMap, tmp_path: Path) -> None:
    out = save_bundle(harrisburg, tmp_path / "hb")
    loaded = load_bundle(out)
    _assert_same(harrisburg, loaded)
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["format_version"] == FORMAT_VERSION
    assert manifest["source"]["sha256"] == harrisburg.source["sha256"]
    assert manifest["counts"]["city"] == 11
    assert not list(out.glob("*.pkl")) and not list(tmp_path.glob(".hb*"))
    # Queries work on the loaded map like on the built one.
    lm = loaded.landmarks
    assert np.array_equal(
        lm.nearest(40.26, -76.88, k=5)[0], harrisburg.landmarks.nearest(40.26, -76.88, k=5)[0]
    )


def test_saving_again_replaces_the_bundle(harrisburg: HierarchicalMap, tmp_path: Path) -> None:
    out = save_bundle(harrisburg, tmp_path / "hb")
    save_bundle(harrisburg, out)
    _assert_same(harrisburg, load_bundle(out))
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    with pytest.raises(MapError, match="not a nav-chat map bundle"):
        save_bundle(harrisburg, tmp_path / "other")
    assert (tmp_path / "other" / "notes.txt").read_text() == "mine"


def test_indexes_are_stored_and_read_back(harrisburg: HierarchicalMap, tmp_path: Path) -> None:
    """The graph order, edge boxes and name index come from the bundle, equal to a rebuild."""
    out = save_bundle(harrisburg, tmp_path / "hb")
    loaded = load_bundle(out)
    fresh = {n: np.load(p) for n, p in ((p.name, p) for p in out.glob("index.*.npy"))}
    assert {"index.landmark.csr_order.npy", "index.city.name_rows.npy"} <= set(fresh)
    for name, lv in loaded.levels.items():
        assert "maps.csr_order" in lv.derived and "maps.name_index" in lv.derived
        built = harrisburg.levels[name]
        rebuilt = Level(**{f: getattr(built, f) for f in _FIELDS})  # nothing derived yet
        for got, want in zip(csr_order(lv), csr_order(rebuilt), strict=True):
            assert got.dtype == want.dtype and np.array_equal(got, want)
        assert np.array_equal(edge_boxes(lv), edge_boxes(rebuilt))
        a, b = name_index(lv), name_index(rebuilt)
        assert a.keys == b.keys and np.array_equal(a.rows, b.rows)
        assert np.array_equal(a.indptr, b.indptr)
    # An entry order naming an entry the graph does not have is refused.
    order = out / "index.landmark.csr_order.npy"
    bad = np.load(order)
    bad[0] = len(bad)
    np.save(order, bad)
    manifest = json.loads((out / MANIFEST).read_text())
    manifest["files"][order.name] = {"sha256": sha256_file(order), "bytes": order.stat().st_size}
    manifest["manifest_sha256"] = _manifest_digest(manifest)
    (out / MANIFEST).write_text(json.dumps(manifest))
    with pytest.raises(MapError, match="landmark indexes do not fit"):
        load_bundle(out)


def test_tags_are_read_one_location_at_a_time(harrisburg: HierarchicalMap, tmp_path: Path) -> None:
    loaded = load_bundle(save_bundle(harrisburg, tmp_path / "hb")).landmarks
    want = harrisburg.landmarks.tags
    assert isinstance(loaded.tags, LazyTags) and len(loaded.tags) == len(want)
    assert loaded.tags[5] == want[5] and loaded.tags[-1] == want[-1]
    assert loaded.tags[2:4] == want[2:4] and loaded.feature(7).tags == want[7]
    assert list(loaded.tags) == list(want)
    with pytest.raises(IndexError):
        loaded.tags[len(want)]


def test_newer_format_version_is_refused(harrisburg: HierarchicalMap, tmp_path: Path) -> None:
    out = save_bundle(harrisburg, tmp_path / "hb")
    manifest = json.loads((out / MANIFEST).read_text())
    manifest["format_version"] = FORMAT_VERSION + 1
    (out / MANIFEST).write_text(json.dumps(manifest))
    with pytest.raises(MapError, match="newer than this nav-chat supports") as err:
        load_bundle(out)
    assert "\n" not in err.value.message


def test_damaged_bundle_is_refused(harrisburg: HierarchicalMap, tmp_path: Path) -> None:
    out = save_bundle(harrisburg, tmp_path / "hb")
    lat = out / "lat.npy"
    data = bytearray(lat.read_bytes())
    data[-1] ^= 0xFF
    lat.write_bytes(bytes(data))
    with pytest.raises(MapError, match=r"checksum mismatch in lat\.npy"):
        load_bundle(out)
    (out / "tags.json").unlink()
    with pytest.raises(MapError, match=r"tags\.json is missing"):
        load_bundle(out)
    (out / MANIFEST).write_text("{not json")
    with pytest.raises(MapError, match="unreadable manifest"):
        load_bundle(out)


def test_open_map_caches_builds_in_the_cache_dir(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("NAVCHAT_CACHE_DIR", str(tmp_path / "cache"))
    assert cache_dir() == tmp_path / "cache"
    a = open_map("melun", progress=False)
    bundles = list((tmp_path / "cache" / "maps").iterdir())
    assert len(bundles) == 1 and (bundles[0] / MANIFEST).is_file()
    b = open_map("melun_france_communes_fixture", progress=False)  # the file stem works too
    _assert_same(a, b)
    # A bundle directory opens directly; a copied OSM file hits the same cache entry.
    _assert_same(a, open_map(bundles[0]))
    src = builtin_path("melun")
    assert src is not None
    copy = tmp_path / "m.osm.pbf"
    shutil.copy(src, copy)
    c = open_map(copy, progress=False)
    assert c.info()["levels"] == a.info()["levels"]
    assert len(list((tmp_path / "cache" / "maps").iterdir())) == 2  # keyed by name + sha256
    # A damaged cache entry is rebuilt, not fatal.
    (bundles[0] / "lat.npy").write_bytes(b"junk")
    _assert_same(a, open_map("melun", progress=False))


def test_unknown_names_list_the_known_ones() -> None:
    with pytest.raises(MapError) as err:
        open_map("atlantis")
    assert "porto" in err.value.message and "providence-80km" in err.value.message
    assert {"porto", "liechtenstein", "harrisburg", "andorra", "monaco"} <= set(known_maps())
    for name in ("porto", "porto_portugal", "liechtenstein-2015-07-27", "andorra_2020-05-01"):
        path = builtin_path(name)
        assert path is not None and path.is_file()
