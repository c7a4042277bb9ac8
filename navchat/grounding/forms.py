"""The forms people type a place name in: abbreviations, "the town of X", "X, RI", glued words.

A name typed as "W. Warwick", "the town of Lincoln", "Cumberland, RI",
"Lincoln town" or "eastgreenwich" means one map name. :func:`name_forms`
rewrites an expression into the normalised forms it may stand for, and
:func:`compact` drops everything but letters and digits, so that a name with
its spaces lost ("eastgreenwich") meets the map's ("East Greenwich").
:func:`without_direction` strips a leading compass word, so that a map name
("North Smithfield") can be found by the short form a user types for it when
no place carries the short form itself.

Examples
--------
>>> name_forms("W. Warwick")
['w. warwick', 'w warwick', 'west warwick']
>>> name_forms("the Town of Lincoln, RI")
['town of lincoln, ri', 'lincoln', 'town of lincoln ri']
>>> compact("East-Greenwich")
'eastgreenwich'
>>> without_direction("north smithfield")
'smithfield'
"""

from __future__ import annotations

import re

from navchat.maps.normalize import compact_name, normalize_name
from navchat.maps.states import state_said

__all__ = ["DIRECTIONS", "compact", "name_forms", "state_said", "without_direction"]

DIRECTIONS = ("north", "south", "east", "west", "northeast", "northwest", "southeast", "southwest")

# Abbreviations as a word of a name; "st" is Saint before a name and Street after one.
_ABBREVIATIONS = {
    "n": "north",
    "s": "south",
    "e": "east",
    "w": "west",
    "ne": "northeast",
    "nw": "northwest",
    "se": "southeast",
    "sw": "southwest",
    "mt": "mount",
    "ft": "fort",
    "pt": "point",
    "pk": "park",
    "ctr": "center",
    "jct": "junction",
    "hts": "heights",
    "ave": "avenue",
    "rd": "road",
    "sq": "square",
    "lk": "lake",
    "pd": "pond",
    "res": "reservoir",
    "sf": "state forest",
    "sp": "state park",
}
_STATES = (
    "ri", "r i", "rhode island", "ma", "m a", "mass", "massachusetts", "ct", "c t", "conn",
    "connecticut", "usa", "us", "united states",
)  # fmt: skip
_PREFIX = re.compile(
    r"^(?:(?:the|a)\s+)?(?:city|town|village|township|municipality|borough|hamlet)\s+of\s+"
)
_SUFFIX = re.compile(r"\s+(?:city|town|village|township|center|centre|proper)$")
_STATE = re.compile(r"\s*,?\s+(?:" + "|".join(re.escape(s) for s in _STATES) + r")$")
_NON_WORD = re.compile(r"[\W_]+", re.UNICODE)
_APOSTROPHE = re.compile(r"['\u2019]")


def compact(text: str) -> str:
    """The normalised name with every space, dot, dash and apostrophe removed."""
    return compact_name(text)


def without_direction(name: str) -> str:
    """A normalised name without its leading compass word ("" when it has none)."""
    first, _, rest = name.partition(" ")
    return rest if first in DIRECTIONS and rest else ""


def _expand(words: list[str]) -> str:
    out = []
    for i, w in enumerate(words):
        if w == "st":
            # "St. Mary's" is Saint Mary's; "Hope St." is Hope Street.
            out.append("saint" if i == 0 else "street")
        else:
            out.append(_ABBREVIATIONS.get(w, w) if len(words) > 1 else w)
    return " ".join(out)


def name_forms(text: str) -> list[str]:
    """The normalised forms ``text`` may be typed for, the text's own first.

    Rules, applied together: a state after the name ("X, RI", "X MA") and a
    leading "the city/town/village of" or trailing "town"/"city"/"village"
    are dropped; abbreviated words are spelt out ("W." → west, "Mt." →
    mount, "Ft." → fort, "St." → saint first, street last).
    """
    norm = normalize_name(text)
    forms = [norm]
    # Least rewritten first: "the town of Mansfield City" is Mansfield City.
    core = _PREFIX.sub("", _STATE.sub("", norm))
    for base in (core, _SUFFIX.sub("", core) or core, norm):
        # "Mary's" is one word, not "Mary" and an "s" to spell out as south.
        words = _NON_WORD.sub(" ", _APOSTROPHE.sub("", base)).split()
        for form in (" ".join(words), _expand(words)):
            if form and form not in forms:
                forms.append(form)
    return forms
