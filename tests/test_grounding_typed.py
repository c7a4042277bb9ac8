"""Names as people type them, categories by their tags, look-alikes said out loud."""

from __future__ import annotations

from pathlib import Path

import pytest

from navchat.grounding.categories import singular
from navchat.grounding.evalsets import own_names, perturbed_names
from navchat.grounding.forms import compact, name_forms
from navchat.grounding.resolver import Resolver
from navchat.grounding.spelling import SpellingIndex
from navchat.maps.hmap import HierarchicalMap


@pytest.fixture(scope="module")
def li(liechtenstein: HierarchicalMap) -> Resolver:
    return Resolver(liechtenstein)


@pytest.fixture(scope="module")
def pvd() -> Resolver:
    from navchat.maps.store import open_map

    return Resolver(open_map("providence-30km", progress=False))


def test_typed_forms_spell_out_abbreviations_and_drop_town_words() -> None:
    assert "west warwick" in name_forms("W. Warwick")
    assert "mount hope" in name_forms("Mt. Hope")
    assert "fort adams" in name_forms("Ft. Adams")
    assert "saint marys church" in name_forms("St. Mary's church")
    assert "hope street" in name_forms("Hope St.")
    for text in ("the town of Lincoln", "Lincoln, RI", "Lincoln town", "the city of Lincoln MA"):
        assert "lincoln" in name_forms(text), text
    assert compact("East-Greenwich") == compact("eastgreenwich")


def test_spelling_index_finds_slips_but_not_other_short_words() -> None:
    idx = SpellingIndex(["Woonsocket", "Cranston", "Avon", "Union"])
    assert idx.close("Woonsockett") == {0: 1}
    assert idx.close("Cranstn") == {1: 1}
    assert idx.close("unio") == {3: 1}
    assert idx.close("Avan") == {}  # one slip in four letters is another word
    assert idx.exact("wOON socket") == [0]


def test_misspelt_and_shortened_town_names_ground_to_the_town(pvd: Resolver) -> None:
    for text, town in [
        ("Cranstn", "Cranston"),
        ("Barington", "Barrington"),
        ("providance", "Providence"),
        ("eastgreenwich", "East Greenwich"),
        ("W. Warwick", "West Warwick"),
        ("the town of Lincoln", "Lincoln"),
        ("Cumberland, RI", "Cumberland"),
        ("N. Providence", "North Providence"),
    ]:
        g = pvd.ground(text)
        assert (g.level, g.candidates[0].feature.name) == ("city", town), text
        assert not g.approximate, text


def test_the_exact_name_still_wins_outright(pvd: Resolver) -> None:
    g = pvd.ground("Warwick")
    assert [c.feature.name for c in g.candidates] == ["Warwick"]
    assert g.candidates[0].score == 1.0


def test_perturbed_town_names_ground_top1(li: Resolver) -> None:
    cases = perturbed_names(li.hmap, seed=1)
    assert {c.rule for c in cases} >= {"typo", "lower case", "town of", "state"}
    right = sum(
        (g := li.ground(c.text)).candidates[0].feature.index == c.index and g.level == c.level
        for c in cases
    )
    assert right / len(cases) >= 0.95


def test_own_names_ground_to_themselves(li: Resolver) -> None:
    cases = own_names(li.hmap)
    assert len(cases) >= 11
    for c in cases:
        f = li.ground(c.text).candidates[0].feature
        assert (f.level, f.index) == (c.level, c.index), c.text


def test_a_category_returns_only_features_of_that_kind_nearest_first(pvd: Resolver) -> None:
    g = pvd.ground("a school", k=5)
    assert len(g.candidates) == 5 and {c.kind for c in g.candidates} == {"school"}
    lm = pvd.hmap.landmarks
    cats = [i for i in range(len(lm)) if lm.names[i] and lm.tags[i].get("amenity") == "school"]
    lat, lon = pvd.hmap.center
    from navchat.maps.hmap import haversine_m

    d = sorted(float(haversine_m(lat, lon, lm.lat[i], lm.lon[i])) for i in cats)
    got = [float(haversine_m(lat, lon, c.feature.lat, c.feature.lon)) for c in g.candidates]
    assert got == pytest.approx(d[:5])


def test_the_state_forest_is_a_state_forest_never_a_forest_path(pvd: Resolver) -> None:
    g = pvd.ground("go to the state forest".removeprefix("go to "), k=10)
    assert g.candidates and all(c.kind == "state forest" for c in g.candidates[:5])
    assert not any("Trail" in c.feature.name for c in g.candidates)
    assert not g.approximate


def test_a_kind_the_map_lacks_is_approximate(pvd: Resolver) -> None:
    # The twin has real hospitals now (amenity=hospital), but no bridge.
    g = pvd.ground("the bridge")
    assert all(c.kind != "bridge" for c in g.candidates)
    assert g.approximate and g.reason.startswith("no bridge on this map; nearest name: ")
    hospitals = pvd.ground("the hospital")
    assert not hospitals.approximate and {c.kind for c in hospitals.candidates} == {"hospital"}


def test_a_look_alike_is_flagged_with_the_nearest_name_and_distance(pvd: Resolver) -> None:
    g = pvd.ground("Scituate Reservoir")
    assert g.approximate
    assert g.reason.startswith("no 'Scituate Reservoir' on this map; nearest name: ")
    assert g.reason.endswith("km from the map's centre")
    record = g.to_dict()
    assert record["approximate"] is True and record["reason"] == g.reason
    assert "approximate" not in pvd.ground("Providence").to_dict()


def test_the_best_scoring_feature_is_ranked_first(li: Resolver) -> None:
    g = li.ground("vaduz castle")
    assert g.candidates[0].feature.name == "Schloss Vaduz"
    scores = [c.score for c in g.candidates]
    assert scores == sorted(scores, reverse=True)


def test_singular_of_a_category() -> None:
    assert singular("state forests") == "state forest"
    assert singular("churches") == "church"


def test_plan_warns_of_a_look_alike_and_strict_refuses_it(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from navchat.cli import main

    assert main(["plan", "go to Vaduz Cathedral", "--map", "liechtenstein"]) == 0
    err = capsys.readouterr().err
    assert "warning: a = 'Vaduz Cathedral' is approximate: no 'Vaduz Cathedral' on this map" in err
    argv = ["plan", "go to Vaduz Cathedral", "--map", "liechtenstein", "--strict", "--json"]
    assert main(argv) == 2
    assert "--strict refuses a look-alike" in capsys.readouterr().err
    assert main(["plan", "go to Vaduz", "--map", "liechtenstein", "--strict"]) == 0


def test_the_chat_asks_before_using_a_look_alike(liechtenstein: HierarchicalMap) -> None:
    from navchat.api import Navigator
    from navchat.faces.chat import ChatSession

    chat = ChatSession(Navigator.open("liechtenstein"), start=(47.06, 9.52))
    question = chat.handle("go to Vaduz Cathedral")
    assert "not sure" in question and question.endswith("Use it anyway? (yes / no)")
    assert not chat.history
    assert "Please answer yes" in chat.handle("maybe")
    assert chat.handle("no").startswith("Not planned")
    chat.handle("go to Vaduz Cathedral")
    answer = chat.handle("yes")
    assert "a = 'Vaduz Cathedral' → Vaduz" in answer and "checked against the formula" in answer
    assert len(chat.history) == 1


class _CountingEncoder:
    """The real encoder, recording what it is asked to embed."""

    def __init__(self) -> None:
        from navchat.grounding.encoder import SentenceEncoder

        self.inner = SentenceEncoder.shared()
        self.asked: list[str] = []

    def encode(self, texts: list[str]) -> object:
        self.asked.extend(texts)
        return self.inner.encode(texts)


def test_the_bundle_carries_name_embeddings_so_a_query_embeds_only_itself(
    liechtenstein: HierarchicalMap, tmp_path: Path
) -> None:
    import numpy as np

    from navchat.maps.bundle import load_bundle, save_bundle

    stored = liechtenstein.extras["grounding"]
    assert stored["name_vectors"].dtype == np.float16
    assert stored["name_vectors"].shape == (len(stored["names"]), 384)
    out = save_bundle(liechtenstein, tmp_path / "li")
    loaded = load_bundle(out)
    again = loaded.extras["grounding"]
    assert again["names"] == stored["names"]
    assert np.array_equal(again["name_vectors"], stored["name_vectors"])
    enc = _CountingEncoder()
    r = Resolver(loaded, encoder=enc)  # type: ignore[arg-type]
    assert r.ground("vaduz castle").candidates[0].feature.name == "Schloss Vaduz"
    assert r.ground("Triesenbreg").candidates[0].feature.name == "Triesenberg"
    assert set(enc.asked) == {"vaduz castle", "Triesenbreg"}


def test_a_damaged_embedding_file_is_refused(
    liechtenstein: HierarchicalMap, tmp_path: Path
) -> None:
    from navchat.errors import MapError
    from navchat.maps.bundle import load_bundle, save_bundle

    out = save_bundle(liechtenstein, tmp_path / "li")
    f = out / "grounding.name_vectors.npy"
    data = bytearray(f.read_bytes())
    data[-10] ^= 0xFF
    f.write_bytes(bytes(data))
    with pytest.raises(MapError, match=r"checksum mismatch in grounding\.name_vectors\.npy"):
        load_bundle(out)
