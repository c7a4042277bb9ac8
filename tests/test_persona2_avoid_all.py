"""An avoided kind of place is avoided everywhere: "every hospital", "all state forests".

Found by trying the CLI as an operator would: "go to North Providence and avoid
every hospital" grounded "every hospital" to a veterinary clinic named
"Bellingham Animal Hospital" and flew through Roger Williams Medical Center;
"go to Medfield and stay out of all state forests" flew through Wrentham State
Forest. A quantifier says how many of a kind, never which kind.
"""

from __future__ import annotations

from types import MappingProxyType

import pytest
from twostates_map import START, twostates_map

from navchat.api import Navigator
from navchat.errors import BadInputError
from navchat.grounding.resolver import Resolver
from navchat.maps.hmap import HierarchicalMap
from navchat.nl.translation import Translation


@pytest.fixture(scope="module")
def twostates() -> HierarchicalMap:
    return twostates_map()


@pytest.mark.parametrize(
    "text", ["every hospital", "all hospitals", "all the hospitals", "each hospital"]
)
def test_a_quantified_kind_is_that_kind(twostates: HierarchicalMap, text: str) -> None:
    g = Resolver(twostates).ground(text, k=5, near=START)
    assert not g.approximate, g.reason
    assert [c.feature.name for c in g.candidates] == ["Kent Hospital", "Hull Hospital"]


def test_an_avoided_kind_binds_every_equal_match_not_the_k_nearest(
    twostates: HierarchicalMap,
) -> None:
    # k=1: to visit "the hospital" the nearest will do; to avoid it, both hospitals are avoided.
    nav = Navigator(twostates, name="two states")
    avoid = Translation(
        "go to Cranston and avoid the hospital", "F(a) & G(!b)",
        MappingProxyType({"a": "Cranston", "b": "the hospital"}),
    )  # fmt: skip
    groundings = nav.ground_translation(avoid, k=1, near=START)
    assert [c.feature.name for c in groundings["b"].candidates] == [
        "Kent Hospital",
        "Hull Hospital",
    ]
    plan = nav.plan_grounded(avoid, groundings, start=START)
    assert {f["name"] for f in plan.propositions["b"]["features"]} == {
        "Kent Hospital",
        "Hull Hospital",
    }
    assert "b = 'the hospital': both places (Kent Hospital" in plan.explanation
    visit = Translation("go to the hospital", "F(a)", MappingProxyType({"a": "the hospital"}))
    assert len(nav.ground_translation(visit, k=1, near=START)["a"].candidates) == 1


def test_too_many_equal_matches_to_avoid_are_refused(
    twostates: HierarchicalMap, monkeypatch: pytest.MonkeyPatch
) -> None:
    import navchat.grounding.avoided as avoided

    monkeypatch.setattr(avoided, "MAX_AVOIDED", 1)
    with pytest.raises(BadInputError, match="too many to avoid them all; name the ones"):
        avoided.ground_avoided(twostates, "the hospital", k=1, threshold=0.55, near=START)
