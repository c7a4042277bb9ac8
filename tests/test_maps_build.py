"""build_map on small hand-made feature sets: degenerate levels, clipping, H vs geometry."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from navchat.errors import MapError
from navchat.maps.build import build_map, delaunay_edges
from navchat.maps.hmap import MapFeature, haversine_m

C = (41.82616165, -71.40328014)


def _node(level: str, i: int, lat: float, lon: float, **tags: str) -> MapFeature:
    return MapFeature(level, "node", i, f"{level} {i}", tags, shapely.Point(lon, lat), lat, lon)


def _city(i: int, box: tuple[float, float, float, float], name: str) -> MapFeature:
    g = shapely.box(*box)
    return MapFeature("city", "relation", i, name, {}, g, g.centroid.y, g.centroid.x)


@pytest.mark.parametrize("n", [0, 1, 2, 3])
def test_tiny_levels_do_not_crash(n: int) -> None:
    feats = [_node("landmark", i, C[0] + 0.01 * i, C[1] + 0.013 * i * i) for i in range(n)]
    if n == 0:
        feats = [_node("neighbourhood", 99, *C, place="suburb")]
    hmap = build_map(feats)
    lm = hmap.landmarks
    assert len(lm) == n
    assert lm.edges.shape == ({0: 0, 1: 0, 2: 1, 3: 3}[n], 2)
    assert lm.nearest(*C)[0].size == min(n, 1)


def test_collinear_and_duplicate_points_form_a_connected_chain() -> None:
    lat = C[0] + np.array([0.0, 0.01, 0.02, 0.03, 0.01])  # the last repeats point 1
    lon = np.full(5, C[1])
    feats = [_node("landmark", i, la, lo) for i, (la, lo) in enumerate(zip(lat, lon, strict=True))]
    lm = build_map(feats).landmarks
    pairs = {tuple(e) for e in lm.edges.tolist()}
    assert pairs == {(0, 1), (1, 2), (2, 3), (1, 4)}
    (k,) = [i for i, e in enumerate(lm.edges.tolist()) if e == [1, 4]]
    assert lm.edge_length_m[k] == 0.0
    (k,) = [i for i, e in enumerate(lm.edges.tolist()) if e == [0, 1]]
    assert lm.edge_length_m[k] == pytest.approx(1111.95, rel=1e-3)


def test_delaunay_of_a_grid_with_duplicates() -> None:
    x, y = np.meshgrid(np.arange(10.0), np.arange(10.0))
    x, y = np.r_[x.ravel(), 3.0], np.r_[y.ravel(), 3.0]
    e = delaunay_edges(x * 100, y * 100)
    # 81 cells x (4 sides shared + 1 diagonal): 2*9*10 + 81 = 261 edges, plus the duplicate.
    assert e.shape == (262, 2)
    assert np.all(e[:, 0] < e[:, 1])


def test_hierarchy_follows_geometry_and_point_neighbourhoods_get_cells() -> None:
    west = _city(1, (C[1] - 0.1, C[0] - 0.05, C[1], C[0] + 0.05), "West")
    east = _city(2, (C[1], C[0] - 0.05, C[1] + 0.1, C[0] + 0.05), "East")
    nb_w = _node("neighbourhood", 10, C[0], C[1] - 0.005, place="neighbourhood")
    nb_e = _node("neighbourhood", 11, C[0], C[1] + 0.005, place="neighbourhood")
    rng = np.random.default_rng(1)
    lms = [
        _node("landmark", 100 + i, C[0] + dy, C[1] + dx, amenity="cafe")
        for i, (dx, dy) in enumerate(rng.uniform(-0.04, 0.04, size=(300, 2)))
    ]
    hmap = build_map([west, east, nb_w, nb_e, *lms], center=C)
    lm, nb, ct = hmap.landmarks, hmap.levels["neighbourhood"], hmap.levels["city"]
    assert ct.names == ["West", "East"]
    assert nb.parents["city"].tolist() == [0, 1]
    # Point neighbourhoods: a polygon around the point, inside its city, at most ~1.5 km out.
    for i in range(len(nb)):
        g = nb.geometry[i]
        assert g.geom_type in ("Polygon", "MultiPolygon") and g.contains(
            shapely.Point(nb.lon[i], nb.lat[i])
        )
        assert ct.geometry[nb.parents["city"][i]].buffer(1e-9).covers(g)
        assert nb.approximated[i]
    far = shapely.get_coordinates(nb.geometry[0])
    assert haversine_m(nb.lat[0], nb.lon[0], far[:, 1], far[:, 0]).max() < 1510
    # H is containment: check every landmark against the geometries directly.
    for level, lv in (("city", ct), ("neighbourhood", nb)):
        for i in range(len(lm)):
            p = shapely.Point(lm.lon[i], lm.lat[i])
            inside = [j for j in range(len(lv)) if lv.geometry[j].covers(p)]
            assert (lm.parents[level][i] in inside) if inside else lm.parents[level][i] == -1
    assert (lm.parents["neighbourhood"] >= 0).sum() > 5
    # A landmark in the west neighbourhood is also in the west city (H is consistent).
    in_w = lm.parents["neighbourhood"] == 0
    assert np.all(lm.parents["city"][in_w] == 0)


def test_radius_keeps_points_within_and_cities_meeting_the_disc() -> None:
    rng = np.random.default_rng(2)
    lms = [
        _node("landmark", i, C[0] + dy, C[1] + dx)
        for i, (dx, dy) in enumerate(rng.uniform(-0.3, 0.3, size=(500, 2)))
    ]
    # A city whose centre is outside 10 km but whose area reaches inside.
    big = _city(1, (C[1] + 0.05, C[0] - 0.2, C[1] + 0.5, C[0] + 0.2), "Big")
    far = _city(2, (C[1] - 0.9, C[0] - 0.9, C[1] - 0.8, C[0] - 0.8), "Far")
    hmap = build_map([*lms, big, far], center=C, radius_km=10)
    lm = hmap.landmarks
    d_all = haversine_m(C[0], C[1], np.array([f.lat for f in lms]), np.array([f.lon for f in lms]))
    assert len(lm) == int((d_all <= 10_000).sum())
    assert haversine_m(C[0], C[1], lm.lat, lm.lon).max() <= 10_000
    assert hmap.levels["city"].names == ["Big"]
    assert hmap.radius_km == 10 and hmap.center == C


@pytest.mark.parametrize("r", [0, -1.5, float("nan")])
def test_non_positive_radius_is_refused(r: float) -> None:
    with pytest.raises(MapError, match="radius"):
        build_map([_node("landmark", 1, *C)], radius_km=r)


def test_nothing_within_the_radius_is_an_error() -> None:
    with pytest.raises(MapError, match="nothing to build"):
        build_map([_node("landmark", 1, C[0] + 1.0, C[1])], center=C, radius_km=1)


def test_build_is_deterministic_and_independent_of_input_order() -> None:
    rng = np.random.default_rng(3)
    feats = [
        _node("landmark", i, C[0] + dy, C[1] + dx)
        for i, (dx, dy) in enumerate(rng.uniform(-0.1, 0.1, size=(200, 2)))
    ]
    a = build_map(feats, center=C).landmarks
    b = build_map(feats[::-1], center=C).landmarks
    assert np.array_equal(a.osm_id, b.osm_id) and np.array_equal(a.edges, b.edges)
    assert np.array_equal(a.edge_length_m, b.edge_length_m)
