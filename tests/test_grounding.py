"""Grounding referring expressions on a real map (Liechtenstein, OSM 2015)."""

import pytest

from navchat.errors import BadInputError, UnknownPlaceError
from navchat.grounding.resolver import Resolver
from navchat.maps.hmap import HierarchicalMap


@pytest.fixture(scope="module")
def resolver(liechtenstein: HierarchicalMap) -> Resolver:
    return Resolver(liechtenstein)


def test_exact_town_name_grounds_to_the_city(resolver: Resolver) -> None:
    g = resolver.ground("vaduz")
    assert g.level == "city"
    assert [c.feature.name for c in g.candidates] == ["Vaduz"]
    assert g.candidates[0].score == 1.0 and not g.ambiguous
    assert resolver.ground("the  Schaan").candidates[0].feature.name == "Schaan"


def test_a_kind_of_place_grounds_to_several_landmarks(resolver: Resolver) -> None:
    g = resolver.ground("the castle", k=10)
    assert g.level == "landmark"
    names = {c.feature.name for c in g.candidates}
    assert "Schloss Vaduz" in names and len(g.candidates) >= 3
    castles = [c for c in g.candidates if c.kind == "castle"]
    assert len(castles) >= 3 and g.candidates[0].kind == "castle"
    assert g.ambiguous


def test_name_and_kind_together_pick_the_named_landmark(resolver: Resolver) -> None:
    g = resolver.ground("vaduz castle")
    assert g.candidates[0].feature.name == "Schloss Vaduz"
    assert g.level == "landmark"


def test_k_and_threshold_limit_candidates(resolver: Resolver) -> None:
    assert len(resolver.ground("a bus stop", k=3).candidates) == 3
    g = resolver.ground("the river", k=10, threshold=0.8)
    assert all(c.score >= 0.8 for c in g.candidates)


def test_unknown_place_suggests_close_names(resolver: Resolver) -> None:
    with pytest.raises(UnknownPlaceError, match="did you mean 'Rhein'"):
        resolver.ground("Rhine")
    with pytest.raises(UnknownPlaceError, match="Boston"):
        resolver.ground("Boston")


@pytest.mark.parametrize(
    ("expr", "k", "threshold"), [("", 5, 0.5), ("vaduz", 0, 0.5), ("vaduz", 5, 1.5)]
)
def test_bad_arguments_are_bad_input(
    resolver: Resolver, expr: str, k: int, threshold: float
) -> None:
    with pytest.raises(BadInputError):
        resolver.ground(expr, k=k, threshold=threshold)
