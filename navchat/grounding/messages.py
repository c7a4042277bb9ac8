"""What grounding says when it is unsure: look-alikes, unknown places, missing heads.

Kept apart from :mod:`navchat.grounding.resolver` so that the resolver stays
about ranking; each function reads the resolver's map and index.
"""

from __future__ import annotations

import difflib
from typing import Any

from navchat.grounding.categories import kind_said
from navchat.grounding.index import GroundingIndex
from navchat.grounding.matching import is_name_like
from navchat.grounding.relation import PlacedExpression, nearest_to_anchor
from navchat.grounding.result import Candidate
from navchat.maps.describe import normalize_name
from navchat.maps.hmap import haversine_m

__all__ = ["approximate_reason", "close_names", "no_head_message", "unknown_message"]

# How a key matched by meaning (the resolver's ways after "typo").
_MEANING_WAYS = ("name", "kind", "both")


def approximate_reason(
    r: Any,
    text: str,
    best: tuple[Any, ...],
    via: dict[int, str],
    origin: tuple[float, float] | None,
) -> str:
    """Why the best match is only a look-alike of ``text``, or "" when it is the name said.

    A name matched exactly, by a typed form or by a typo is the name
    said, and so is one whose name and kind hold every word said.
    """
    key, level, i = best[3], best[4], best[5]
    name, kind = r.index.keys[key]
    said = kind_said(text)
    named_exactly = via.get(key) in {"exact", "form", "short form", "category"}
    if said and kind != said and not named_exactly:
        # "the hospital" on a map without one: an animal hospital is not it.
        missing = f"no {said}"
    elif via.get(key) not in _MEANING_WAYS or is_name_like(text, name, kind):
        return ""
    else:
        missing = f"no {text!r}"
    where = f"{r._context(level, i)}"
    lv = r.hmap.level(level)
    lat, lon = origin or r.hmap.center
    d = float(haversine_m(lat, lon, lv.lat[i], lv.lon[i])) / 1000
    start = "the start" if origin is not None else "the map's centre"
    return (
        f"{missing} on this map; nearest name: {name} ({kind})"
        f"{', ' + where if where else ''}, {d:.1f} km from {start}"
    )


def no_head_message(
    r: Any,
    text: str,
    placed: PlacedExpression,
    relation: str,
    anchor: Candidate,
    threshold: float,
) -> str:
    """Say what the head matches elsewhere, and how far from the anchor the nearest is."""
    a = anchor.feature
    idx = r.index
    exact = idx.exact(placed.head)
    scored = dict.fromkeys(exact, 1.0) if exact else r._similar(placed.head, idx)[0]
    located = r._locate(scored, threshold)
    where = f"{relation} {a.name}"
    if not located:
        return (
            f"no place {where} matches {placed.head!r}, nor anywhere on this map"
            f" (in {text!r}); name the place another way"
        )
    kind = idx.keys[located[0][3]][1]
    d, level, i = nearest_to_anchor(
        r.hmap, a.level, a.index, [(c[4], c[5]) for c in located[:1000]]
    )
    if d == 0:
        off = "inside"
    else:
        off = f"{d / 1000:.1f} km {'outside' if relation == 'in' else 'from'}"
    return (
        f"no {kind}-like place {where} matches {placed.head!r}"
        f" (nearest: {r.hmap.level(level).names[i]}, {off} {a.name})"
    )


def close_names(idx: GroundingIndex, text: str) -> str:
    """``; did you mean 'Royville', 'Bayville'?``: names as the map writes them, or ""."""
    close = difflib.get_close_matches(
        normalize_name(text), list(idx.by_exact_name), n=3, cutoff=0.6
    )
    # The index keys are case-folded; a person retypes the name as the map spells it.
    shown = [idx.keys[idx.exact(c)[0]][0] for c in close]
    return f"; did you mean {', '.join(repr(c) for c in shown)}?" if shown else ""


def unknown_message(idx: GroundingIndex, text: str, threshold: float) -> str:
    return (
        f"no place on this map matches {text!r} with similarity >= {threshold:g}"
        f"{close_names(idx, text)} (lower --threshold or use another name)"
    )
