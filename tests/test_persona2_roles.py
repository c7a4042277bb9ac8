"""Negated stays and stops, and "instead of": never read as a place to stay in or go to.

Found with nav-chat plan: "go to Cumberland and don't stop in Pawtucket" was read
F(a) & G(b) ("stay inside Pawtucket"), and from a start in Pawtucket flew 0.3 km
to a Cumberland Farms store inside it; "do not stay in Pawtucket" gave Pawtucket
the role *within*; "go to Lincoln instead of Cumberland" flew via Cumberland.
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
        # unchanged: staying in, a patrol that must not stop, leaving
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
