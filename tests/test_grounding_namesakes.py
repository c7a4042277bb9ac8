"""Namesakes in two states ask; "X, RI" grounds to the one meant; categories by their tags.

A small hand-made map holds Scituate, RI (near the start) and Scituate, MA
(far), as the Providence twin does; the twin itself is checked on the 30 km
map (fast) and the 80 km map (slow).
"""

from __future__ import annotations

from types import MappingProxyType

import pytest
from twostates_map import START, twostates_map

from navchat.api import Navigator
from navchat.errors import AmbiguousPlaceError, UnknownPlaceError, exit_code_of
from navchat.faces.chat import ChatSession
from navchat.grounding.namesakes import check_namesakes
from navchat.grounding.resolver import Resolver
from navchat.ltl.formula import parse
from navchat.maps.hmap import HierarchicalMap, haversine_m
from navchat.nl.translate import Translation


@pytest.fixture(scope="module")
def twostates() -> HierarchicalMap:
    return twostates_map()


def test_a_name_in_two_states_lists_both_nearest_first(twostates: HierarchicalMap) -> None:
    g = Resolver(twostates).ground("Scituate", k=1, near=START)
    assert g.ambiguous
    assert [(n.candidate.feature.name, n.state) for n in g.namesakes] == [
        ("Scituate", "RI"),
        ("Scituate", "MA"),
    ]
    assert g.namesakes[0].km < 20 < g.namesakes[1].km
    assert g.to_dict()["namesakes"][0]["expression"] == "Scituate, RI"


@pytest.mark.parametrize(
    ("text", "state"),
    [
        ("Scituate, RI", "RI"),
        ("Scituate RI", "RI"),
        ("scituate, Rhode Island", "RI"),
        ("Scituate, Massachusetts", "MA"),
        ("the town of Scituate, MA", "MA"),
    ],
)
def test_the_state_said_selects_the_town(twostates: HierarchicalMap, text: str, state: str) -> None:
    g = Resolver(twostates).ground(text, k=5, near=START)
    assert not g.namesakes and g.level == "city"
    assert [(c.feature.name, c.state) for c in g.candidates] == [("Scituate", state)]


def test_a_state_without_the_town_is_unknown(twostates: HierarchicalMap) -> None:
    with pytest.raises(UnknownPlaceError, match="lies in CT"):
        Resolver(twostates).ground("Scituate, CT")


def test_visiting_a_namesake_asks_and_avoiding_it_avoids_both(twostates: HierarchicalMap) -> None:
    r = Resolver(twostates)
    g = r.ground("Scituate", k=1, near=START)
    with pytest.raises(AmbiguousPlaceError) as info:
        check_namesakes(parse("F(a)"), {"a": g})
    err = info.value
    assert err.code == "ambiguous_place" and exit_code_of(err.code) == 2
    assert [c["expression"] for c in err.candidates] == ["Scituate, RI", "Scituate, MA"]
    assert "(1) Scituate, RI" in err.message and "(2) Scituate, MA" in err.message
    # "stay inside Scituate" is a visit too.
    with pytest.raises(AmbiguousPlaceError):
        check_namesakes(parse("G(a) & F(b)"), {"a": g, "b": r.ground("Foster")})
    avoided = check_namesakes(parse("F(b) & G(!a)"), {"a": g, "b": r.ground("Foster")})
    assert {c.state for c in avoided["a"].candidates} == {"RI", "MA"}


def test_a_name_plainly_meaning_its_nearer_larger_namesake_flies_there(
    twostates: HierarchicalMap,
) -> None:
    # "Lincoln" from Providence: Lincoln, RI is nearer and three times as large as Lincoln, MA.
    r = Resolver(twostates)
    g = r.ground("Lincoln", k=2, near=START)
    assert [n.state for n in g.namesakes] == ["RI", "MA"]
    settled = check_namesakes(parse("F(a)"), {"a": g})["a"]
    assert {c.feature.tags["is_in:state"] for c in settled.candidates} == {"RI"}
    assert "Lincoln, MA" in settled.to_dict()["namesake"]
    nav = Navigator(twostates, name="two states")
    visit = Translation("go to Lincoln", "F(a)", MappingProxyType({"a": "Lincoln"}))
    plan = nav.plan_grounded(visit, {"a": g}, start=START)
    assert plan.waypoints[-1].lat < 41.95  # in Rhode Island
    assert "there is also Lincoln, MA" in plan.propositions["a"]["namesake"]


def test_the_planner_refuses_a_namesake_visit_and_avoids_both(twostates: HierarchicalMap) -> None:
    nav = Navigator(twostates, name="two states")
    r = Resolver(twostates)
    visit = Translation("go to Scituate", "F(a)", MappingProxyType({"a": "Scituate"}))
    with pytest.raises(AmbiguousPlaceError):
        nav.plan_grounded(visit, {"a": r.ground("Scituate", k=1)}, start=START)
    avoid = Translation(
        "go to Cranston, never Scituate", "F(a) & G(!b)",
        MappingProxyType({"a": "Cranston", "b": "Scituate"}),
    )  # fmt: skip
    plan = nav.plan_grounded(
        avoid, {"a": r.ground("Cranston"), "b": r.ground("Scituate", k=1)}, start=START
    )
    states = {f["state"] for f in plan.propositions["b"]["features"]}
    assert states == {"RI", "MA"}
    assert plan.propositions["b"]["avoided_in_every_state"] is True
    assert "Scituate (city, RI)" in plan.explanation and "Scituate (city, MA)" in plan.explanation


def test_the_chat_asks_which_and_plans_the_answer(twostates: HierarchicalMap) -> None:
    chat = ChatSession(Navigator(twostates, name="two states"), start=START)
    question = chat.handle("go to Scituate")
    assert question.startswith("Did you mean (1) Scituate, RI (")
    assert "or (2) Scituate, MA (" in question
    answer = chat.handle("2")
    assert "I read this as F(a)" in answer and "'Scituate, MA'" in answer
    end = chat.history[-1].plan.waypoints[-1]
    assert end.lat > 42.1  # flown to Massachusetts
    assert chat.handle("go to Scituate").startswith("Did you mean")
    assert "'Scituate, RI'" in chat.handle("Rhode Island")


def test_a_category_returns_only_features_tagged_so(twostates: HierarchicalMap) -> None:
    g = Resolver(twostates).ground("the hospital", k=5, near=START)
    assert not g.approximate
    assert [c.feature.name for c in g.candidates] == ["Kent Hospital", "Hull Hospital"]
    assert all(c.feature.tags["amenity"] == "hospital" for c in g.candidates)


@pytest.fixture(scope="module")
def pvd30() -> Resolver:
    from navchat.maps.store import open_map

    return Resolver(open_map("providence-30km", progress=False))


def test_the_30km_twin_has_the_real_towns_and_facilities(pvd30: Resolver) -> None:
    for name in ("Glocester", "Scituate", "Burrillville"):
        g = pvd30.ground(name)
        assert (g.level, g.candidates[0].feature.name, g.candidates[0].state) == (
            "city", name, "RI",
        )  # fmt: skip
    assert pvd30.ground("Chepachet").candidates[0].context == "Glocester"
    assert pvd30.ground("Scituate, RI").candidates[0].state == "RI"
    for text, tag in [
        ("the hospital", ("amenity", "hospital")),
        ("the airport", ("aeroway", "aerodrome")),
        ("the train station", ("railway", "station")),
        ("a college", ("amenity", "college")),
    ]:
        g = pvd30.ground(text, k=10)
        assert not g.approximate, text
        assert all(c.feature.tags.get(tag[0]) == tag[1] for c in g.candidates), text


@pytest.mark.slow
def test_the_80km_twin_asks_which_scituate_rhode_island_first() -> None:
    from navchat.maps.store import open_map

    r = Resolver(open_map("providence-80km", progress=False))
    g = r.ground("Scituate", near=START)
    assert [n.state for n in g.namesakes] == ["RI", "MA"]
    assert r.ground("Scituate, RI").candidates[0].state == "RI"
    assert r.ground("Scituate, Massachusetts").candidates[0].state == "MA"
    hospitals = r.ground("the hospital", k=10, near=START)
    assert not hospitals.approximate
    assert all(c.feature.tags["amenity"] == "hospital" for c in hospitals.candidates)
    first = hospitals.candidates[0].feature  # Rhode Island Hospital's campus (Hasbro beside it)
    assert float(haversine_m(*START, first.lat, first.lon)) < 3000


def test_a_place_placed_by_a_namesake_asks_too(twostates: HierarchicalMap) -> None:
    r = Resolver(twostates)
    g = r.ground("a bench in Scituate", k=30, near=START)
    assert [n.expression for n in g.namesakes] == [
        "a bench in Scituate, RI",
        "a bench in Scituate, MA",
    ]
    with pytest.raises(AmbiguousPlaceError):
        check_namesakes(parse("F(a)"), {"a": g})
    in_ma = r.ground("a bench in Scituate, MA", k=30, near=START)
    assert not in_ma.namesakes and in_ma.candidates
    assert all(c.feature.lat > 42.1 for c in in_ma.candidates)


def test_a_command_naming_the_state_plans_that_town(twostates: HierarchicalMap) -> None:
    nav = Navigator(twostates, name="two states")
    assert dict(nav.translate("go to Scituate, MA").propositions) == {"a": "Scituate, MA"}
    plan = nav.plan("go to Scituate, Massachusetts", start=START)
    assert [f["state"] for f in plan.propositions["a"]["features"]] == ["MA"]


def test_bind_and_start_take_the_state_and_a_start_in_two_states_asks(
    twostates: HierarchicalMap,
) -> None:
    from navchat.planner.bind import resolve
    from navchat.planner.task import parse_start

    assert [f.tags["is_in:state"] for f in resolve(twostates, "Scituate, MA")] == ["MA"]
    assert len(resolve(twostates, "Scituate")) == 2  # --bind: true in either
    lat, _ = parse_start(twostates, "Scituate, RI")
    assert lat < 42.0
    with pytest.raises(AmbiguousPlaceError, match="Scituate, MA or Scituate, RI"):
        parse_start(twostates, "Scituate")
