"""Tidying the tagger's spans: one name stays one place, fillers are not places."""

from __future__ import annotations

import re

import pytest

from navchat.nl.spans import tidy_spans
from navchat.nl.training.datagen import generate
from navchat.nl.training.datasets import lang2ltl, paper_tasks, people


def _spans(text: str, *parts: str) -> list[tuple[int, int]]:
    """Character spans of ``parts``, found left to right in ``text``."""
    out, pos = [], 0
    for p in parts:
        m = re.compile(re.escape(p)).search(text, pos)
        assert m is not None, p
        out.append((m.start(), m.end()))
        pos = m.end()
    return out


def _tidy(text: str, *parts: str) -> list[str]:
    return [text[s:e] for s, e in tidy_spans(text, _spans(text, *parts))]


@pytest.mark.parametrize(
    ("text", "parts", "expected"),
    [
        ("go to Elmgrove-Lloyd Brook now", ("Elmgrove", "Lloyd Brook"), ["Elmgrove-Lloyd Brook"]),
        ("visit Whipple Brook", ("Whipple", "Brook"), ["Whipple Brook"]),
        ("visit St. John's Brook", ("St. John's", "Brook"), ["St. John's Brook"]),
        ("reach the second ice rink", ("the", "ice rink"), ["the second ice rink"]),
        ("go to New Braintree", ("New", "Braintree"), ["New Braintree"]),
        ("check the east falmouth fire station", ("the east falmouth", "fire station"),
         ["the east falmouth fire station"]),
        ("go to the school in Lincoln", ("the school", "Lincoln"), ["the school in Lincoln"]),
        ("avoid the pond just north of Foster", ("the pond", "Foster"),
         ["the pond just north of Foster"]),
    ],
)  # fmt: skip
def test_parts_of_one_name_are_joined(text: str, parts: tuple[str, ...], expected: list) -> None:
    assert _tidy(text, *parts) == expected


@pytest.mark.parametrize(
    ("text", "parts"),
    [
        ("go to Manchester Stafford Springs and Auburn", ("Manchester", "Stafford Springs")),
        ("visit the beach the park and the school", ("the beach", "the park")),
        ("go to Pawtucket, then Cumberland", ("Pawtucket", "Cumberland")),
        ("stop in Cranston near Warwick", ("Cranston", "Warwick")),
    ],
)
def test_two_names_stay_two_places(text: str, parts: tuple[str, ...]) -> None:
    assert _tidy(text, *parts) == list(parts)


def test_fillers_and_the_vehicle_are_not_places() -> None:
    text = "Ok Sutton, bring the truck over asap, make tracks for Boston en route"
    got = _tidy(text, "Ok", "Sutton", "the truck", "asap", "tracks", "Boston", "route")
    assert got == ["Sutton", "Boston"]


def test_sentence_punctuation_is_trimmed_but_abbreviations_kept() -> None:
    text = "go to Boston, then Washington St. and stop there."
    assert _tidy(text, "Boston,", "Washington St.") == ["Boston", "Washington St."]
    assert _tidy("pass Route 240 on your way there.", "there.") == []


def test_gold_spans_of_every_dataset_survive_tidying() -> None:
    # The rules must never break a correct reading: every labelled span of the
    # training and evaluation data comes through unchanged.
    rows = generate("train", 1500, 3) + generate("val_family", 500, 3)
    rows += lang2ltl("train", 0) + paper_tasks() + people("dev")
    changed = [
        (r.utterance, r.spans)
        for r in rows
        if tidy_spans(r.utterance, list(r.spans)) != list(r.spans)
    ]
    assert not changed, changed[:3]
