"""Normalised place names: the one key every part of nav-chat matches names by.

>>> normalize_name("  The   North  Smithfield ")
'north smithfield'
>>> normalize_name("SCHLOSS  Vaduz.")
'schloss vaduz'
"""

from __future__ import annotations

import re
import unicodedata

__all__ = ["normalize_name"]


def normalize_name(text: str) -> str:
    """Case-fold, NFKC-normalise, collapse spaces, trim punctuation, drop a leading "the".

    Used for exact name matching (grounding and ``--bind``), so that "the
    North Smithfield" and "north smithfield" are the same name.
    """
    text = unicodedata.normalize("NFKC", text).casefold()
    text = re.sub(r"[\s_]+", " ", text).strip(" .,;:!?\"'")
    return re.sub(r"^the ", "", text)
