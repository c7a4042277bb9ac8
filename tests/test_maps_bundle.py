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
from navchat.maps.bundle import MANIFEST, load_bundle, save_bundle
from navchat.maps.hmap import HierarchicalMap
from navchat.maps.store import build_osm, builtin_path, cache_dir, known_maps, open_map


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
    (out / "text.json").unlink()
    with pytest.raises(MapError, match=r"text\.json is missing"):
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
