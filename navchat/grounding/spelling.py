"""Character-level recall: map names spelt like an expression (rapidfuzz).

The word index recalls names sharing whole words with an expression, so a
typo ("Woonsockett", "Cranstn") or lost spaces ("eastgreenwich") recall
nothing there. This index compares the expression's letters with every map
name's letters (spaces and punctuation dropped, see
:func:`navchat.grounding.forms.compact`) by rapidfuzz's edit distance, so a
slip or two in a long name still finds it.
"""

from __future__ import annotations

import bisect
from collections import defaultdict
from collections.abc import Sequence
from typing import Any

from navchat.grounding.forms import compact
from navchat.maps.indexes import KeyIndex

__all__ = ["SpellingIndex", "allowed_edits", "typo_score"]


def allowed_edits(length: int) -> int:
    """How many slips (a letter wrong, missing, extra or two swapped) a name this long may take.

    None below five letters, where one slip makes another word; one up to
    eight, two up to fourteen, three beyond.
    """
    if length < 5:
        return 0
    return 1 if length <= 8 else 2 if length <= 14 else 3


def typo_score(edits: int) -> float:
    """The grounding score of a name ``edits`` slips from the expression.

    0.95 for one slip, 0.03 less per further slip: above loose meaning
    matches, below an exact name (1.0) and a rewritten form (0.99).
    """
    return 0.98 - 0.03 * edits


class _Rows(Sequence[list[int]]):
    """The keys of each spelling of a stored index, as lists."""

    def __init__(self, index: KeyIndex) -> None:
        self._index = index

    def __len__(self) -> int:
        return len(self._index)

    def __getitem__(self, i: Any) -> Any:
        return self._index.row_range(int(i)).tolist()


class SpellingIndex:
    """The map's names by their letters, for typo-tolerant recall.

    Parameters
    ----------
    names : sequence of str
        The name of each key, in key order.
    """

    def __init__(self, names: Sequence[str]) -> None:
        keys: dict[str, list[int]] = defaultdict(list)
        for key, name in enumerate(names):
            c = compact(name)
            if c:
                keys[c].append(key)
        self._choices = sorted(keys)
        self._keys: Sequence[list[int]] = [keys[c] for c in self._choices]

    @classmethod
    def stored(cls, index: KeyIndex) -> SpellingIndex:
        """The index the map keeps (letters → keys, built with the map)."""
        self = cls.__new__(cls)
        self._choices = index.texts
        self._keys = _Rows(index)
        return self

    def exact(self, text: str) -> list[int]:
        """Keys whose letters equal the text's ("eastgreenwich" → East Greenwich)."""
        c = compact(text)
        i = bisect.bisect_left(self._choices, c)
        found = i < len(self._choices) and self._choices[i] == c
        return list(self._keys[i]) if found else []

    def close(self, text: str, limit: int = 20) -> dict[int, int]:
        """Keys spelt like ``text``: ``{key: slips}``, within :func:`allowed_edits`.

        Slips are counted as optimal-string-alignment edits (rapidfuzz), a
        swap of two neighbouring letters being one.
        """
        # rapidfuzz (10 ms to import) loads with the first typo: most names are typed right.
        from rapidfuzz import process
        from rapidfuzz.distance import OSA

        c = compact(text)
        # One letter short of a five-letter name ("unio") is still a slip.
        edits = allowed_edits(len(c) + 1)
        if edits == 0 or not self._choices:
            return {}
        hits = process.extract(
            c, self._choices, scorer=OSA.distance, limit=limit, score_cutoff=edits
        )
        out: dict[int, int] = {}
        for choice, d, i in hits:
            # Both spellings must be long enough to take that many slips.
            longer, shorter = max(len(c), len(choice)), min(len(c), len(choice))
            if d > min(allowed_edits(longer), allowed_edits(shorter + 1)):
                continue
            for key in self._keys[i]:
                out[key] = min(out.get(key, d), int(d))
        return out
