"""The chat's question about a place named in two states, and how an answer picks one.

"go to Scituate" on the Providence twin names Scituate, RI and Scituate, MA.
The chat asks "Did you mean (1) Scituate, RI (19 km) or (2) Scituate, MA
(70 km)?" and plans the one the operator picks, by its number or its state
("2", "the first one", "MA", "Scituate, Massachusetts").
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import TYPE_CHECKING

from navchat.errors import AmbiguousPlaceError
from navchat.grounding.forms import state_said
from navchat.grounding.namesakes import check_namesakes, question
from navchat.ltl.formula import parse
from navchat.nl.translation import options_in_words

if TYPE_CHECKING:
    from navchat.grounding.result import Grounding
    from navchat.nl.translate import Translation

__all__ = ["namesake_question", "open_question", "pick_namesake", "read_choice"]

_ORDINALS = {"first": 0, "second": 1, "third": 2, "one": 0, "two": 1, "three": 2}


def read_choice(text: str, n: int) -> int | None:
    """The option (0-based) an answer such as "2", "(1)", "the first one" picks, or None."""
    low = text.lower().strip(" .!")
    m = re.fullmatch(r"(?:option\s+|number\s+|yes,?\s+)?\(?([1-9])\)?", low)
    if m is not None:
        k = int(m.group(1)) - 1
        return k if k < n else None
    m = re.fullmatch(r"(?:yes,?\s+)?(?:the\s+)?(first|second|third|one|two|three)(?:\s+one)?", low)
    if m is not None and _ORDINALS[m.group(1)] < n:
        return _ORDINALS[m.group(1)]
    return None


def namesake_question(
    translation: Translation, groundings: Mapping[str, Grounding]
) -> tuple[str, str] | None:
    """``(letter, question)`` when a place to visit names towns in two states, else None."""
    try:
        check_namesakes(parse(translation.lifted), groundings)
    except AmbiguousPlaceError as err:
        g = groundings[err.letter]
        numbers = " or ".join(str(i) for i in range(1, len(g.namesakes) + 1))
        return err.letter, f"{question(g)} Say {numbers}, or name the state."
    return None


def pick_namesake(text: str, grounding: Grounding) -> str | None:
    """The expression of the namesake an answer picks ("Scituate, RI"), or None."""
    k = read_choice(text, len(grounding.namesakes))
    if k is None:
        # "MA", "Massachusetts", "Scituate, MA": the state said picks the namesake.
        _, state = state_said(f"it {text.strip(' .!')}")
        k = next((i for i, n in enumerate(grounding.namesakes) if n.state == state), None)
    return None if k is None else grounding.namesakes[k].expression


def open_question(
    asking: tuple[str, tuple[dict[str, object], ...]] | None,
    choosing: tuple[str, Translation, dict[str, Grounding], str] | None,
) -> str:
    """The chat's open question, said again ("(Still asking: did you mean ...?)"), or ""."""
    if choosing is not None:
        return f"(Still asking: {question(choosing[2][choosing[3]])} Say its number.)"
    if asking is not None:
        return f"(Still asking: did you mean {options_in_words(asking[1])}? Say its number.)"
    return ""
