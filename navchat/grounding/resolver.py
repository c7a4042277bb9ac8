"""Ground a referring expression to ranked map features across the three levels.

The resolver follows Berg et al.'s landmark resolution, adapted to the
hierarchy: an expression is compared with the names (and the kinds) of the
map's locations by sentence-embedding cosine similarity; the level of the
best match becomes the proposition's level, and up to ``k`` features of that
level above the similarity threshold are its groundings. An exact name match
(after normalisation) beats every similarity, so "Boston" is the city and
not "Boston Street".

An expression that is no name but places a description by another place
("the school in Lincoln", "the pond near Cumberland") is grounded in two
steps: the anchor first (preferring a city or neighbourhood), then the head
only among the locations in that relation to the anchor's best feature or its
namesakes (see :mod:`navchat.grounding.relation`).
"""

from __future__ import annotations

import difflib
import weakref
from typing import TYPE_CHECKING, Any

import numpy as np

from navchat.errors import BadInputError, UnknownPlaceError
from navchat.grounding.categories import category_kinds
from navchat.grounding.describe import normalize_name
from navchat.grounding.index import GroundingIndex
from navchat.grounding.matching import name_matches, typo_matches, word_matches
from navchat.grounding.messages import (
    approximate_reason,
    close_names,
    no_head_message,
    unknown_message,
)
from navchat.grounding.relation import (
    PlacedExpression,
    parse_relation,
    related_locations,
)
from navchat.grounding.result import Candidate, Grounding
from navchat.grounding.vectors import KeyVectors, normalized
from navchat.maps.hmap import LEVEL_NAMES, HierarchicalMap, haversine_m

if TYPE_CHECKING:
    from navchat.grounding.encoder import SentenceEncoder

__all__ = ["Candidate", "Grounding", "Resolver", "ground_expression"]

DEFAULT_K = 5
DEFAULT_THRESHOLD = 0.55
# How much a match on the kind of place counts against a match on the name.
_KIND_WEIGHT = 0.9
# Candidates this close to the best make the expression ambiguous.
_AMBIGUITY_MARGIN = 0.08
# Higher levels win ties: "Providence" the city before a shop of that name.
_LEVEL_RANK = {"city": 0, "neighbourhood": 1, "landmark": 2}
# A name with a relation word this similar to the expression keeps it whole.
_PLACED_NAME_SIMILARITY = 0.85
# The least similarity of an anchor ("Lincoln" in "the school in Lincoln").
_ANCHOR_THRESHOLD = 0.7
# At most this many namesakes of an anchor ("Hope Street") place its head.
_MAX_ANCHORS = 10
# At most this many keys are embedded for the head of a placed expression.
_RECALL = 300

# How a key matched, by the row of the best score in Resolver._similar.
_WAYS = ("typo", "name", "kind", "both")
# (score, level rank, tie-break distance, key, level, index): one located match.
_Located = tuple[float, int, float, int, str, int]


class Resolver:
    """Grounds expressions on one map; builds its index on first use."""

    def __init__(self, hmap: HierarchicalMap, encoder: SentenceEncoder | None = None) -> None:
        self.hmap = hmap
        self._encoder = encoder
        self._index: GroundingIndex | None = None
        self._vectors: KeyVectors | None = None
        self._key_of: dict[str, np.ndarray[Any, np.dtype[np.int64]]] | None = None

    @property
    def index(self) -> GroundingIndex:
        """The map's lexical index (built once)."""
        if self._index is None:
            self._index = GroundingIndex.build(self.hmap)
        return self._index

    @property
    def vectors(self) -> KeyVectors:
        """Embeddings of the map's names and kinds (stored at build, else made on demand)."""
        if self._vectors is None:
            self._vectors = KeyVectors(self.hmap.extras.get("grounding"), self._encoder)
        return self._vectors

    def ground(
        self,
        expression: str,
        k: int = DEFAULT_K,
        threshold: float = DEFAULT_THRESHOLD,
        near: tuple[float, float] | None = None,
    ) -> Grounding:
        """Ground ``expression`` to at most ``k`` features scoring at least ``threshold``.

        Features that match equally well are ranked nearest to ``near``
        (lat, lon; the map's centre by default) first.

        Raises
        ------
        BadInputError
            When the expression is empty, ``k < 1`` or the threshold is outside [0, 1].
        UnknownPlaceError
            When nothing on the map scores at least ``threshold``; the message
            suggests close names.
        """
        text = " ".join(expression.split())
        if not normalize_name(text):
            msg = "the place expression is empty: name a place, e.g. 'Boston' or 'the state forest'"
            raise BadInputError(msg)
        if k < 1:
            msg = f"k must be at least 1, got {k}"
            raise BadInputError(msg)
        if not 0.0 <= threshold <= 1.0:
            msg = f"the similarity threshold must lie in [0, 1], got {threshold}"
            raise BadInputError(msg)
        idx = self.index
        scored, how = name_matches(idx, text)
        via: dict[int, str] = dict.fromkeys(scored, how)
        if not scored:
            placed = parse_relation(text, is_name=lambda t: bool(name_matches(idx, t)[0]))
            if placed is not None and not self._like_a_placed_name(text):
                return self._ground_placed(text, placed, k, threshold)
            scored = self._category(text)
            via = dict.fromkeys(scored, "category")
            if not scored:
                scored, via = self._similar(text, idx)
        origin = self.hmap.center if near is None else near
        located = self._locate(scored, threshold, origins=[origin])
        if not located:
            raise UnknownPlaceError(unknown_message(self.index, text, threshold))
        return self._grounding(text, located, k, via=via, origin=near)

    def _locate(
        self,
        scored: dict[int, float],
        threshold: float,
        allowed: dict[str, set[int]] | None = None,
        origins: list[tuple[float, float]] | None = None,
    ) -> list[_Located]:
        """The locations of the keys scoring at least ``threshold``, best first.

        ``allowed`` keeps only those locations; ``origins`` (lat, lon) break
        score ties by distance from the nearest of them.
        """
        located = [
            (score, _LEVEL_RANK[level], 0.0, key, level, i)
            for key, score in scored.items()
            if score >= threshold
            for level, i in self.index.entries[key]
            if allowed is None or i in allowed[level]
        ]
        if origins:
            located = self._with_distances(located, origins)
        located.sort(key=lambda c: (-c[0], c[1], c[2], c[3], c[5]))
        return located

    def _with_distances(
        self, located: list[_Located], origins: list[tuple[float, float]]
    ) -> list[_Located]:
        """``located`` with each tie-break distance set, one array op per level."""
        lat0, lon0 = np.asarray(origins, np.float64).T
        out: list[_Located] = []
        for level in LEVEL_NAMES:
            mine = [c for c in located if c[4] == level]
            if not mine:
                continue
            lv = self.hmap.level(level)
            i = np.asarray([c[5] for c in mine], np.int64)
            d = haversine_m(lat0[:, None], lon0[:, None], lv.lat[i][None, :], lv.lon[i][None, :])
            near = d.min(axis=0).tolist()
            out.extend(
                (s, r, dist, key, lv_, j)
                for (s, r, _, key, lv_, j), dist in zip(mine, near, strict=True)
            )
        return out

    def _candidate(self, score: float, key: int, level: str, index: int) -> Candidate:
        return Candidate(
            self.hmap.feature(level, index),
            score,
            self.index.keys[key][1],
            self._context(level, index),
        )

    def _grounding(
        self,
        text: str,
        located: list[_Located],
        k: int,
        via: dict[int, str] | None = None,
        origin: tuple[float, float] | None = None,
        **placed: Any,
    ) -> Grounding:
        level = located[0][4]
        top = [c for c in located if c[4] == level][:k]
        candidates = tuple(self._candidate(c[0], c[3], level, c[5]) for c in top)
        ambiguous = len(top) > 1 and top[1][0] >= top[0][0] - _AMBIGUITY_MARGIN
        matched = sum(c[4] == level for c in located) if placed else 0
        reason = "" if via is None else approximate_reason(self, text, located[0], via, origin)
        return Grounding(
            text,
            level,
            candidates,
            ambiguous,
            matched=matched,
            approximate=bool(reason),
            reason=reason,
            **placed,
        )

    def _ground_placed(
        self, text: str, placed: PlacedExpression, k: int, threshold: float
    ) -> Grounding:
        """Ground the anchor, then the head among the locations related to it.

        Raises
        ------
        UnknownPlaceError
            When the anchor matches nothing, or no location in the relation
            matches the head.
        """
        anchors = self._ground_anchor(text, placed, threshold)
        anchor, a = anchors[0], anchors[0].feature
        allowed: dict[str, set[int]] = {lv: set() for lv in LEVEL_NAMES}
        for other in reversed(anchors):  # the best anchor's relation is the one reported
            f = other.feature
            related, relation = related_locations(self.hmap, placed.relation, f.level, f.index)
            for lv in LEVEL_NAMES:
                allowed[lv].update(related[lv].tolist())
        # Lincoln's own place node is not "a town near Lincoln".
        for lv in LEVEL_NAMES:
            names = self.hmap.level(lv).names
            allowed[lv] = {i for i in allowed[lv] if names[i] != a.name}
        related = {lv: np.asarray(sorted(allowed[lv]), np.int64) for lv in LEVEL_NAMES}
        idx = self.index
        exact = [key for key in idx.exact(placed.head) if self._has_location(key, allowed)]
        category = self._category(placed.head)
        if exact:
            scored = dict.fromkeys(exact, 1.0)
        elif category:
            scored = {key: s for key, s in category.items() if self._has_location(key, allowed)}
        else:
            keys = self._related_keys(placed.head, related, threshold)
            scored = self._similar(placed.head, idx, keys)[0]
        origins = [(c.feature.lat, c.feature.lon) for c in anchors]
        located = self._locate(scored, threshold, allowed, origins=origins)
        if not located:
            msg = no_head_message(self, text, placed, relation, anchor, threshold)
            raise UnknownPlaceError(msg)
        return self._grounding(text, located, k, relation=relation, anchor=anchor)

    def _category(self, text: str) -> dict[int, float]:
        """Every key of the kinds ``text`` names ("the hospital"), scored by kind; else {}."""
        idx = self.index
        kinds = category_kinds(text, list(idx.by_kind), self.vectors.encode)
        return {int(key): sim for kind, sim in kinds for key in idx.by_kind[kind]}

    def _like_a_placed_name(self, text: str) -> bool:
        """Whether ``text`` is nearly a map name that itself has a relation word.

        "Made in Itali" means the restaurant "Made in Italy", not a made
        thing in Itali: a typo (spelling ratio) or other words (embedding)
        close enough to such a name keep the expression whole. Such names are
        rare, so this costs an embedding only when the lexical recall finds one.
        """
        idx = self.index
        names = [idx.keys[key][0] for key in idx.recall(text, limit=50)]
        names = [n for n in names if parse_relation(n)]
        if not names:
            return False
        norm = normalize_name(text)
        spelling = max(
            difflib.SequenceMatcher(None, norm, normalize_name(n)).ratio() for n in names
        )
        vecs = self.vectors.encode([text, *names])
        meaning = float(np.max(vecs[1:] @ vecs[0]))
        return max(spelling, meaning) >= _PLACED_NAME_SIMILARITY

    def _ground_anchor(
        self, text: str, placed: PlacedExpression, threshold: float
    ) -> list[Candidate]:
        """The anchor's best feature, then its namesakes (same name and kind, same level).

        The best is an exact name, else the most similar, towns first; the
        namesakes ("Hope Street" in several towns) place the head as well.
        """
        idx = self.index
        scored, _ = name_matches(idx, placed.anchor)
        scored = scored or self._similar(placed.anchor, idx)[0]
        # An anchor is a place the user names: a loose match ("Italy" for the
        # restaurant "Made in Italy") would place the head somewhere unmeant.
        threshold = max(threshold, _ANCHOR_THRESHOLD)
        located = self._locate(scored, threshold)
        if not located:
            hint = close_names(self.index, placed.anchor)
            msg = (
                f"no place on this map matches {placed.anchor!r} (in {text!r}) with similarity"
                f" >= {threshold:g}{hint} (check the place after {placed.word!r})"
            )
            raise UnknownPlaceError(msg)
        # A town or neighbourhood about as similar as the best wins: one is
        # "in Lincoln" the town rather than "in Lincoln Pond".
        best = located[0][0]
        areas = [c for c in located if c[4] != "landmark" and c[0] >= best - _AMBIGUITY_MARGIN]
        s, _, _, key, level, i = (areas or located)[0]
        same = [c[5] for c in located if c[3] == key and c[4] == level and c[5] != i]
        return [self._candidate(s, key, level, j) for j in [i, *same][:_MAX_ANCHORS]]

    def _has_location(self, key: int, allowed: dict[str, set[int]]) -> bool:
        return any(i in allowed[level] for level, i in self.index.entries[key])

    def _keys_at(self, level: str) -> np.ndarray[Any, np.dtype[np.int64]]:
        """For each location of ``level``, the key it carries (-1 if unnamed)."""
        if self._key_of is None:
            key_of = {lv: np.full(len(self.hmap.level(lv)), -1, np.int64) for lv in LEVEL_NAMES}
            for key, entries in enumerate(self.index.entries):
                for lv, i in entries:
                    key_of[lv][i] = key
            self._key_of = key_of
        return self._key_of[level]

    def _related_keys(self, head: str, related: dict[str, Any], threshold: float) -> list[int]:
        """Keys of related locations worth embedding for ``head``.

        The index's lexical recall ranks the whole map, so it is read in full
        and cut to the related keys; keys whose kind is similar enough to the
        head join them, since a town may hold no name sharing a word with it.
        """
        idx = self.index
        mine = set()
        for level, where in related.items():
            keys = self._keys_at(level)[where]
            mine.update(keys[keys >= 0].tolist())
        recalled = [key for key in idx.recall(head, limit=len(idx)) if key in mine][:_RECALL]
        kinds = sorted({idx.keys[key][1] for key in mine})
        if kinds and len(recalled) < _RECALL:
            vecs = self.vectors.encode([head, *kinds])
            near = {
                kd
                for kd, v in zip(kinds, vecs[1:], strict=True)
                if v @ vecs[0] * _KIND_WEIGHT >= threshold
            }
            seen = set(recalled)
            extra = sorted(key for key in mine if idx.keys[key][1] in near and key not in seen)
            recalled += extra[: _RECALL - len(recalled)]
        return recalled

    def _context(self, level: str, index: int) -> str:
        """The city (or neighbourhood) a location lies in, to tell namesakes apart."""
        lv = self.hmap.level(level)
        for up in ("city", "neighbourhood"):
            j = int(lv.parents[up][index]) if up in lv.parents else -1
            name = self.hmap.level(up).names[j] if j >= 0 else ""
            if name and name != lv.names[index]:
                return name
        return ""

    def _similar(
        self, text: str, idx: GroundingIndex, keys: list[int] | None = None
    ) -> tuple[dict[int, float], dict[int, str]]:
        """Similarity of the expression with each recalled key (or ``keys``), and how.

        A key is compared four ways, keeping the best: by its spelling (a
        typo of its name), by its name's meaning ("Douglas State Forest"), by
        its kind ("school", weighted down), and by both together ("Schloss
        Vaduz" and castle), which is what an expression like "vaduz castle"
        means.
        """
        typos = typo_matches(idx, text) if keys is None else {}
        for key, score in word_matches(idx, text).items():
            typos[key] = max(typos.get(key, 0.0), score)
        keys = idx.recall(text) if keys is None else keys
        keys = list(dict.fromkeys([*typos, *keys]))
        if not keys:
            return {}, {}
        names = [idx.keys[k][0] for k in keys]
        kinds = [idx.keys[k][1] for k in keys]
        unique_kinds = sorted(set(kinds))
        vecs = self.vectors.encode([text, *names, *unique_kinds])
        query, n = vecs[0], len(names)
        name_vecs = vecs[1 : 1 + n]
        kind_vec = dict(zip(unique_kinds, vecs[1 + n :], strict=True))
        kind_vecs = np.stack([kind_vec[kd] for kd in kinds])
        ways = np.stack(
            [
                np.asarray([typos.get(k, 0.0) for k in keys]),
                name_vecs @ query,
                kind_vecs @ query * _KIND_WEIGHT,
                normalized(name_vecs + kind_vecs) @ query,
            ]
        )
        best = ways.argmax(axis=0)
        scored = {k: float(ways[w, i]) for i, (k, w) in enumerate(zip(keys, best, strict=True))}
        via = {k: _WAYS[w] for k, w in zip(keys, best, strict=True)}
        return scored, via


_RESOLVERS: weakref.WeakKeyDictionary[HierarchicalMap, Resolver] = weakref.WeakKeyDictionary()


def ground_expression(
    hmap: HierarchicalMap,
    expression: str,
    k: int = DEFAULT_K,
    threshold: float = DEFAULT_THRESHOLD,
    near: tuple[float, float] | None = None,
) -> Grounding:
    """Ground ``expression`` on ``hmap`` (the map's resolver is kept for reuse).

    See :meth:`Resolver.ground` for parameters and errors.
    """
    resolver = _RESOLVERS.get(hmap)
    if resolver is None:
        resolver = _RESOLVERS[hmap] = Resolver(hmap)
    return resolver.ground(expression, k=k, threshold=threshold, near=near)
