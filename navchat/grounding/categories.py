"""Category references: "the hospital", "a school", "the state forest", "castles".

An expression that names a kind of place rather than a place is matched
against the kinds the map's features were described by at build (their OSM
tags in plain words, :func:`navchat.maps.describe.feature_kind`), not
against their names: "the hospital" is an ``amenity=hospital``, never the
"Milton Animal Hospital" veterinary clinic, and "the state forest" is a
state forest, never the footpath "Forest Trail".

:func:`category_kinds` reads the expression: its words without determiners,
singular, are one of the map's kinds ("school"; "every school" and "all
schools" too), or mean one closely enough
by embedding ("train station" → railway station). The kind named comes
first; kinds nearly as close follow, ranked below every feature of the
kind named.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray

from navchat.errors import BadInputError
from navchat.grounding.index import tokenize
from navchat.maps.describe import COMMON_KINDS

__all__ = [
    "NAMED_KIND_SIMILARITY",
    "category_kinds",
    "kind_said",
    "quantified",
    "refuse_every",
    "singular",
]

# An expression at least this similar to a kind names that kind.
NAMED_KIND_SIMILARITY = 0.86
# Other kinds this similar to the expression are offered after the kind named.
RELATED_KIND_SIMILARITY = 0.72
# Kinds a category never means (every named thing is some "place").
_NOT_CATEGORIES = frozenset({"place", "yes"})
# The most related kinds offered besides the one named.
_MAX_RELATED = 4
# Words that say how many of a kind, never which kind: "every hospital", "all state forests".
_QUANTIFIERS = frozenset({"all", "every", "each"})


def quantified(text: str) -> bool:
    """Whether ``text`` speaks of every place of a kind ("every school", "all state forests").

    >>> quantified("all state forests"), quantified("the school"), quantified("Allentown")
    (True, False, False)
    """
    words = tokenize(text)
    return bool(words) and words[0] in _QUANTIFIERS


_EVERY_BEFORE = re.compile(r"\b(?:every|(?:all|each)(?:\s+of)?(?:\s+the)?)\s*$", re.I)


def refuse_every(expression: str, before: str = "") -> None:
    """Refuse a place to visit that is every place of a kind ("visit every state forest").

    A proposition is true in any of its places, so the plan would visit one.
    ``before`` is the command's text before the expression (its quantifier
    may stand outside it: "visit every [state forest]").

    >>> refuse_every("state forest", "visit a ")
    >>> refuse_every("state forest", "visit all the ")
    Traceback (most recent call last):
    ...
    navchat.errors.BadInputError: 'all the state forest' asks to visit every one of them, ...

    Raises
    ------
    BadInputError
        When ``expression`` is :func:`quantified`, or ``before`` ends in a quantifier.
    """
    said = _EVERY_BEFORE.search(before)
    if said is not None:
        expression = f"{said.group(0).strip()} {expression}"
    if said is not None or quantified(expression):
        msg = (
            f"{expression!r} asks to visit every one of them, and nav-chat visits one place "
            "per name: say 'a ...' for any one of them, or name each (at most 6)"
        )
        raise BadInputError(msg)


def _kind_words(text: str) -> list[str]:
    """The content words of ``text`` without a leading quantifier ("all" state forests)."""
    words = tokenize(text)
    while words and words[0] in _QUANTIFIERS:
        words = words[1:]
    return words


def singular(phrase: str) -> str:
    """The phrase with its last word made singular ("state forests" → "state forest").

    Examples
    --------
    >>> singular("churches"), singular("schools"), singular("bus"), singular("libraries")
    ('church', 'school', 'bus', 'library')
    """
    words = phrase.split()
    if not words:
        return phrase
    last = words[-1]
    if last.endswith("ies") and len(last) > 4:
        last = last[:-3] + "y"
    elif last.endswith(("ches", "shes", "sses", "xes")):
        last = last[:-2]
    elif last.endswith("s") and not last.endswith(("ss", "us", "is")) and len(last) > 3:
        last = last[:-1]
    return " ".join([*words[:-1], last])


def kind_said(text: str) -> str:
    """The common kind of place ``text`` is a reference to ("the hospitals" → hospital), or ""."""
    phrase = singular(" ".join(_kind_words(text)))
    return phrase if phrase in COMMON_KINDS else ""


def category_kinds(
    text: str,
    kinds: Sequence[str],
    embed: Callable[[Sequence[str]], NDArray[np.float32]],
) -> list[tuple[str, float]]:
    """The kinds ``text`` refers to, the kind named first, with their similarity.

    Parameters
    ----------
    text : str
        The expression ("the state forest").
    kinds : sequence of str
        The kinds present on the map.
    embed : callable
        Unit sentence vectors for a list of texts.

    Returns
    -------
    list of (kind, similarity)
        Empty when the expression names no kind of place.
    """
    words = _kind_words(text)
    if not words:
        return []
    phrase = " ".join(words)
    candidates = sorted(set(kinds) - _NOT_CATEGORIES)
    if not candidates:
        return []
    # The text as said: the resolver embeds it anyway, so this costs no second query.
    vecs = embed([text, *candidates])
    sims = vecs[1:] @ vecs[0]
    sim = dict(zip(candidates, sims.tolist(), strict=True))
    for form in (phrase, singular(phrase)):
        if form in sim:
            named = form
            break
    else:
        best = int(np.argmax(sims))
        if sims[best] < NAMED_KIND_SIMILARITY:
            return []
        named = candidates[best]
    related = sorted(
        (kd for kd, s in sim.items() if kd != named and s >= RELATED_KIND_SIMILARITY),
        key=lambda kd: (-sim[kd], kd),
    )[:_MAX_RELATED]
    out = [(named, max(sim[named], NAMED_KIND_SIMILARITY))]
    # A related kind always ranks below the kind named.
    return out + [(kd, min(sim[kd], out[0][1] - 0.01)) for kd in related]
