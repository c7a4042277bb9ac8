"""Placed expressions ("the school in Lincoln"): parsing, and grounding relative to an anchor.

Containment and distances are checked here independently of the resolver:
containment with shapely in lon/lat, distances as great-circle distances to
the anchor's densified boundary.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
import shapely

from navchat.errors import UnknownPlaceError
from navchat.grounding.relation import PlacedExpression, parse_relation
from navchat.grounding.resolver import Grounding, Resolver
from navchat.maps.hmap import Feature, HierarchicalMap, haversine_m


@pytest.fixture(scope="module")
def li(liechtenstein: HierarchicalMap) -> Resolver:
    return Resolver(liechtenstein)


@pytest.fixture(scope="module")
def pvd() -> Resolver:
    from navchat.maps.store import open_map

    return Resolver(open_map("providence-30km", progress=False))


def _city(r: Resolver | HierarchicalMap, name: str) -> shapely.Geometry:
    ct = (r.hmap if isinstance(r, Resolver) else r).level("city")
    return ct.geometry[ct.names.index(name)]


def _inside(geom: shapely.Geometry, f: Feature) -> bool:
    return bool(shapely.intersects_xy(geom, f.lon, f.lat))


def _distance_m(geom: shapely.Geometry, f: Feature) -> float:
    """Great-circle distance from a feature's point to a geometry (0 inside), within ~10 m."""
    if _inside(geom, f):
        return 0.0
    edge = shapely.boundary(geom) if shapely.area(geom) > 0 else geom
    ring = shapely.get_coordinates(shapely.segmentize(edge, 0.0001))
    return float(np.min(haversine_m(f.lat, f.lon, ring[:, 1], ring[:, 0])))


@pytest.mark.parametrize(
    ("text", "head", "relation", "anchor", "word"),
    [
        ("the school in Lincoln", "the school", "in", "Lincoln", "in"),
        ("the pond near Cumberland", "the pond", "near", "Cumberland", "near"),
        ("the church north of Pawtucket", "the church", "north of", "Pawtucket", "north of"),
        ("the church  just South of  Vaduz", "the church", "south of", "Vaduz", "just south of"),
        ("a cafe next to the library", "a cafe", "near", "the library", "next to"),
        ("the park inside of Providence", "the park", "in", "Providence", "inside of"),
        ("the school outside Lincoln", "the school", "outside", "Lincoln", "outside"),
        ("a bank within East Providence", "a bank", "in", "East Providence", "within"),
    ],
)
def test_parse_splits_head_relation_anchor(
    text: str, head: str, relation: str, anchor: str, word: str
) -> None:
    assert parse_relation(text) == PlacedExpression(head, relation, anchor, word)


@pytest.mark.parametrize(
    "text", ["Lincoln", "in Lincoln", "the school in", "the school in the", "Pawtucket north"]
)
def test_parse_needs_a_relation_word_between_two_parts(text: str) -> None:
    assert parse_relation(text) is None


def test_parse_keeps_a_real_name_whole_and_prefers_a_named_anchor() -> None:
    names = {"church of st. mary in the woods", "providence"}

    def is_name(t: str) -> bool:
        return t.lower() in names

    assert parse_relation("Church of St. Mary in the Woods", is_name) is None
    # Without the map's names it would be split at "in".
    assert parse_relation("Church of St. Mary in the Woods") is not None
    placed = parse_relation("the cafe near Church of St. Mary in the Woods", is_name)
    assert placed == PlacedExpression("the cafe", "near", "Church of St. Mary in the Woods", "near")
    placed = parse_relation("Church of St. Mary in the Woods near Providence", is_name)
    assert placed is not None and placed.anchor == "Providence"
    with pytest.raises(dataclasses.FrozenInstanceError):
        placed.anchor = "Boston"  # type: ignore[misc]


def test_a_map_name_with_in_is_grounded_exactly(li: Resolver) -> None:
    g = li.ground("Made in Italy")
    assert {c.feature.name for c in g.candidates} == {"Made in Italy"}
    assert g.candidates[0].score == 1.0
    assert g.relation == "" and g.anchor is None
    assert "relation" not in g.to_dict() and "anchor" not in g.to_dict()
    # A misspelt such name is still that name, not a "Made" placed in "Itali".
    typo = li.ground("Made in Itali")
    assert typo.relation == "" and typo.candidates[0].feature.name == "Made in Italy"


def _assert_in(g: Grounding, r: Resolver | HierarchicalMap, town: str) -> None:
    assert g.relation == "in" and g.anchor is not None
    assert (g.anchor.feature.name, g.anchor.feature.level) == (town, "city")
    geom = _city(r, town)
    assert all(_inside(geom, c.feature) for c in g.candidates), [c.describe() for c in g.candidates]


def test_the_church_in_vaduz_and_in_schaan(li: Resolver) -> None:
    vaduz = li.ground("the church in Vaduz", k=10)
    schaan = li.ground("the church in Schaan", k=10)
    _assert_in(vaduz, li, "Vaduz")
    _assert_in(schaan, li, "Schaan")
    assert {c.feature.name for c in vaduz.candidates} >= {"Sankt Florin", "Evangelische Kirche"}
    assert {c.feature.name for c in schaan.candidates} >= {"St. Laurentiuskirche", "St. Peter"}
    assert not {c.feature.ref for c in vaduz.candidates} & {
        c.feature.ref for c in schaan.candidates
    }
    record = schaan.to_dict()
    assert record["relation"] == "in" and record["anchor"]["name"] == "Schaan"
    assert record["matched"] == len(schaan.candidates)


def test_the_school_in_lincoln_and_in_pawtucket(pvd: Resolver) -> None:
    lincoln = pvd.ground("the school in Lincoln", k=50)
    pawtucket = pvd.ground("the school in Pawtucket", k=50)
    _assert_in(lincoln, pvd, "Lincoln")
    _assert_in(pawtucket, pvd, "Pawtucket")
    assert all(c.kind == "school" for c in pawtucket.candidates)
    # Every school of the town is a candidate (counted here by geometry).
    lm, geom = pvd.hmap.landmarks, _city(pvd, "Lincoln")
    schools = {
        lm.feature(i).ref
        for i in range(len(lm))
        if lm.tags[i].get("amenity") == "school" and _inside(geom, lm.feature(i))
    }
    assert len(schools) >= 5
    # The schools first ("School Avenue" may follow), and every one of them.
    first = lincoln.candidates[: len(schools)]
    assert {c.feature.ref for c in first} == schools and {c.kind for c in first} == {"school"}
    assert "in Lincoln (city)" in lincoln.describe_relation()


def test_near_reaches_3_km_beyond_the_town_and_no_further(li: Resolver) -> None:
    geom = _city(li, "Schaan")
    near = li.ground("the church near Schaan", k=100)
    assert near.relation == "near"
    dist = [_distance_m(geom, c.feature) for c in near.candidates]
    assert max(dist) <= 3_000 + 20
    assert any(d > 0 for d in dist), "a church just outside Schaan counts as near it"
    within = {c.feature.ref for c in li.ground("the church in Schaan", k=100).candidates}
    assert within < {c.feature.ref for c in near.candidates}
    # Churches elsewhere exist, but more than 3 km away from Schaan.
    far = [
        c for c in li.ground("the church", k=100).candidates if _distance_m(geom, c.feature) > 3_100
    ]
    assert far and not {c.feature.ref for c in far} & {c.feature.ref for c in near.candidates}


def test_sides_and_outside_exclude_the_anchor(li: Resolver, pvd: Resolver) -> None:
    vaduz = li.hmap.level("city")
    centre = vaduz.feature(vaduz.names.index("Vaduz"))
    south = li.ground("the restaurant south of Vaduz", k=20)
    assert south.relation == "south of" and south.candidates
    for c in south.candidates:
        assert not _inside(_city(li, "Vaduz"), c.feature)
        assert c.feature.lat < centre.lat
        assert (
            abs(c.feature.lon - centre.lon) * np.cos(np.radians(centre.lat))
            <= (centre.lat - c.feature.lat) + 1e-9
        ), "within 45 degrees of due south"
    outside = pvd.ground("the school outside Lincoln", k=20)
    assert outside.relation == "outside" and len(outside.candidates) == 20
    assert not any(_inside(_city(pvd, "Lincoln"), c.feature) for c in outside.candidates)


def test_a_misspelt_anchor_is_the_town(li: Resolver) -> None:
    g = li.ground("the church in Vaduzz")
    assert g.anchor is not None and g.anchor.feature.name == "Vaduz"
    assert g.anchor.feature.level == "city"


def test_an_unknown_anchor_is_named(li: Resolver) -> None:
    with pytest.raises(UnknownPlaceError) as err:
        li.ground("the church in Vaaduuzz")
    msg = err.value.message
    assert "'Vaaduuzz' (in 'the church in Vaaduuzz')" in msg and "'Vaduz'" in msg
    assert "\n" not in msg and err.value.exit_code == 2


def test_a_loose_anchor_match_is_not_taken_for_a_place(li: Resolver) -> None:
    # "Italy" is 0.6-similar to the restaurant "Made in Italy": not a place to be in.
    with pytest.raises(UnknownPlaceError, match=r"no place on this map matches 'Italy'"):
        li.ground("the restaurant in Italy")


def test_no_head_in_the_anchor_says_where_the_nearest_is(li: Resolver) -> None:
    with pytest.raises(UnknownPlaceError) as err:
        li.ground("the castle in Schaan")
    msg = err.value.message
    assert msg.startswith("no castle-like place in Schaan matches 'the castle' (nearest: ")
    assert "km outside Schaan" in msg and "\n" not in msg
    with pytest.raises(UnknownPlaceError, match="nor anywhere on this map"):
        li.ground("the lighthouse in Vaduz")


def test_navigator_grounds_and_explains_a_placed_expression(
    liechtenstein: HierarchicalMap,
) -> None:
    from navchat.api import Navigator
    from navchat.nl.translate import Translation

    nav = Navigator(liechtenstein, name="liechtenstein")
    g = nav.ground("the church in Schaan")
    _assert_in(g, liechtenstein, "Schaan")
    reading = Translation("go to the church in Schaan", "F(a)", {"a": "the church in Schaan"})
    plan = nav.plan_grounded(reading, {"a": g})
    assert f"{len(g.candidates)} of {g.matched} matches in Schaan (city)" in plan.explanation
    last = plan.waypoints[-1]
    assert "a" in last.labels and _inside(_city(liechtenstein, "Schaan"), last)  # type: ignore[arg-type]


def test_cli_ground_json_says_the_relation(capsys: pytest.CaptureFixture[str]) -> None:
    from navchat.cli import main

    assert main(["ground", "the church in Schaan", "--map", "liechtenstein", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["relation"] == "in" and record["anchor"]["level"] == "city"
    assert {f["name"] for f in record["features"]} >= {"St. Laurentiuskirche", "St. Peter"}
    assert main(["ground", "the church in Vaaduuzz", "--map", "liechtenstein"]) == 2
    assert "'Vaaduuzz' (in 'the church in Vaaduuzz')" in capsys.readouterr().err


def test_near_a_street_means_within_2_km_of_any_street_of_that_name(pvd: Resolver) -> None:
    lm = pvd.hmap.landmarks
    streets = [lm.geometry[i] for i in range(len(lm)) if lm.names[i] == "Hope Street"]
    assert len(streets) == 2
    g = pvd.ground("the cafe near Hope Street", k=100)
    assert g.relation == "near" and g.anchor is not None
    assert g.anchor.feature.name == "Hope Street" and g.anchor.kind == "street"
    assert g.candidates[0].kind == "cafe" and len(g.candidates) == g.matched
    for c in g.candidates:
        d = min(_distance_m(s, c.feature) for s in streets)
        assert d <= 2_000 + 20, (c.describe(), d)
