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

from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from navchat.errors import BadInputError, UnknownPlaceError
from navchat.grounding.categories import category_kinds
from navchat.grounding.forms import state_said
from navchat.grounding.index import GroundingIndex
from navchat.grounding.matching import name_matches, typo_matches, word_matches
from navchat.grounding.messages import (
    approximate_reason,
    unknown_message,
)
from navchat.grounding.namesakes import find_namesakes, in_state, state_of
from navchat.grounding.placed import (
    AMBIGUITY_MARGIN,
    KIND_WEIGHT,
    ground_placed,
    like_a_placed_name,
)
from navchat.grounding.relation import (
    parse_relation,
)
from navchat.grounding.result import Candidate, Grounding
from navchat.grounding.vectors import KeyVectors, normalized
from navchat.maps.describe import normalize_name
from navchat.maps.hmap import LEVEL_NAMES, HierarchicalMap, haversine_m
from navchat.textcheck import check_text

if TYPE_CHECKING:
    from navchat.grounding.encoder import SentenceEncoder

__all__ = ["Candidate", "Grounding", "Resolver", "ground_expression"]

DEFAULT_K = 5
DEFAULT_THRESHOLD = 0.55
# Higher levels win ties: "Providence" the city before a shop of that name.
_LEVEL_RANK = {"city": 0, "neighbourhood": 1, "landmark": 2}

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
            When nothing on the map scores at least ``threshold`` (the message
            suggests close names), or nothing matching lies in the state said
            ("Scituate, CT").
        """
        text = " ".join(check_text(expression, "place expression", 300).split())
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
            if placed is not None and not like_a_placed_name(self, text):
                return ground_placed(self, text, placed, k, threshold)
            scored = self._category(text)
            via = dict.fromkeys(scored, "category")
            if not scored:
                scored, via = self._similar(text, idx)
        origin = self.hmap.center if near is None else near
        located = self._locate(scored, threshold, origins=[origin])
        if not located:
            raise UnknownPlaceError(unknown_message(self.index, text, threshold))
        # "Scituate, RI" is Rhode Island's; "University of Rhode Island" is a name.
        state = "" if idx.exact(text) else state_said(text)[1]
        located = in_state(self, text, located, state)
        g = self._grounding(text, located, k, via=via, origin=near)
        namesakes = () if state else find_namesakes(self, located, via, near)
        return replace(g, namesakes=namesakes, ambiguous=True) if namesakes else g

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
            state_of(self.hmap, level, index),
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
        ambiguous = len(top) > 1 and top[1][0] >= top[0][0] - AMBIGUITY_MARGIN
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

    def _category(self, text: str) -> dict[int, float]:
        """Every key of the kinds ``text`` names ("the hospital"), scored by kind; else {}."""
        idx = self.index
        kinds = category_kinds(text, list(idx.by_kind), self.vectors.encode)
        return {int(key): sim for kind, sim in kinds for key in idx.by_kind[kind]}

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
                kind_vecs @ query * KIND_WEIGHT,
                normalized(name_vecs + kind_vecs) @ query,
            ]
        )
        best = ways.argmax(axis=0)
        scored = {k: float(ways[w, i]) for i, (k, w) in enumerate(zip(keys, best, strict=True))}
        via = {k: _WAYS[w] for k, w in zip(keys, best, strict=True)}
        return scored, via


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
    resolver = hmap.derived.get("grounding.resolver", lambda: Resolver(hmap))
    return resolver.ground(expression, k=k, threshold=threshold, near=near)
