"""Check sets for grounding: town names as people type them, a map's own names, categories.

:func:`perturbed_names` makes, from the towns of a map, the names people
type for them: a slip of the keyboard, other case, an abbreviation ("W."),
"the town of X", "X, RI", "X town", spaces lost, a compass word left out.
A perturbed name that is itself a name on the map (another place the user
could mean) is left out. :func:`own_names` lists every named neighbourhood
and city once. Each case knows the feature it must ground to first.
"""

from __future__ import annotations

import random
import string
from dataclasses import dataclass

from navchat.grounding.forms import DIRECTIONS, compact
from navchat.maps.hmap import HierarchicalMap
from navchat.maps.normalize import normalize_name
from navchat.maps.states import state_of

__all__ = ["NameCase", "own_names", "perturbed_names"]

_ABBREVIATE = {
    "west": "W.",
    "east": "E.",
    "north": "N.",
    "south": "S.",
    "saint": "St.",
    "mount": "Mt.",
    "fort": "Ft.",
}
_STATES = ("RI", "MA", "CT", "Rhode Island", "Mass.")
# How a place's own state is written after its name ("Foster, RI", "Lincoln, Mass.").
_STATE_FORMS = {
    "RI": ("RI", "Rhode Island"),
    "MA": ("MA", "Mass.", "Massachusetts"),
    "CT": ("CT", "Conn.", "Connecticut"),
}


@dataclass(frozen=True)
class NameCase:
    """One expression and the feature it must ground to first."""

    text: str
    level: str
    index: int
    name: str
    rule: str


def _typo(name: str, rng: random.Random) -> str:
    """One slip: a letter dropped, doubled, replaced, or two letters swapped."""
    spots = [i for i, ch in enumerate(name) if ch.isalpha()]
    i = rng.choice(spots[1:] or spots)
    kind = rng.choice(("drop", "double", "replace", "swap"))
    if kind == "drop":
        return name[:i] + name[i + 1 :]
    if kind == "double":
        return name[:i] + name[i] + name[i:]
    if kind == "replace":
        letter = rng.choice([c for c in string.ascii_lowercase if c != name[i].lower()])
        return name[:i] + letter + name[i + 1 :]
    j = i + 1 if i + 1 < len(name) and name[i + 1].isalpha() else i - 1
    a, b = sorted((i, j))
    return name[:a] + name[b] + name[a] + name[b + 1 :]


def _forms(name: str, rng: random.Random, state: str = "") -> list[tuple[str, str]]:
    words = name.split()
    out = [("lower case", name.lower()), ("upper case", name.upper())]
    if len(compact(name)) >= 5:
        out.append(("typo", _typo(name, rng)))
        out.append(("typo, lower case", _typo(name, rng).lower()))
    if any(w.lower() in _ABBREVIATE for w in words):
        out.append(("abbreviation", " ".join(_ABBREVIATE.get(w.lower(), w) for w in words)))
    out.append(("town of", rng.choice(("the town of ", "town of ", "the city of ")) + name))
    # The place's own state where the map records it (another state names another place).
    states = _STATE_FORMS.get(state, _STATES)
    out.append(("state", f"{name}{rng.choice((', ', ' '))}{rng.choice(states)}"))
    out.append(("town after", f"{name} {rng.choice(('town', 'city'))}"))
    if len(words) > 1:
        out.append(("no spaces", "".join(words).lower()))
    if len(words) > 1 and words[0].lower() in DIRECTIONS:
        out.append(("no compass word", " ".join(words[1:])))
    return out


def perturbed_names(hmap: HierarchicalMap, level: str = "city", seed: int = 0) -> list[NameCase]:
    """Perturbed forms of every distinct name of ``level`` (see the module docstring)."""
    rng = random.Random(seed)
    lv = hmap.level(level)
    taken = {normalize_name(n) for other in ("landmark", "neighbourhood", "city")
             for n in hmap.level(other).names}  # fmt: skip
    first: dict[str, int] = {}
    for i, name in enumerate(lv.names):
        if name and lv.names.count(name) == 1:
            first.setdefault(name, i)
    stems: dict[str, int] = {}
    for name in first:
        words = normalize_name(name).split()
        if len(words) > 1 and words[0] in DIRECTIONS:
            stems[" ".join(words[1:])] = stems.get(" ".join(words[1:]), 0) + 1
    cases = []
    for name, i in sorted(first.items()):
        for rule, text in _forms(name, rng, state_of(hmap, level, i)):
            norm = normalize_name(text)
            if norm != normalize_name(name) and (norm in taken or stems.get(norm, 0) > 1):
                # Another place is called that, or it is short for several
                # ("Kingstown"): the user may mean another.
                continue
            cases.append(NameCase(text, level, i, name, rule))
    return cases


def own_names(hmap: HierarchicalMap) -> list[NameCase]:
    """Every neighbourhood and city name that no other neighbourhood or city shares."""
    cases = []
    counts: dict[str, int] = {}
    for level in ("neighbourhood", "city"):
        for name in hmap.level(level).names:
            counts[normalize_name(name)] = counts.get(normalize_name(name), 0) + 1
    for level in ("neighbourhood", "city"):
        lv = hmap.level(level)
        for i, name in enumerate(lv.names):
            if name and counts[normalize_name(name)] == 1:
                cases.append(NameCase(name, level, i, name, "own name"))
    return cases
