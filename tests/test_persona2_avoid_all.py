"""An avoided kind of place is avoided everywhere: "every hospital", "all state forests".

Found by trying the CLI as an operator would: "go to North Providence and avoid
every hospital" grounded "every hospital" to a veterinary clinic named
"Bellingham Animal Hospital" and flew through Roger Williams Medical Center;
"go to Medfield and stay out of all state forests" flew through Wrentham State
Forest. A quantifier says how many of a kind, never which kind.
"""

from __future__ import annotations

import pytest
from twostates_map import START, twostates_map

from navchat.grounding.resolver import Resolver
from navchat.maps.hmap import HierarchicalMap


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
