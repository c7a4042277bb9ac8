"""A geofence of many avoided places that will not fit says how many vertices it needs."""

from __future__ import annotations

import json
import re

import pytest

from navchat.errors import BadInputError
from navchat.output.exports import to_qgc_plan


def _square(lat: float, lon: float, name: str) -> dict:
    d = 0.002
    ring = [[lon - d, lat - d], [lon + d, lat - d], [lon + d, lat + d], [lon - d, lat + d]]
    return {"role": "avoid", "letter": "b", "name": name,
            "geometry": {"type": "Polygon", "coordinates": [[*ring, ring[0]]]}}  # fmt: skip


def _record(n: int) -> dict:
    """A flight due north past ``n`` small square hospitals 2 km east of it."""
    areas = [_square(41.80 + 0.01 * i, -71.376, f"Hospital {i:02d}") for i in range(n)]
    return {
        "status": "ok", "lifted": "F(a) & G(!b)", "start": {"lat": 41.80, "lon": -71.40},
        "waypoints": [{"lat": 41.95, "lon": -71.40, "name": "Goal", "labels": ["a"]}],
        "accept_radius_m": 30, "areas": areas,
    }  # fmt: skip


def test_too_many_fenced_areas_name_a_few_and_the_vertices_needed() -> None:
    # "avoid the hospital" fences 45 hospitals: the message listed all 45 names in one
    # line and said only "needs more than 64 vertices", not how many would do.
    with pytest.raises(BadInputError) as info:
        to_qgc_plan(_record(20), firmware="px4", fence_vertices=64)
    msg = info.value.message
    assert "20 areas (Hospital 00, Hospital 01, Hospital 02 and 17 more)" in msg
    assert "Hospital 19" not in msg and "\n" not in msg
    needed = int(re.search(r"raise --fence-vertices to (\d+)", msg).group(1))  # type: ignore[union-attr]
    assert 64 < needed <= 4 * 20
    plan = json.loads(to_qgc_plan(_record(20), firmware="px4", fence_vertices=needed))
    fences = plan["geoFence"]["polygons"]
    assert len(fences) == 20 and sum(len(f["polygon"]) for f in fences) <= needed


def _point(lat: float, lon: float, name: str) -> dict:
    return {"role": "avoid", "letter": "b", "name": name, "radius_m": 50,
            "geometry": {"type": "Point", "coordinates": [lon, lat]}}  # fmt: skip


def test_more_circles_than_fence_items_say_how_many_not_a_negative_budget() -> None:
    # "avoid the schools" (8,407 of them points): "... needs 3472 vertices, more than -8343".
    record = _record(2)
    record["areas"] += [_point(41.80 + 0.001 * i, -71.30, f"School {i:03d}") for i in range(70)]
    with pytest.raises(BadInputError) as info:
        to_qgc_plan(record, firmware="px4", fence_vertices=64)
    msg = info.value.message
    assert "70 places without an area" in msg and "needs 70 items, more than 64" in msg
    assert "-" not in msg.split("more than")[1].split(";")[0]
    record["areas"] = record["areas"][:2] + record["areas"][2:62]  # 60 circles, 2 squares
    with pytest.raises(
        BadInputError,
        match=r"of Hospital 00, Hospital 01 and 60 circles needs 68 items, more than 64",
    ):
        to_qgc_plan(record, firmware="px4", fence_vertices=64)
