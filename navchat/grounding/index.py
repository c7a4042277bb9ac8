"""A lexical index over every named location of a map, for candidate recall.

Embedding 250,000 names on every start would take minutes, so the resolver
first recalls a few hundred candidates lexically (shared name words, weighted
by rarity, and the kind of place) and embeds only those. Exact normalised
names are looked up directly.
"""

from __future__ import annotations

import math
import re
from collections import defaultdict
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from navchat.grounding.describe import feature_kind, normalize_name
from navchat.maps.hmap import LEVEL_NAMES, HierarchicalMap

__all__ = ["GroundingIndex", "tokenize"]

_STOPWORDS = frozenset(
    {"the", "a", "an", "of", "to", "at", "in", "on", "by", "for", "and", "or", "near"}
    | {"nearest", "any", "some", "one", "that", "this"}
)
_WORD = re.compile(r"[^\W_]+", re.UNICODE)


def tokenize(text: str) -> list[str]:
    """Content words of a name or expression, normalised.

    Examples
    --------
    >>> tokenize("the Douglas State-Forest")
    ['douglas', 'state', 'forest']
    """
    return [w for w in _WORD.findall(normalize_name(text)) if w not in _STOPWORDS]


@dataclass(eq=False)
class GroundingIndex:
    """Names, kinds and an inverted word index over all three levels of a map.

    Entries are numbered across levels; ``level_of[e]`` and ``index_of[e]``
    give the level name and the location index within it.
    """

    level_of: list[str]
    index_of: NDArray[np.int64]
    names: list[str]
    kinds: list[str]
    by_exact_name: dict[str, list[int]]
    by_word: dict[str, NDArray[np.int64]]
    by_kind: dict[str, NDArray[np.int64]]

    @classmethod
    def build(cls, hmap: HierarchicalMap) -> GroundingIndex:
        """Index every named location of ``hmap``."""
        level_of: list[str] = []
        index_of: list[int] = []
        names: list[str] = []
        kinds: list[str] = []
        exact: dict[str, list[int]] = defaultdict(list)
        words: dict[str, list[int]] = defaultdict(list)
        kind_entries: dict[str, list[int]] = defaultdict(list)
        for level in LEVEL_NAMES:
            lv = hmap.level(level)
            for i, name in enumerate(lv.names):
                if not name:
                    continue
                e = len(names)
                level_of.append(level)
                index_of.append(i)
                names.append(name)
                kind = feature_kind(lv.tags[i], level)
                kinds.append(kind)
                exact[normalize_name(name)].append(e)
                kind_entries[kind].append(e)
                for w in set(tokenize(name)):
                    words[w].append(e)
        return cls(
            level_of=level_of,
            index_of=np.asarray(index_of, np.int64),
            names=names,
            kinds=kinds,
            by_exact_name=dict(exact),
            by_word={w: np.asarray(v, np.int64) for w, v in words.items()},
            by_kind={k: np.asarray(v, np.int64) for k, v in kind_entries.items()},
        )

    def __len__(self) -> int:
        return len(self.names)

    def exact(self, expression: str) -> list[int]:
        """Entries whose normalised name equals the expression's."""
        return list(self.by_exact_name.get(normalize_name(expression), []))

    def recall(self, expression: str, limit: int = 300) -> NDArray[np.int64]:
        """Up to ``limit`` entries sharing the most (rarity-weighted) words.

        Entries whose kind is named by the expression ("the school") take
        part too, so a kind of place is recalled even without a name match.
        """
        score: dict[int, float] = defaultdict(float)
        n = max(len(self.names), 1)
        words = tokenize(expression)
        for w in words:
            hits = self.by_word.get(w)
            if hits is None:
                continue
            idf = math.log(1 + n / len(hits))
            for e in hits[: 50 * limit].tolist():
                score[e] += idf
        phrase = " ".join(words)
        for kind, hits in self.by_kind.items():
            if kind in {"city", "neighbourhood", "place"}:
                continue
            if kind == phrase or (len(words) == 1 and words[0] in kind.split()):
                for e in hits[: 4 * limit].tolist():
                    score[e] += 0.5
        ranked = sorted(score.items(), key=lambda kv: (-kv[1], kv[0]))[:limit]
        return np.asarray([e for e, _ in ranked], np.int64)
