"""Binding propositions to places: normalised names, highest level first, OSM references."""

from __future__ import annotations

import pytest
from planner_toy import toy_map

from navchat.errors import UnknownPlaceError
from navchat.maps.normalize import normalize_name
from navchat.planner.bind import resolve, resolve_bindings


@pytest.fixture(scope="module")
def hmap():  # type: ignore[no-untyped-def]
    # a landmark and a city share the name Eastham; two landmarks are both "Old Mill"
    return toy_map(20, seed=5, points=(("Eastham", 0.9, 0.9), ("Old Mill", 0.2, 0.2),
                                       ("Old  mill", 0.3, 0.8)))  # fmt: skip


def test_normalise() -> None:
    assert normalize_name("  The   Old MILL ") == "old mill"
    assert normalize_name("Theatre") == "theatre"


def test_highest_level_first(hmap) -> None:  # type: ignore[no-untyped-def]
    (f,) = resolve(hmap, "the eastham")
    assert f.level == "city" and f.name == "Eastham"


def test_every_feature_of_the_name_is_bound(hmap) -> None:  # type: ignore[no-untyped-def]
    feats = resolve(hmap, "old mill")
    assert {f.level for f in feats} == {"landmark"} and len(feats) == 2


def test_osm_reference(hmap) -> None:  # type: ignore[no-untyped-def]
    (f,) = resolve(hmap, "osm:node/5000")
    assert f.level == "landmark" and f.name == "Eastham"
    with pytest.raises(UnknownPlaceError, match="osm:way/5000"):
        resolve(hmap, "osm:way/5000")


def test_unknown_with_suggestion(hmap) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(UnknownPlaceError, match="did you mean 'Eastham'"):
        resolve(hmap, "Easthem")
    with pytest.raises(UnknownPlaceError):
        resolve_bindings(hmap, {"a": []})
