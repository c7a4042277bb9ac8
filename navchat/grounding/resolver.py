"""Ground a referring expression to ranked map features across the three levels.

The resolver follows Berg et al.'s landmark resolution, adapted to the
hierarchy: an expression is compared with the names (and the kinds) of the
map's locations by sentence-embedding cosine similarity; the level of the
best match becomes the proposition's level, and up to ``k`` features of that
level above the similarity threshold are its groundings. An exact name match
(after normalisation) beats every similarity, so "Boston" is the city and
not "Boston Street".
"""

from __future__ import annotations

import difflib
import weakref
from dataclasses import dataclass
from typing import Any

import numpy as np

from navchat.errors import BadInputError, UnknownPlaceError
from navchat.grounding.describe import normalize_name
from navchat.grounding.encoder import SentenceEncoder
from navchat.grounding.index import GroundingIndex
from navchat.maps.hmap import Feature, HierarchicalMap

__all__ = ["Candidate", "Grounding", "Resolver", "ground_expression"]

DEFAULT_K = 5
DEFAULT_THRESHOLD = 0.55
# How much a match on the kind of place counts against a match on the name.
_KIND_WEIGHT = 0.9
# Candidates this close to the best make the expression ambiguous.
_AMBIGUITY_MARGIN = 0.08
# Higher levels win ties: "Providence" the city before a shop of that name.
_LEVEL_RANK = {"city": 0, "neighbourhood": 1, "landmark": 2}


@dataclass(frozen=True)
class Candidate:
    """One feature an expression may refer to, with its similarity score."""

    feature: Feature
    score: float
    kind: str
    context: str = ""

    def to_dict(self) -> dict[str, Any]:
        """The feature object of the JSON records, with ``score``, ``kind`` and ``in``."""
        out = {**self.feature.to_dict(), "score": round(self.score, 4), "kind": self.kind}
        if self.context:
            out["in"] = self.context
        return out

    def describe(self) -> str:
        """``Hope Street (street, in Providence)``: enough to tell namesakes apart."""
        where = f", in {self.context}" if self.context else ""
        return f"{self.feature.name} ({self.kind}{where})"


@dataclass(frozen=True)
class Grounding:
    """The features a referring expression was grounded to.

    Attributes
    ----------
    expression : str
        The referring expression as given.
    level : str
        The level chosen for the proposition (that of the best match).
    candidates : tuple of Candidate
        Best first; all on ``level``.
    ambiguous : bool
        True when several features match about equally well, so the user
        may want to pick one.
    """

    expression: str
    level: str
    candidates: tuple[Candidate, ...]
    ambiguous: bool

    @property
    def features(self) -> list[Feature]:
        """The grounded features, best first."""
        return [c.feature for c in self.candidates]

    def to_dict(self) -> dict[str, Any]:
        """The ``ground`` record of DESIGN.md section 3."""
        return {
            "status": "ok",
            "expression": self.expression,
            "level": self.level,
            "ambiguous": self.ambiguous,
            "features": [c.to_dict() for c in self.candidates],
        }


class Resolver:
    """Grounds expressions on one map; builds its index on first use."""

    def __init__(self, hmap: HierarchicalMap, encoder: SentenceEncoder | None = None) -> None:
        self.hmap = hmap
        self._encoder = encoder
        self._index: GroundingIndex | None = None

    @property
    def index(self) -> GroundingIndex:
        """The map's lexical index (built once)."""
        if self._index is None:
            self._index = GroundingIndex.build(self.hmap)
        return self._index

    @property
    def encoder(self) -> SentenceEncoder:
        """The sentence encoder (loaded once per process)."""
        if self._encoder is None:
            self._encoder = SentenceEncoder.shared()
        return self._encoder

    def ground(
        self, expression: str, k: int = DEFAULT_K, threshold: float = DEFAULT_THRESHOLD
    ) -> Grounding:
        """Ground ``expression`` to at most ``k`` features scoring at least ``threshold``.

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
        exact = idx.exact(text)
        scored = dict.fromkeys(exact, 1.0) if exact else self._similar(text, idx)
        located = [
            (score, _LEVEL_RANK[level], key, level, i)
            for key, score in scored.items()
            if score >= threshold
            for level, i in idx.entries[key]
        ]
        if not located:
            raise UnknownPlaceError(self._unknown_message(text, threshold))
        located.sort(key=lambda c: (-c[0], c[1], c[2], c[4]))
        level = located[0][3]
        top = [c for c in located if c[3] == level][:k]
        candidates = tuple(
            Candidate(self.hmap.feature(level, i), score, idx.keys[key][1], self._context(level, i))
            for score, _, key, _, i in top
        )
        ambiguous = len(top) > 1 and top[1][0] >= top[0][0] - _AMBIGUITY_MARGIN
        return Grounding(text, level, candidates, ambiguous)

    def _context(self, level: str, index: int) -> str:
        """The city (or neighbourhood) a location lies in, to tell namesakes apart."""
        lv = self.hmap.level(level)
        for up in ("city", "neighbourhood"):
            j = int(lv.parents[up][index]) if up in lv.parents else -1
            name = self.hmap.level(up).names[j] if j >= 0 else ""
            if name and name != lv.names[index]:
                return name
        return ""

    def _similar(self, text: str, idx: GroundingIndex) -> dict[int, float]:
        """Cosine similarity of the expression with each recalled key.

        A key is compared three ways, keeping the best: by its name
        ("Douglas State Forest"), by its kind ("school", weighted down), and
        by both together ("Schloss Vaduz, castle"), which is what an
        expression like "vaduz castle" means.
        """
        keys = idx.recall(text)
        if not keys:
            return {}
        names = [idx.keys[k][0] for k in keys]
        kinds = [idx.keys[k][1] for k in keys]
        both = [f"{n}, {kd}" for n, kd in zip(names, kinds, strict=True)]
        unique_kinds = sorted(set(kinds))
        vecs = self.encoder.encode([text, *names, *both, *unique_kinds])
        query, n = vecs[0], len(names)
        name_sim = vecs[1 : 1 + n] @ query
        both_sim = vecs[1 + n : 1 + 2 * n] @ query
        kind_vec = dict(zip(unique_kinds, vecs[1 + 2 * n :], strict=True))
        kind_sim = np.asarray([kind_vec[kd] @ query for kd in kinds]) * _KIND_WEIGHT
        best = np.maximum(np.maximum(name_sim, both_sim), kind_sim)
        return {k: float(s) for k, s in zip(keys, best, strict=True)}

    def _unknown_message(self, text: str, threshold: float) -> str:
        close = difflib.get_close_matches(
            normalize_name(text), list(self.index.by_exact_name), n=3, cutoff=0.6
        )
        hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
        return (
            f"no place on this map matches {text!r} with similarity >= {threshold:g}"
            f"{hint} (lower --threshold or use another name)"
        )


_RESOLVERS: weakref.WeakKeyDictionary[HierarchicalMap, Resolver] = weakref.WeakKeyDictionary()


def ground_expression(
    hmap: HierarchicalMap,
    expression: str,
    k: int = DEFAULT_K,
    threshold: float = DEFAULT_THRESHOLD,
) -> Grounding:
    """Ground ``expression`` on ``hmap`` (the map's resolver is kept for reuse).

    See :meth:`Resolver.ground` for parameters and errors.
    """
    resolver = _RESOLVERS.get(hmap)
    if resolver is None:
        resolver = _RESOLVERS[hmap] = Resolver(hmap)
    return resolver.ground(expression, k=k, threshold=threshold)
