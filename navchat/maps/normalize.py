"""Normalised place names: the one key every part of nav-chat matches names by.

>>> normalize_name("  The   North  Smithfield ")
'north smithfield'
>>> normalize_name("SCHLOSS  Vaduz.")
'schloss vaduz'
>>> compact_name("East-Greenwich"), name_words("the Douglas State-Forest")
('eastgreenwich', ['douglas', 'state', 'forest'])
"""

from __future__ import annotations

import re
import unicodedata

__all__ = ["compact_name", "name_forms", "name_words", "normalize_name"]

_NON_WORD = re.compile(r"[\W_]+", re.UNICODE)
_WORD = re.compile(r"[^\W_]+", re.UNICODE)
_STOPWORDS = frozenset(
    {"the", "a", "an", "of", "to", "at", "in", "on", "by", "for", "and", "or", "near"}
    | {"nearest", "any", "some", "one", "that", "this"}
)


def normalize_name(text: str) -> str:
    """Case-fold, NFKC-normalise, collapse spaces, trim punctuation, drop a leading "the".

    Used for exact name matching (grounding and ``--bind``), so that "the
    North Smithfield" and "north smithfield" are the same name.
    """
    text = unicodedata.normalize("NFKC", text).casefold()
    text = re.sub(r"[\s_]+", " ", text).strip(" .,;:!?\"'")
    return re.sub(r"^the ", "", text)


def compact_name(text: str) -> str:
    """The normalised name with every space, dot, dash and apostrophe removed."""
    return _NON_WORD.sub("", normalize_name(text))


def name_words(text: str) -> list[str]:
    """Content words of a name or expression, normalised (no "the", "of", "near" ...)."""
    return _content_words(normalize_name(text))


def name_forms(text: str) -> tuple[str, list[str], str]:
    """``normalize_name``, ``name_words`` and ``compact_name`` of ``text``, normalising once.

    >>> name_forms("The Douglas State-Forest")
    ('douglas state-forest', ['douglas', 'state', 'forest'], 'douglasstateforest')
    """
    norm = normalize_name(text)
    return norm, _content_words(norm), _NON_WORD.sub("", norm)


def _content_words(norm: str) -> list[str]:
    return [w for w in _WORD.findall(norm) if w not in _STOPWORDS]
