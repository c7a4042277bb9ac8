"""Placed expressions ("the school in Lincoln"): the anchor first, then the head near it.

These functions take the resolver (``r``) whose index, vectors and scoring
they share; they live apart so that the resolver stays one screenful of logic.
"""

from __future__ import annotations

import difflib
from dataclasses import replace
from typing import Any

import numpy as np

from navchat.errors import UnknownPlaceError
from navchat.grounding.forms import state_said
from navchat.grounding.matching import name_matches
from navchat.grounding.messages import close_names, no_head_message
from navchat.grounding.relation import PlacedExpression, parse_relation, related_locations
from navchat.grounding.result import Candidate, Grounding, Namesake
from navchat.maps.describe import normalize_name
from navchat.maps.hmap import LEVEL_NAMES, haversine_m

__all__ = ["AMBIGUITY_MARGIN", "KIND_WEIGHT", "ground_placed", "like_a_placed_name"]

# How much a match on the kind of place counts against a match on the name.
KIND_WEIGHT = 0.9
# Candidates this close to the best make the expression ambiguous.
AMBIGUITY_MARGIN = 0.08
# A name with a relation word this similar to the expression keeps it whole.
_PLACED_NAME_SIMILARITY = 0.85
# The least similarity of an anchor ("Lincoln" in "the school in Lincoln").
_ANCHOR_THRESHOLD = 0.7
# At most this many namesakes of an anchor ("Hope Street") place its head.
_MAX_ANCHORS = 10
# At most this many keys are embedded for the head of a placed expression.
_RECALL = 300


def ground_placed(
    r: Any, text: str, placed: PlacedExpression, k: int, threshold: float
) -> Grounding:
    """Ground the anchor, then the head among the locations related to it.

    Raises
    ------
    UnknownPlaceError
        When the anchor matches nothing, or no location in the relation
        matches the head.
    """
    anchors = ground_anchor(r, text, placed, threshold)
    state = state_said(placed.anchor)[1]
    if state and any(c.state for c in anchors):
        # "the school in Scituate, RI": Rhode Island's Scituate only.
        anchors = [c for c in anchors if c.state == state]
        if not anchors:
            msg = f"no {placed.anchor!r} on this map lies in {state} (in {text!r}); check the state"
            raise UnknownPlaceError(msg)
    anchor, a = anchors[0], anchors[0].feature
    allowed: dict[str, set[int]] = {lv: set() for lv in LEVEL_NAMES}
    for other in reversed(anchors):  # the best anchor's relation is the one reported
        f = other.feature
        related, relation = related_locations(r.hmap, placed.relation, f.level, f.index)
        for lv in LEVEL_NAMES:
            allowed[lv].update(related[lv].tolist())
    # Lincoln's own place node is not "a town near Lincoln".
    for lv in LEVEL_NAMES:
        names = r.hmap.level(lv).names
        allowed[lv] = {i for i in allowed[lv] if names[i] != a.name}
    related = {lv: np.asarray(sorted(allowed[lv]), np.int64) for lv in LEVEL_NAMES}
    idx = r.index
    exact = [key for key in idx.exact(placed.head) if r._has_location(key, allowed)]
    category = r._category(placed.head)
    if exact:
        scored = dict.fromkeys(exact, 1.0)
    elif category:
        scored = {key: s for key, s in category.items() if r._has_location(key, allowed)}
    else:
        keys = related_keys(r, placed.head, related, threshold)
        scored = r._similar(placed.head, idx, keys)[0]
    origins = [(c.feature.lat, c.feature.lon) for c in anchors]
    located = r._locate(scored, threshold, allowed, origins=origins)
    if not located:
        msg = no_head_message(r, text, placed, relation, anchor, threshold)
        raise UnknownPlaceError(msg)
    g: Grounding = r._grounding(text, located, k, relation=relation, anchor=anchor)
    namesakes = () if state else anchor_namesakes(r, text, placed, anchors)
    return replace(g, namesakes=namesakes, ambiguous=True) if namesakes else g


def anchor_namesakes(
    r: Any, text: str, placed: PlacedExpression, anchors: list[Candidate]
) -> tuple[Namesake, ...]:
    """The anchor's towns in different states ("the school in Scituate"), nearest first; or ()."""
    if anchors[0].feature.level not in ("city", "neighbourhood"):
        return ()
    by_state: dict[str, Candidate] = {}
    for c in anchors:
        if c.state and c.feature.level == anchors[0].feature.level:
            by_state.setdefault(c.state, c)
    if len(by_state) < 2:
        return ()
    lat, lon = r.hmap.center
    at = text.casefold().rfind(placed.anchor.casefold())
    out = []
    for st, c in by_state.items():
        said = f"{placed.anchor}, {st}"
        expression = text[:at] + said + text[at + len(placed.anchor) :] if at >= 0 else text
        km = float(haversine_m(lat, lon, c.feature.lat, c.feature.lon)) / 1000
        out.append(Namesake(c, st, km, expression))
    return tuple(sorted(out, key=lambda n: (n.km, n.state)))


def like_a_placed_name(r: Any, text: str) -> bool:
    """Whether ``text`` is nearly a map name that itself has a relation word.

    "Made in Itali" means the restaurant "Made in Italy", not a made
    thing in Itali: a typo (spelling ratio) or other words (embedding)
    close enough to such a name keep the expression whole. Such names are
    rare, so this costs an embedding only when the lexical recall finds one.
    """
    idx = r.index
    names = [idx.keys[key][0] for key in idx.recall(text, limit=50)]
    names = [n for n in names if parse_relation(n)]
    if not names:
        return False
    norm = normalize_name(text)
    spelling = max(difflib.SequenceMatcher(None, norm, normalize_name(n)).ratio() for n in names)
    vecs = r.vectors.encode([text, *names])
    meaning = float(np.max(vecs[1:] @ vecs[0]))
    return max(spelling, meaning) >= _PLACED_NAME_SIMILARITY


def ground_anchor(r: Any, text: str, placed: PlacedExpression, threshold: float) -> list[Candidate]:
    """The anchor's best feature, then its namesakes (same name and kind, same level).

    The best is an exact name, else the most similar, towns first; the
    namesakes ("Hope Street" in several towns) place the head as well.
    """
    idx = r.index
    scored, _ = name_matches(idx, placed.anchor)
    scored = scored or r._similar(placed.anchor, idx)[0]
    # An anchor is a place the user names: a loose match ("Italy" for the
    # restaurant "Made in Italy") would place the head somewhere unmeant.
    threshold = max(threshold, _ANCHOR_THRESHOLD)
    located = r._locate(scored, threshold)
    if not located:
        hint = close_names(r.index, placed.anchor)
        msg = (
            f"no place on this map matches {placed.anchor!r} (in {text!r}) with similarity"
            f" >= {threshold:g}{hint} (check the place after {placed.word!r})"
        )
        raise UnknownPlaceError(msg)
    # A town or neighbourhood about as similar as the best wins: one is
    # "in Lincoln" the town rather than "in Lincoln Pond".
    best = located[0][0]
    areas = [c for c in located if c[4] != "landmark" and c[0] >= best - AMBIGUITY_MARGIN]
    s, _, _, key, level, i = (areas or located)[0]
    same = [c[5] for c in located if c[3] == key and c[4] == level and c[5] != i]
    return [r._candidate(s, key, level, j) for j in [i, *same][:_MAX_ANCHORS]]


def related_keys(r: Any, head: str, related: dict[str, Any], threshold: float) -> list[int]:
    """Keys of related locations worth embedding for ``head``.

    The index's lexical recall ranks the whole map, so it is read in full
    and cut to the related keys; keys whose kind is similar enough to the
    head join them, since a town may hold no name sharing a word with it.
    """
    idx = r.index
    mine = set()
    for level, where in related.items():
        keys = r._keys_at(level)[where]
        mine.update(keys[keys >= 0].tolist())
    recalled = [key for key in idx.recall(head, limit=len(idx)) if key in mine][:_RECALL]
    kinds = sorted({idx.keys[key][1] for key in mine})
    if kinds and len(recalled) < _RECALL:
        vecs = r.vectors.encode([head, *kinds])
        near = {
            kd
            for kd, v in zip(kinds, vecs[1:], strict=True)
            if v @ vecs[0] * KIND_WEIGHT >= threshold
        }
        seen = set(recalled)
        extra = sorted(key for key in mine if idx.keys[key][1] in near and key not in seen)
        recalled += extra[: _RECALL - len(recalled)]
    return recalled
