"""Binding propositions to map features by name or OSM reference (``--bind a=NAME``).

A name matches when it is equal after normalisation
(:func:`navchat.maps.normalize.normalize_name`, the key grounding matches by too);
a name with its state ("Scituate, RI") matches that state's places only.
The highest level with a match wins (city, then neighbourhood, then
landmark), and every feature of that level with the name is bound, so "a" is
true in any of them.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Mapping, Sequence

import numpy as np

from navchat.errors import BadInputError, UnknownPlaceError
from navchat.maps.hmap import LEVEL_NAMES, OSM_TYPES, Feature, HierarchicalMap
from navchat.maps.indexes import NameIndex, name_index
from navchat.maps.normalize import normalize_name
from navchat.maps.states import state_of, state_said
from navchat.textcheck import check_text

__all__ = ["resolve", "resolve_bindings"]

_REF = re.compile(r"^osm:(node|way|relation)/(-?\d+)$")


def _index(hmap: HierarchicalMap, rank: int) -> NameIndex:
    """The map's index of normalised names at one level (stored with the map)."""
    return name_index(hmap.levels[LEVEL_NAMES[rank]])


def _display(hmap: HierarchicalMap, hit: tuple[int, int]) -> str:
    return hmap.levels[LEVEL_NAMES[hit[0]]].names[hit[1]]


def resolve(hmap: HierarchicalMap, text: str) -> list[Feature]:
    """The features a name or ``osm:TYPE/ID`` reference stands for.

    Raises
    ------
    BadInputError
        When the name is empty, too long or holds control characters.
    UnknownPlaceError
        When nothing matches; the message suggests close names.
    """
    text = check_text(text, "place name", 300)
    m = _REF.match(text)
    if m is not None:
        code, osm_id = OSM_TYPES.index(m.group(1)), int(m.group(2))
        found: list[Feature] = []
        for level in reversed(LEVEL_NAMES):
            lv = hmap.levels[level]
            hits = np.flatnonzero((lv.osm_type == code) & (lv.osm_id == osm_id))
            found += [lv.feature(int(i)) for i in hits]
        if not found:
            msg = f"no feature {text.strip()} on this map; check the type and id (osm:relation/123)"
            raise UnknownPlaceError(msg)
        return found
    key = normalize_name(text)
    for rank in reversed(range(len(LEVEL_NAMES))):  # highest level first
        named = _index(hmap, rank).get(key) if key else None
        if named:
            return [hmap.feature(LEVEL_NAMES[rank], i) for i in named]
    base, state = state_said(text)
    for rank in reversed(range(len(LEVEL_NAMES))) if state else ():
        # "Scituate, RI": Rhode Island's Scituate only.
        level = LEVEL_NAMES[rank]
        same_name = _index(hmap, rank).get(base) or []
        chosen = [i for i in same_name if state_of(hmap, level, i) == state]
        if chosen:
            return [hmap.feature(level, i) for i in chosen]
    every: dict[str, tuple[int, int]] = {}
    for r in range(len(LEVEL_NAMES)):
        index = _index(hmap, r)
        every.update((key, (r, index.first(k))) for k, key in enumerate(index.keys))
    close = difflib.get_close_matches(key, every.keys(), n=3, cutoff=0.75)
    shown = [_display(hmap, every[c]) for c in close]
    hint = f"; did you mean {', '.join(repr(c) for c in shown)}?" if close else ""
    msg = f"no place called {text.strip()!r} on this map{hint}"
    raise UnknownPlaceError(msg)


def resolve_bindings(
    hmap: HierarchicalMap, bindings: Mapping[str, str | Feature | Sequence[Feature]]
) -> dict[str, list[Feature]]:
    """Resolve every binding; features given directly are kept as they are.

    Raises
    ------
    UnknownPlaceError
        When a name or reference matches nothing.
    BadInputError
        When a binding is none of a name, a reference or features.
    """
    out: dict[str, list[Feature]] = {}
    for prop, value in bindings.items():
        if isinstance(value, str):
            out[prop] = resolve(hmap, value)
        elif isinstance(value, Feature):
            out[prop] = [value]
        else:
            given = value if isinstance(value, Sequence) else [value]
            feats = [f for f in given if isinstance(f, Feature)]
            if not isinstance(value, Sequence) or len(feats) != len(given):
                msg = (
                    f"proposition {prop!r} is bound to {value!r}; bind it to a place name, "
                    "an osm:TYPE/ID reference or map features"
                )
                raise BadInputError(msg)
            out[prop] = feats
            if not out[prop]:
                msg = f"proposition {prop!r} is bound to no feature; bind it to a place"
                raise UnknownPlaceError(msg)
    return out
