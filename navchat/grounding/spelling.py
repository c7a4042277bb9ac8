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

from rapidfuzz import process
from rapidfuzz.distance import OSA

from navchat.grounding.forms import compact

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
        self._keys = [keys[c] for c in self._choices]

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
