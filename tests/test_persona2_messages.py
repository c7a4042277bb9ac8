"""What a person reads when a place is not found: names to retype, as the map spells them."""

from __future__ import annotations

import pytest

from navchat.errors import UnknownPlaceError
from navchat.grounding.resolver import Resolver
from navchat.maps.hmap import HierarchicalMap


def test_an_unknown_place_suggests_names_as_the_map_writes_them(
    liechtenstein: HierarchicalMap,
) -> None:
    # 'go to Schlos Vaduzzz xq' suggested 'schloss vaduz', the case-folded index key.
    with pytest.raises(UnknownPlaceError) as info:
        Resolver(liechtenstein).ground("Schlos Vaduzzz xq")
    assert "did you mean 'Schloss Vaduz'?" in info.value.message
