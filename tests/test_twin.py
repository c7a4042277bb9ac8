"""The Providence twin: determinism, a real readable .osm.pbf, the paper's places and counts."""

from __future__ import annotations

import ast
import csv
import hashlib
from collections import Counter
from pathlib import Path

import osmium
import pytest

from navchat.errors import BadInputError
from navchat.maps.hmap import haversine_m
from navchat.maps.twin.generate import TWIN_CENTER, TWIN_RADII, plan_twin, write_twin_pbf

# The paper's benchmark tasks, as shipped with the package.
PVD = Path(__file__).resolve().parents[1] / "navchat" / "planner" / "data" / "pvd.csv"
# The paper's counts (section IV) and the allowed relative error.
PAPER = {
    80.0: {"landmark": 250_502, "neighbourhood": 408, "city": 274},
    30.0: {"landmark": 44_615, "neighbourhood": 151, "city": 56},
}
# The 19 pvd.csv places with the dataset's distance of the goals (None: not a goal).
PVD_GOALS = {
    "east providence": 4.38, "lincoln": 10.82, "warren": 16.0, "north smithfield": 20.42,
    "wrentham": 25.33, "tiverton": 30.76, "hopedale": 35.49, "danielson": 40.15,
    "canton": 45.04, "millbury": 50.08, "ninigret park": 55.12, "sprague": 60.03,
    "union": 65.48, "lexington": 70.27, "bedford": 75.22, "tolland": 80.06,
    "cumberland": None, "pawtucket": None, "north providence": None,
}  # fmt: skip


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def small_twin(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_twin_pbf(
        tmp_path_factory.mktemp("twin") / "t.osm.pbf", radius_km=12, progress=False
    )


@pytest.fixture(scope="module")
def plan80():  # type: ignore[no-untyped-def]
    return plan_twin(80.0)


def test_same_seed_same_bytes(small_twin: Path, tmp_path: Path) -> None:
    again = write_twin_pbf(tmp_path / "again.osm.pbf", radius_km=12, progress=False)
    other = write_twin_pbf(tmp_path / "other.osm.pbf", radius_km=12, seed=1, progress=False)
    assert _sha(again) == _sha(small_twin)
    assert _sha(other) != _sha(small_twin)


def test_plain_pyosmium_reads_it_and_assembles_every_city(small_twin: Path) -> None:
    kinds: Counter[str] = Counter()
    centres: set[int] = set()
    for obj in osmium.FileProcessor(str(small_twin)):
        if obj.is_relation() and obj.tags.get("admin_level") == "8":
            kinds["city"] += 1
            roles = Counter(m.role for m in obj.members)
            assert roles["outer"] >= 1 and roles["admin_centre"] == 1
            centres.update(m.ref for m in obj.members if m.role == "admin_centre")
        elif obj.is_node() and obj.id in centres:
            raise AssertionError("admin centre written after its relation")
        if obj.is_node() and "name" in obj.tags:
            kinds["named node"] += 1
    areas = Counter()
    for obj in osmium.FileProcessor(str(small_twin)).with_areas():
        if obj.is_area() and obj.tags.get("admin_level") == "8":
            areas[obj.tags["name"]] += 1
    assert kinds["city"] >= 10 and len(areas) == kinds["city"]
    assert {"Providence", "Pawtucket", "East Providence", "Cranston"} <= set(areas)
    assert kinds["named node"] > 5_000


def test_bad_input_is_a_typed_error(tmp_path: Path) -> None:
    with pytest.raises(BadInputError, match="radius"):
        write_twin_pbf(tmp_path / "x.osm.pbf", radius_km=0)
    with pytest.raises(BadInputError, match=r"\.osm\.pbf"):
        write_twin_pbf(tmp_path / "x.pbf", radius_km=5)
    assert not list(tmp_path.iterdir())


def test_pvd_names_exist_at_the_dataset_distances(plan80) -> None:  # type: ignore[no-untyped-def]
    # Namesakes in two states (Lincoln, Warren) are both on the map; the task's
    # place is the nearest, which the planner reaches first.
    where: dict[str, list[tuple[float, float]]] = {}
    for name, lat, lon in plan80.cities:
        where.setdefault(name.lower(), []).append((lat, lon))
    for lon, lat, t in plan80.nodes:
        if t and t.get("place") in ("neighbourhood", "suburb") and t["name"].lower() not in where:
            where.setdefault(t["name"].lower(), []).append((lat, lon))  # Danielson, in Killingly
    for refs, tags in plan80.ways:
        if tags and tags.get("name") == "Ninigret Park":
            lons = [plan80.nodes[r][0] for r in refs[:-1]]
            lats = [plan80.nodes[r][1] for r in refs[:-1]]
            where["ninigret park"] = [(sum(lats) / len(lats), sum(lons) / len(lons))]
    for name, dist_km in PVD_GOALS.items():
        assert where.get(name), name
        if dist_km is not None:
            got = min(float(haversine_m(*TWIN_CENTER, *w)) for w in where[name]) / 1000
            assert abs(got - dist_km) < 4.0, (name, got, dist_km)


def test_the_table_above_is_pvd_csv() -> None:
    names: dict[str, float | None] = {}
    with PVD.open() as f:
        for row in csv.DictReader(f):
            for col, cell in row.items():
                if col == "Distance":
                    continue
                _, props = ast.literal_eval(cell)
                for key, place in props.items():
                    names.setdefault(place, float(row["Distance"]) if key == "a" else None)
    assert names.keys() == PVD_GOALS.keys()
    for k, v in names.items():
        assert v == pytest.approx(PVD_GOALS[k], abs=0.01) if v else PVD_GOALS[k] is None


def test_boston_state_forests_and_varied_realistic_landmarks(plan80) -> None:  # type: ignore[no-untyped-def]
    assert "Boston" in {c[0] for c in plan80.cities}
    named_ways = [t for _, t in plan80.ways if t and "name" in t]
    forests = {t["name"] for t in named_ways if t["name"].endswith("State Forest")}
    assert len(forests) >= 10
    assert all(t["boundary"] == "protected_area" for t in named_ways if t["name"] in forests)
    nodes = [t for _, _, t in plan80.nodes if t and "name" in t]
    names = Counter(t["name"] for t in nodes)
    assert not any(n.lower().startswith("landmark") for n in names)
    assert len(names) > 30_000  # varied, yet chains repeat as in real data
    assert names["Dunkin'"] > 500
    kinds = Counter(next((f"{k}={t[k]}" for k in ("amenity", "shop", "leisure", "tourism",
                         "historic", "natural", "place", "highway", "office") if k in t), "other")
                    for t in nodes)  # fmt: skip
    assert len(kinds) >= 50
    assert max(kinds.values()) < 0.15 * len(nodes)
    share = len(named_ways) / (len(named_ways) + len(nodes))
    assert 0.04 < share < 0.12


def _check_counts(info: dict, radius: float) -> None:  # type: ignore[type-arg]
    for level, want in PAPER[radius].items():
        got = info["levels"][level]["count"]
        assert abs(got - want) <= 0.05 * want, (level, got, want)
    assert info["levels"]["city"]["approximated"] == 0


def test_30km_twin_through_the_real_map_pipeline() -> None:
    from navchat.maps.store import open_map

    hmap = open_map("providence-30km", progress=False)
    _check_counts(hmap.info(), TWIN_RADII["providence-30km"])
    cities = {n.lower() for n in hmap.level("city").names}
    near = {n for n, d in PVD_GOALS.items() if d is None or d < 27}
    assert near <= cities


@pytest.mark.slow
def test_80km_twin_through_the_real_map_pipeline() -> None:
    from navchat.maps.store import open_map

    hmap = open_map("providence-80km", progress=False)
    _check_counts(hmap.info(), TWIN_RADII["providence-80km"])
    cities = {n.lower() for n in hmap.level("city").names}
    assert {n for n in PVD_GOALS if n not in ("ninigret park", "danielson")} | {"boston"} <= cities
    assert "Ninigret Park" in hmap.landmarks.names
    # Danielson is a borough of Killingly, CT: a neighbourhood of the town.
    assert "Danielson" in hmap.level("neighbourhood").names and "killingly" in cities


def test_towns_stop_at_the_coast() -> None:
    import numpy as np
    import shapely

    from navchat.maps.twin.places import twin_world

    world = twin_world()
    cells = shapely.union_all([t.cell for t in world.towns])
    # Narragansett Bay off Warwick Neck, Buzzards Bay, Boston Harbor: sea; Aquidneck Island: land.
    sea = [(41.66, -71.36), (41.58, -70.80), (42.33, -70.97)]
    land = [(41.55, -71.28), (41.82, -71.41), (42.36, -71.06)]
    for (lat, lon), want in [(p, False) for p in sea] + [(p, True) for p in land]:
        x, y = world.proj.forward(np.array([lon]), np.array([lat]))
        assert bool(shapely.contains_xy(cells, x[0], y[0])) is want, (lat, lon)


def test_same_bytes_across_processes(tmp_path: Path) -> None:
    """String hashing is salted per process; the file must not depend on it."""
    import os
    import subprocess
    import sys

    code = (
        "import sys; from pathlib import Path; "
        "from navchat.maps.twin.generate import write_twin_pbf; "
        "write_twin_pbf(Path(sys.argv[1]), radius_km=6, progress=False)"
    )
    shas = set()
    for salt in ("1", "2"):
        out = tmp_path / f"p{salt}.osm.pbf"
        env = dict(os.environ, PYTHONHASHSEED=salt)
        subprocess.run([sys.executable, "-c", code, str(out)], check=True, env=env)
        shas.add(_sha(out))
    assert len(shas) == 1
