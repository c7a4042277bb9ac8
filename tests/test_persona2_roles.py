"""Negated stays, stops and ways, "instead of", "should not be entered": never a place to go.

Found with nav-chat plan: "go to Cumberland and don't stop in Pawtucket" was read
F(a) & G(b) ("stay inside Pawtucket"), and from a start in Pawtucket flew 0.3 km
to a Cumberland Farms store inside it; "do not stay in Pawtucket" gave Pawtucket
the role *within*; "go to Lincoln instead of Cumberland" flew via Cumberland.
"go to Cumberland, and Pawtucket should not be entered" asked "did you mean (1) go
to Cumberland and Pawtucket or (2) go to Cumberland; stay inside Pawtucket?", and
"not by way of Pawtucket" offered "go to Pawtucket, then Cumberland" as what the
words say: either answer flew into Pawtucket.
"""

from __future__ import annotations

import pytest

from navchat.errors import AmbiguousReadingError
from navchat.ltl.formula import parse
from navchat.ltl.occurrences import occurrences
from navchat.nl.roles import read_roles


def _roles(text: str, places: list[str]) -> tuple[str, ...]:
    spans = [(text.index(p), text.index(p) + len(p)) for p in places]
    return read_roles(text, spans).roles


@pytest.mark.parametrize(
    ("text", "places", "roles"),
    [
        ("go to Cumberland and don't stop in Pawtucket", ["Cumberland", "Pawtucket"],
         ("goal", "avoid")),
        ("go to Cumberland and do not stay in Pawtucket", ["Cumberland", "Pawtucket"],
         ("goal", "avoid")),
        ("never land at Foster but go to Scituate", ["Foster", "Scituate"], ("avoid", "goal")),
        ("go to Lincoln instead of Cumberland", ["Lincoln", "Cumberland"], ("goal", "avoid")),
        ("instead of going to Cumberland, go to Lincoln", ["Cumberland", "Lincoln"],
         ("avoid", "goal")),
        ("head to Warren rather than Bristol", ["Warren", "Bristol"], ("goal", "avoid")),
        # words after the place, and negated "by way of" / "through"
        ("go to Cumberland, and Pawtucket should not be entered", ["Cumberland", "Pawtucket"],
         ("goal", "avoid")),
        ("go to Cumberland and Pawtucket isn't allowed", ["Cumberland", "Pawtucket"],
         ("goal", "avoid")),
        ("go to Cumberland, Pawtucket excluded", ["Cumberland", "Pawtucket"], ("goal", "avoid")),
        ("go to Cumberland, but not by way of Pawtucket", ["Cumberland", "Pawtucket"],
         ("goal", "avoid")),
        ("go to Cumberland except through Pawtucket", ["Cumberland", "Pawtucket"],
         ("goal", "avoid")),
        ("go to Cumberland, no detours through Pawtucket", ["Cumberland", "Pawtucket"],
         ("goal", "avoid")),
        # unchanged: a way to go, a place allowed, staying in, a patrol, leaving
        ("go to Cumberland by way of Pawtucket", ["Cumberland", "Pawtucket"], ("goal", "through")),
        ("Pawtucket is allowed, go to Cumberland", ["Pawtucket", "Cumberland"],
         ("unknown", "goal")),
        ("stay in Providence and visit the hospital", ["Providence", "the hospital"],
         ("within", "goal")),
        ("do not stop visiting Lincoln", ["Lincoln"], ("goal",)),
        ("don't leave Smithfield and find a church", ["Smithfield", "a church"],
         ("within", "goal")),
    ],
)  # fmt: skip
def test_roles_of_negated_stays_and_instead(
    text: str, places: list[str], roles: tuple[str, ...]
) -> None:
    assert _roles(text, places) == roles


@pytest.mark.parametrize(
    ("text", "refused"),
    [
        ("go to Cumberland and don't stop in Pawtucket", "Pawtucket"),
        ("go to Cumberland and do not stay in Pawtucket", "Pawtucket"),
        ("go to Lincoln instead of Cumberland", "Cumberland"),
        ("go to Cumberland, and Pawtucket should not be entered", "Pawtucket"),
        ("go to Cumberland but never by way of Pawtucket", "Pawtucket"),
    ],
)
def test_no_reading_stays_in_or_visits_the_place_refused(text: str, refused: str) -> None:
    from navchat.nl.translate import default_translator

    try:
        t = default_translator().translate(text)
        lifted, props = t.lifted, dict(t.propositions)
    except AmbiguousReadingError as err:  # asked: the first option is the one the words give
        first = err.candidates[0]
        lifted, props = str(first["lifted"]), dict(first["propositions"])  # type: ignore[call-overload]
    letter = next(p for p, e in props.items() if e == refused)
    pos, neg, _, _ = occurrences(parse(lifted))[letter]
    assert neg and not pos, lifted
