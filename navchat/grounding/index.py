"""A lexical index over every named location of a map, for candidate recall.

Embedding 250,000 names on every start would take minutes, so the resolver
first recalls a few hundred candidate *keys* lexically (shared name words,
weighted by rarity, and the kind of place) and embeds only those. A key is a
distinct (name, kind) pair: the twin has hundreds of "Dunkin'" cafés, and
they should cost one embedding and one recall slot, not hundreds. Exact
normalised names are looked up directly.
"""

from __future__ import annotations

import bisect
import math
from abc import abstractmethod
from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, TypeVar, overload

import numpy as np
from numpy.typing import NDArray

from navchat.grounding.forms import DIRECTIONS, without_direction
from navchat.grounding.spelling import SpellingIndex
from navchat.maps.describe import feature_kind, normalize_name
from navchat.maps.hmap import LEVEL_NAMES, HierarchicalMap
from navchat.maps.indexes import KeyIndex
from navchat.maps.normalize import name_words

__all__ = ["GroundingIndex", "KeyEntries", "StoredKeys", "tokenize"]


def tokenize(text: str) -> list[str]:
    """Content words of a name or expression, normalised.

    Examples
    --------
    >>> tokenize("the Douglas State-Forest")
    ['douglas', 'state', 'forest']
    """
    return name_words(text)


_Row = TypeVar("_Row")


class _RowsOnUse(Sequence[_Row]):
    """A sequence of ``n`` rows, each made when it is asked for (by :meth:`_row`)."""

    _n: int

    @abstractmethod
    def _row(self, k: int) -> _Row:
        """Row ``k``, ``0 <= k < n``."""

    def __len__(self) -> int:
        return self._n

    @overload
    def __getitem__(self, k: int) -> _Row: ...

    @overload
    def __getitem__(self, k: slice) -> list[_Row]: ...

    def __getitem__(self, k: int | slice) -> Any:
        if isinstance(k, slice):
            return [self[i] for i in range(*k.indices(self._n))]
        if not -self._n <= k < self._n:
            raise IndexError(k)
        return self._row(k % self._n)


class KeyEntries(_RowsOnUse[list[tuple[str, int]]]):
    """For each key, its ``(level, index)`` locations, read from the map's key of each location.

    The 80 km map has 250k named locations under 70k keys: making every list
    at start costs a quarter of a second, and a query reads a few hundred.

    Parameters
    ----------
    key_of : ndarray of int
        The key of every location (levels concatenated in ``LEVEL_NAMES`` order), or -1.
    sizes : sequence of int
        How many locations each level has.
    n_keys : int
        How many keys there are.
    """

    def __init__(self, key_of: NDArray[np.integer], sizes: Sequence[int], n_keys: int) -> None:
        key_of = np.asarray(key_of, np.int64)
        self._order = np.argsort(key_of, kind="stable")  # a key's locations stay in map order
        named = key_of[self._order]
        self._indptr = np.searchsorted(named, np.arange(n_keys + 1), side="left")
        self._starts = np.cumsum([0, *sizes])
        self._n = n_keys

    def _row(self, k: int) -> list[tuple[str, int]]:
        rows = self._order[self._indptr[k] : self._indptr[k + 1]]
        level = np.searchsorted(self._starts, rows, side="right") - 1
        return [
            (LEVEL_NAMES[lv], i)
            for lv, i in zip(level.tolist(), (rows - self._starts[level]).tolist(), strict=True)
        ]


class StoredKeys(_RowsOnUse[tuple[str, str]]):
    """The ``(name, kind)`` of each key, from the map's stored names and kind of each key.

    Making the 70k pairs of the 80 km map at start costs 25 ms; a query reads
    a few hundred.

    Parameters
    ----------
    names : list of str
        The name of each key.
    kinds : list of str
        The distinct kinds.
    key_kind : ndarray of int
        The kind of each key, as an index into ``kinds``.
    """

    def __init__(self, names: list[str], kinds: list[str], key_kind: NDArray[np.integer]) -> None:
        self._names, self._kinds = names, kinds
        self._kind_of: list[int] = np.asarray(key_kind).tolist()
        self._n = min(len(names), len(self._kind_of))

    def _row(self, k: int) -> tuple[str, str]:
        return self._names[k], self._kinds[self._kind_of[k]]


@dataclass(eq=False)
class GroundingIndex:
    """Names, kinds and an inverted word index over all three levels of a map.

    Attributes
    ----------
    keys : sequence of (name, kind)
        The distinct named kinds of place on the map.
    entries : list of list of (level, index)
        For each key, the locations carrying it.
    by_exact_name : dict
        Normalised name → keys with that name.
    by_word : dict
        Name word → keys whose name has it.
    by_kind : dict
        Kind → keys of that kind.
    by_short : dict
        Normalised name without its leading compass word ("smithfield" for
        North Smithfield) → keys, for names typed without it.
    """

    keys: Sequence[tuple[str, str]]
    entries: Sequence[list[tuple[str, int]]]
    #: What the map stored at build (``hmap.extras["grounding"]``), lexical indexes included.
    stored: Mapping[str, Any] = field(default_factory=dict)

    @classmethod
    def build(cls, hmap: HierarchicalMap) -> GroundingIndex:
        """Index every named location of ``hmap`` (from its stored description when it has one)."""
        stored = hmap.extras.get("grounding")
        if stored:
            return cls._from_stored(hmap, stored)
        key_of: dict[tuple[str, str], int] = {}
        entries: list[list[tuple[str, int]]] = []
        for level in LEVEL_NAMES:
            lv = hmap.level(level)
            for i, name in enumerate(lv.names):
                if not name:
                    continue
                key = (name, feature_kind(lv.tags[i], level))
                k = key_of.setdefault(key, len(key_of))
                if k == len(entries):
                    entries.append([])
                entries[k].append((level, i))
        return cls._from_keys(list(key_of), entries)

    @classmethod
    def _from_stored(cls, hmap: HierarchicalMap, stored: dict[str, Any]) -> GroundingIndex:
        """The index from the keys and locations described at map build."""
        keys = StoredKeys(stored["names"], stored["kinds"], stored["key_kind"])
        sizes = [len(hmap.level(level)) for level in LEVEL_NAMES]
        entries = KeyEntries(np.asarray(stored["key_of"]), sizes, len(keys))
        return cls(keys=keys, entries=entries, stored=stored)

    @classmethod
    def _from_keys(
        cls, keys: list[tuple[str, str]], entries: list[list[tuple[str, int]]]
    ) -> GroundingIndex:
        return cls(keys=keys, entries=entries)

    # The lookups are made on first use: an exact name needs only the first.
    def _stored(self, prefix: str) -> KeyIndex | None:
        return KeyIndex.stored(self.stored, prefix, len(self.keys)) if self.stored else None

    @cached_property
    def by_exact_name(self) -> Mapping[str, Sequence[int] | NDArray[np.int64]]:
        """Normalised name → keys with that name."""
        if (kept := self._stored("exact")) is not None:
            return kept
        exact: dict[str, list[int]] = defaultdict(list)
        for k, (name, _) in enumerate(self.keys):
            exact[normalize_name(name)].append(k)
        return dict(exact)

    @cached_property
    def by_word(self) -> Mapping[str, NDArray[np.int64]]:
        """Name word → keys whose name has it."""
        if (kept := self._stored("word")) is not None:
            return kept
        words: dict[str, list[int]] = defaultdict(list)
        for k, (name, _) in enumerate(self.keys):
            for w in set(tokenize(name)):
                words[w].append(k)
        return {w: np.asarray(v, np.int64) for w, v in words.items()}

    @cached_property
    def by_kind(self) -> dict[str, NDArray[np.int64]]:
        """Kind → keys of that kind."""
        if (stored := self._stored_kinds()) is not None:
            return stored
        kinds: dict[str, list[int]] = defaultdict(list)
        for k, (_, kind) in enumerate(self.keys):
            kinds[kind].append(k)
        return {kd: np.asarray(v, np.int64) for kd, v in kinds.items()}

    def _stored_kinds(self) -> dict[str, NDArray[np.int64]] | None:
        """:attr:`by_kind` from the stored kind of each key: one sort, not a loop over 70k keys."""
        kinds = self.stored.get("kinds") if self.stored else None
        if not isinstance(kinds, list) or len(set(kinds)) != len(kinds):
            return None
        key_kind = np.asarray(self.stored["key_kind"], np.int64)
        if key_kind.shape != (len(self.keys),):
            return None
        order = np.argsort(key_kind, kind="stable")  # a kind's keys stay ascending
        used, first, counts = np.unique(key_kind, return_index=True, return_counts=True)
        groups = np.split(order, np.cumsum(counts)[:-1])
        # In the order of each kind's first key, as the loop over the keys makes it.
        return {kinds[int(used[g])]: groups[g] for g in np.argsort(first, kind="stable").tolist()}

    @cached_property
    def by_short(self) -> dict[str, list[int]]:
        """Normalised name without its leading compass word → keys (see the class)."""
        short: dict[str, list[int]] = defaultdict(list)
        exact = self.by_exact_name
        if isinstance(exact, KeyIndex):  # few names start with a compass word: read their rows
            texts = exact.texts  # sorted: the names after "north " are one run of them
            runs = [range(bisect.bisect_left(texts, f"{d} "), bisect.bisect_left(texts, f"{d}!"))
                    for d in DIRECTIONS]  # fmt: skip
            for k in sorted(k for run in runs for k in run):
                if stem := without_direction(texts[k]):
                    short[stem].extend(exact.row_range(k).tolist())
            return dict(short)
        for norm, keys in exact.items():
            if stem := without_direction(norm):
                short[stem].extend(keys)
        return dict(short)

    @cached_property
    def spelling(self) -> SpellingIndex:
        """The character-level index of the names (the map's, else built on first use)."""
        if (kept := self._stored("spell")) is not None:
            return SpellingIndex.stored(kept)
        return SpellingIndex([name for name, _ in self.keys])

    def __len__(self) -> int:
        return len(self.keys)

    def exact(self, expression: str) -> list[int]:
        """Keys whose normalised name equals the expression's."""
        return [int(k) for k in self.by_exact_name.get(normalize_name(expression), [])]

    def recall(self, expression: str, limit: int = 300) -> list[int]:
        """Up to ``limit`` keys sharing the most (rarity-weighted) words.

        Keys whose kind is named by the expression ("the school") take part
        too, so a kind of place is recalled even without a name match.
        """
        score: dict[int, float] = defaultdict(float)
        n = max(len(self.keys), 1)
        words = tokenize(expression)
        for w in words:
            hits = self.by_word.get(w)
            if hits is None:
                continue
            idf = math.log(1 + n / len(hits))
            for k in hits[: 50 * limit].tolist():
                score[k] += idf
        phrase = " ".join(words)
        for kind, hits in self.by_kind.items():
            if kind in {"city", "neighbourhood", "place"}:
                continue
            if kind == phrase or (len(words) == 1 and words[0] in kind.split()):
                for k in hits[: 4 * limit].tolist():
                    score[k] += 0.5
        ranked = sorted(score.items(), key=lambda kv: (-kv[1], kv[0]))[:limit]
        return [k for k, _ in ranked]
