"""The twin's towns are the real towns: every municipality under its own name, with its state.

Also the real facilities (hospitals, colleges, airports, railway stations),
tagged as OpenStreetMap tags them.
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pytest
import shapely

from navchat.maps.twin.generate import plan_twin
from navchat.maps.twin.places import twin_world

# Rhode Island's 39 municipalities (8 cities and 31 towns).
RI_MUNICIPALITIES = {
    "Barrington", "Bristol", "Burrillville", "Central Falls", "Charlestown", "Coventry",
    "Cranston", "Cumberland", "East Greenwich", "East Providence", "Exeter", "Foster",
    "Glocester", "Hopkinton", "Jamestown", "Johnston", "Lincoln", "Little Compton",
    "Middletown", "Narragansett", "New Shoreham", "Newport", "North Kingstown",
    "North Providence", "North Smithfield", "Pawtucket", "Portsmouth", "Providence",
    "Richmond", "Scituate", "Smithfield", "South Kingstown", "Tiverton", "Warren", "Warwick",
    "West Greenwich", "West Warwick", "Westerly", "Woonsocket",
}  # fmt: skip


@pytest.fixture(scope="module")
def plan80():  # type: ignore[no-untyped-def]
    return plan_twin(80.0)


def _cities(plan) -> dict[str, set[str]]:  # type: ignore[no-untyped-def]
    """City name → the states holding a city of that name."""
    out: dict[str, set[str]] = defaultdict(set)
    for _, tags in plan.relations:
        if tags.get("admin_level") == "8":
            out[tags["name"]].add(tags["is_in:state"])
            assert tags["addr:state"] == tags["is_in:state"]
    return out


def test_all_39_rhode_island_municipalities_are_cities(plan80) -> None:  # type: ignore[no-untyped-def]
    cities = _cities(plan80)
    in_ri = {name for name, states in cities.items() if "RI" in states}
    assert in_ri == RI_MUNICIPALITIES
    # Their villages no longer stand in for them.
    assert not {"Pascoag", "Chepachet", "Harmony", "North Scituate", "Harrisville"} & set(cities)


def test_namesakes_in_two_states_are_both_cities_with_their_state(plan80) -> None:  # type: ignore[no-untyped-def]
    cities = _cities(plan80)
    for name in ("Scituate", "Lincoln", "Warren", "Hopkinton"):
        assert cities[name] == {"RI", "MA"}, name
    assert cities["Mansfield"] == {"MA", "CT"}
    assert cities["Coventry"] == {"RI", "CT"}
    quarters = [
        t for _, _, t in plan80.nodes if t and t.get("place") in ("neighbourhood", "suburb")
    ]
    assert quarters and all(t["is_in:state"] in {"RI", "MA", "CT"} for t in quarters)


@pytest.mark.parametrize(
    ("village", "state", "town"),
    [
        ("Chepachet", "RI", "Glocester"),
        ("Harmony", "RI", "Glocester"),
        ("Pascoag", "RI", "Burrillville"),
        ("Harrisville", "RI", "Burrillville"),
        ("North Scituate", "RI", "Scituate"),
        ("Greenville", "RI", "Smithfield"),
        ("Ashaway", "RI", "Hopkinton"),
        ("Hope Valley", "RI", "Hopkinton"),
        ("Valley Falls", "RI", "Cumberland"),
        ("Danielson", "CT", "Killingly"),
        ("Pawcatuck", "CT", "Stonington"),
        ("Dorchester", "MA", "Boston"),
        ("North Scituate", "MA", "Scituate"),
    ],
)
def test_villages_lie_in_their_real_town(village: str, state: str, town: str) -> None:
    world = twin_world()
    part = next(p for p in world.parts if p.name == village and p.state == state)
    owner = world.towns[part.town]
    assert (owner.name, owner.state) == (town, state)
    assert owner.cell.covers(shapely.Point(part.x, part.y))
    # No other town's area holds it.
    others = [t for t in world.towns if t.key != owner.key]
    assert not any(t.cell.covers(shapely.Point(part.x, part.y)) for t in others)


def test_real_facilities_are_tagged_as_osm_tags_them(plan80) -> None:  # type: ignore[no-untyped-def]
    tagged = [t for _, t in plan80.ways if t and "name" in t]
    tagged += [t for _, _, t in plan80.nodes if t and "name" in t]
    by_name = {t["name"]: t for t in tagged if t.get("amenity") in ("hospital", "university",
               "college") or "aeroway" in t or "railway" in t}  # fmt: skip
    for name in (
        "Rhode Island Hospital",
        "Kent Hospital",
        "Landmark Medical Center",
        "Westerly Hospital",
        "Sturdy Memorial Hospital",
        "Massachusetts General Hospital",
    ):
        assert by_name[name]["amenity"] == "hospital" == by_name[name]["healthcare"], name
    assert by_name["Brown University"]["amenity"] == "university"
    assert by_name["Wheaton College"]["amenity"] == "college"
    green = by_name["Rhode Island T. F. Green International Airport"]
    assert (green["aeroway"], green["iata"], green["icao"]) == ("aerodrome", "PVD", "KPVD")
    assert by_name["Boston Logan International Airport"]["iata"] == "BOS"
    for station in ("Providence", "Kingston", "Wickford Junction", "South Station", "Mystic"):
        tags = by_name[station]
        assert (tags["railway"], tags["public_transport"]) == ("station", "station"), station


def test_facilities_stand_at_their_real_places(plan80) -> None:  # type: ignore[no-untyped-def]
    from navchat.maps.hmap import haversine_m

    want = {  # public coordinates (Wikipedia / FAA), rounded
        "Rhode Island T. F. Green International Airport": (41.724, -71.428),
        "Brown University": (41.827, -71.403),
        "Providence": (41.829, -71.413),
        "University of Rhode Island": (41.486, -71.529),
    }
    found = {}
    for refs, tags in plan80.ways:
        if tags and tags.get("name") in want:
            ring = np.asarray([plan80.nodes[r][:2] for r in refs[:-1]])
            found[tags["name"]] = (float(ring[:, 1].mean()), float(ring[:, 0].mean()))
    for lon, lat, tags in plan80.nodes:
        if tags and tags.get("railway") == "station" and tags["name"] in want:
            found[tags["name"]] = (lat, lon)
    for name, (lat, lon) in want.items():
        assert float(haversine_m(lat, lon, *found[name])) < 1_000, name
