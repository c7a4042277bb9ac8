"""How an expression matches a map name: exactly, by a typed form, by a typo, or only loosely.

The resolver asks :func:`name_matches` first: an exact normalised name wins
outright (1.0); a rewritten form ("W. Warwick" → West Warwick, "the town of
Lincoln", "eastgreenwich") scores :data:`FORM_SCORE`; a name typed without
its compass word ("Kingstown" for North and South Kingstown, when no place is
called Kingstown) :data:`SHORT_SCORE`. Failing those, :func:`typo_matches`
gives the names spelt like the expression. A best match reached none of these
ways, nor by the kind of place, is a look-alike: :func:`is_name_like` tells
whether it is still the name said, shortened ("Douglas Forest" for Douglas
State Forest), or another name (approximate).
"""

from __future__ import annotations

import numpy as np

from navchat.grounding.forms import name_forms
from navchat.grounding.index import GroundingIndex, tokenize
from navchat.grounding.spelling import typo_score

__all__ = [
    "FORM_SCORE",
    "SHORT_SCORE",
    "is_name_like",
    "name_matches",
    "typo_matches",
    "word_matches",
]

FORM_SCORE = 0.99
# A word spelt this alike (rapidfuzz ratio) is the same word mistyped.
_TYPO_RATIO = 80
SHORT_SCORE = 0.97
# Words that say what kind of place, not which: "Lincoln town" is Lincoln.
_GENERIC = frozenset({"town", "city", "village", "place", "area", "center", "centre"})


def name_matches(idx: GroundingIndex, text: str) -> tuple[dict[int, float], str]:
    """Keys named by ``text`` exactly or by a typed form of the name, and how.

    Returns ``({key: score}, how)`` with ``how`` one of "exact", "form",
    "short form", or ``({}, "")`` when the text names no key these ways.
    """
    exact = idx.exact(text)
    if exact:
        return dict.fromkeys(exact, 1.0), "exact"
    forms = name_forms(text)
    for form in forms:
        hits = idx.exact(form) or idx.spelling.exact(form)
        if hits:
            return dict.fromkeys(hits, FORM_SCORE), "form"
    for form in forms:
        hits = idx.by_short.get(form, [])
        if hits:
            return dict.fromkeys(hits, SHORT_SCORE), "short form"
    return {}, ""


def typo_matches(idx: GroundingIndex, text: str, limit: int = 20) -> dict[int, float]:
    """Keys spelt like any form of ``text``, scored by :func:`typo_score`."""
    out: dict[int, float] = {}
    for n, form in enumerate(name_forms(text)):
        # A slip in the text as typed beats an equal slip in a rewritten form.
        for key, edits in idx.spelling.close(form, limit=limit).items():
            out[key] = max(out.get(key, 0.0), typo_score(edits) - 0.005 * min(n, 1))
    return out


def word_matches(idx: GroundingIndex, text: str) -> dict[int, float]:
    """Keys whose name holds every word said, two or more ("Douglas Forest").

    The score grows with the share of the name said, from 0.94 to 0.98:
    above a typo of another name ("Douglas Florist"), below a typed form.
    """
    said = sorted(set(tokenize(text)))
    if len(said) < 2 or any(w not in idx.by_word for w in said):
        return {}
    keys = idx.by_word[said[0]]
    for w in said[1:]:
        keys = np.intersect1d(keys, idx.by_word[w], assume_unique=True)
    out = {}
    for key in keys.tolist():
        words = set(tokenize(idx.keys[key][0]))
        out[key] = 0.94 + 0.04 * len(said) / max(len(words), len(said))
    return out


def _word_in(word: str, words: set[str]) -> bool:
    if word in words:
        return True
    from rapidfuzz import fuzz  # loaded with the first typo, as in spelling.py

    return any(fuzz.ratio(word, w) >= _TYPO_RATIO for w in words if len(w) >= 4)


def is_name_like(expression: str, name: str, kind: str) -> bool:
    """Whether ``name`` (of ``kind``) is the name said, perhaps shortened or misspelt.

    True when every word of the expression (give or take a typo) is a word
    of the name or of its kind: "Douglas Forest" → Douglas State Forest,
    "vaduz castle" → Schloss Vaduz (a castle), "Lincoln town" → Lincoln.
    False for a look-alike ("Scituate Reservoir" → Rhodes Reservoir).

    Examples
    --------
    >>> is_name_like("Douglas Forest", "Douglas State Forest", "nature reserve")
    True
    >>> is_name_like("Scituate Reservoir", "Rhodes Reservoir", "reservoir")
    False
    """
    said = set(tokenize(expression))
    words = set(tokenize(name))
    kinds = set(tokenize(kind)) | _GENERIC
    if not said or not words:
        return False
    return all(_word_in(w, words | kinds) for w in said)
