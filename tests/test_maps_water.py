"""Water areas: read from the OSM file's own tags, kept in the bundle, written by the twin."""

from pathlib import Path

import shapely

from navchat.maps.bundle import load_bundle, save_bundle
from navchat.maps.store import build_osm
from navchat.maps.twin.generate import write_twin_pbf

BAY_HEAD = (-71.37, 41.76)  # (lon, lat): the head of Narragansett Bay, off East Providence


def test_twin_writes_its_bay_and_the_map_keeps_it_as_water(tmp_path: Path) -> None:
    pbf = write_twin_pbf(tmp_path / "t.osm.pbf", radius_km=12, progress=False)
    hmap = build_osm(pbf, progress=False)
    assert hmap.water, "the twin's sea and bay should be read as water"
    water = shapely.union_all(list(hmap.water))
    assert water.contains(shapely.Point(*BAY_HEAD))
    # The sea and the bay stop short of downtown Providence, Pawtucket and Lincoln (the
    # twin's generated ponds, well under a square kilometre, may lie anywhere).
    sea = [w for w in hmap.water if w.area * 111.0 * 83.0 > 1.0]
    for lon, lat in [(-71.4128, 41.8240), (-71.3826, 41.8787), (-71.435, 41.921)]:
        assert not any(w.contains(shapely.Point(lon, lat)) for w in sea)
    # Unnamed water is no landmark: the levels do not see it.
    assert not any(t.get("natural") == "bay" for t in hmap.landmarks.tags)
    loaded = load_bundle(save_bundle(hmap, tmp_path / "b"))
    assert [g.wkb for g in loaded.water] == [g.wkb for g in hmap.water]  # kept exactly
