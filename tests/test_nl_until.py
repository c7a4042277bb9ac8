"""'Avoid X until Y': a reading that ends the avoiding at another place is not flown."""

from __future__ import annotations

import pytest
from nl_cues import roles_and_cues

from navchat.errors import AmbiguousReadingError
from navchat.ltl.formula import parse, to_str
from navchat.nl.order import order_disagreements
from navchat.nl.translate import Translator, default_model_path
from navchat.nl.until import until_reading
from navchat.nl.words import say


@pytest.mark.parametrize(
    ("text", "places", "pairs"),
    [
        ("go to Warren and avoid Pawtucket until you reach Cumberland",
         ["Warren", "Pawtucket", "Cumberland"], {("p2", "p3")}),
        ("go to Lincoln avoiding Pawtucket until reaching Cumberland",
         ["Lincoln", "Pawtucket", "Cumberland"], {("p2", "p3")}),
        ("stay out of Pawtucket and Central Falls till you get to Cumberland, then Warren",
         ["Pawtucket", "Central Falls", "Cumberland", "Warren"], {("p1", "p3"), ("p2", "p3")}),
        # "pass" ends it too: read as "until you reach", it was flown avoiding only until Warwick
        ("go to Warwick while staying out of Cranston until you pass West Warwick",
         ["Warwick", "Cranston", "West Warwick"], {("p2", "p3")}),
        ("keep out of Pawtucket till crossing into Cumberland, then Warren",
         ["Pawtucket", "Cumberland", "Warren"], {("p1", "p2")}),
        # no until between them: nothing to hold
        ("avoid Pawtucket, go to Cumberland and then Warren",
         ["Pawtucket", "Cumberland", "Warren"], set()),
        ("go to Warren until you reach Cumberland", ["Warren", "Cumberland"], set()),
    ],
)  # fmt: skip
def test_the_place_that_ends_an_avoiding_comes_from_the_words(
    text: str, places: list[str], pairs: set[tuple[str, str]]
) -> None:
    _, cues = roles_and_cues(text, places)
    assert cues.until == pairs


def test_a_reading_that_ends_the_avoiding_elsewhere_disagrees() -> None:
    roles, cues = roles_and_cues("go to Warren and avoid Pawtucket until you reach Cumberland",
                        ["Warren", "Pawtucket", "Cumberland"])  # fmt: skip
    # the model's misreading: Pawtucket avoided only until Warren, then Cumberland
    assert order_disagreements(parse("(!p2 U p1) & F(p1 & F(p3))"), cues)
    assert not order_disagreements(parse("(!p2 U p3) & F(p1)"), cues)
    # avoiding it throughout keeps out longer than asked, never less
    assert not order_disagreements(parse("F(p1) & F(p3) & G(!p2)"), cues)
    built = until_reading(roles, cues.until)
    assert built is not None and to_str(built) == "(!p2 U p3) & F(p1)"
    words = say(built, {"p1": "Warren", "p2": "Pawtucket", "p3": "Cumberland"})
    assert words == "go to Warren; avoid Pawtucket until you reach Cumberland"


@pytest.mark.skipif(
    not (default_model_path() / "model.safetensors").is_file(), reason="no shipped model"
)
def test_the_misread_command_is_asked_about_with_its_reading_first() -> None:
    # the model reads it (confidence 0.998) as avoiding Pawtucket only until Warren, a route
    # that may cross Pawtucket on the way to Cumberland: it must ask, not fly
    with pytest.raises(AmbiguousReadingError) as info:
        Translator.load().translate("go to Warren and avoid Pawtucket until you reach Cumberland")
    first, second = info.value.candidates[:2]
    assert first["words"] == "go to Warren; avoid Pawtucket until you reach Cumberland"
    # the model's own reading is still offered, marked as what the words rule out
    assert second["words"].startswith("avoid Pawtucket until you reach Warren")
    assert second["fits_words"] is False and "fits_words" not in first
    assert "Warren, then Cumberland (though your words say otherwise)?" in info.value.message


@pytest.mark.skipif(
    not (default_model_path() / "model.safetensors").is_file(), reason="no shipped model"
)
def test_until_you_pass_it_is_asked_about_like_until_you_reach_it() -> None:
    # flown avoiding Cranston only until Warwick, then on to West Warwick
    with pytest.raises(AmbiguousReadingError) as info:
        Translator.load().translate(
            "go to Warwick while staying out of Cranston until you pass West Warwick"
        )
    first = info.value.candidates[0]
    assert first["words"] == "go to Warwick; avoid Cranston until you reach West Warwick"
