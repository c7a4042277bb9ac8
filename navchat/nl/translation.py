"""A reading of one command, and how the words settle it among the model's proposals.

:class:`Proposal` is what the translation model gives (the places it found and
its reading or n-best readings); :func:`settle` applies the words' roles
(:mod:`navchat.nl.reading`) and returns the :class:`Translation` to fly or
raises the question to ask. Keeping the two apart lets the rules be measured
and replayed on cached proposals without the model.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

from navchat.errors import AmbiguousReadingError
from navchat.ltl.formula import Formula, parse, to_str
from navchat.nl.beam import Candidate
from navchat.nl.lifting import canonical, from_tokens, relabel
from navchat.nl.order import OrderCues, order_cues
from navchat.nl.reading import Reading, add_return, choose, sure_alone
from navchat.nl.roles import read_roles, return_at
from navchat.nl.words import say

__all__ = ["START_EXPRESSION", "Proposal", "Translation", "options_in_words", "settle"]

# The expression of the proposition bound to the start point ("and come back").
START_EXPRESSION = "the start point"


@dataclass(frozen=True)
class Translation:
    """A lifted reading of one utterance.

    Attributes
    ----------
    utterance : str
        The text as given.
    lifted : str
        Canonical lifted formula (``a`` the goal, then ``b``, ``c``, ``d``).
    propositions : Mapping[str, str]
        Letter → referring expression, as written in the utterance.
    spans : tuple of (letter, start, end)
        Every place mention's character span (a place named twice has two).
    confidence : float
        The reading's share of the decoder's probability over its n-best
        readings (1.0 for a reading given by hand).
    source : str
        ``model`` (the decoder's reading), ``roles`` (the reading the words'
        roles give, see :mod:`navchat.nl.reading`) or ``given``.
    start : str or None
        The letter bound to the start point ("and come back"), if any; its
        expression is :data:`START_EXPRESSION` and it is not grounded.
    roles : mapping
        Letter → the roles of its mentions (:mod:`navchat.nl.roles`).
    """

    utterance: str
    lifted: str
    propositions: Mapping[str, str]
    spans: tuple[tuple[str, int, int], ...] = field(default=())
    confidence: float = 1.0
    source: str = "given"
    start: str | None = None
    roles: Mapping[str, tuple[str, ...]] = field(default_factory=lambda: MappingProxyType({}))

    def to_dict(self) -> dict[str, Any]:
        """The ``translate`` record (docs/contract.md, section 4), with the reading's confidence."""
        out = {
            "status": "ok",
            "utterance": self.utterance,
            "lifted": self.lifted,
            "propositions": dict(self.propositions),
            "words": say(parse(self.lifted), self.propositions),
            "confidence": round(self.confidence, 4),
            "reading_source": self.source,
            "roles": {k: list(v) for k, v in self.roles.items()},
        }
        if self.start is not None:
            out["start"] = self.start
        return out


@dataclass(frozen=True)
class Proposal:
    """What the model proposes for one command, before the words decide.

    ``first`` is the greedy reading; ``cands`` the n-best (empty when the
    greedy reading was sure on its own, or when decoding greedily).
    """

    utterance: str
    text: str
    spans: tuple[tuple[int, int], ...]
    numbers: tuple[int, ...]
    first: Candidate
    cands: tuple[Candidate, ...] = ()

    def roles(self) -> dict[str, list[str]]:
        """Mention name (``p1``…) → the roles the words give its mentions."""
        return self.cues()[0]

    def cues(self) -> tuple[dict[str, list[str]], OrderCues]:
        """The roles the words give each place, and the orders they state."""
        found = read_roles(self.text, self.spans)
        roles: dict[str, list[str]] = {}
        for k, role in zip(self.numbers, found.roles, strict=True):
            roles.setdefault(f"p{k}", []).append(role)
        return roles, order_cues(self.text, self.spans, found.roles, self.numbers)


def settle(prop: Proposal, check_roles: bool = True) -> Translation:
    """The reading to fly for a proposal, or the question to ask.

    Raises
    ------
    AmbiguousReadingError
        When no reading agrees with the words or none is clearly the best.
    """
    text, spans, numbers = prop.text, prop.spans, prop.numbers
    texts: dict[str, str] = {}
    for (s, e), k in zip(spans, numbers, strict=True):
        texts.setdefault(f"p{k}", text[s:e])
    roles, order = prop.cues()
    reading: Reading | None
    options: list[Reading]
    if not check_roles:
        reading, options = Reading(canonical(from_tokens(list(prop.first.tokens))), 1.0), []
    elif prop.cands:
        reading, options = choose(prop.cands, roles, text, order)
    else:
        reading, options = sure_alone(prop.first, roles, text, order), []
        if reading is None:  # greedy decoding (beam 1): the greedy reading is the n-best
            reading, options = choose([prop.first], roles, text, order)
    n = max(numbers)
    back = return_at(text, spans)
    start = f"p{n + 1}" if back is not None else None
    if start is not None:
        texts[start] = START_EXPRESSION
    against = _against_the_words(text, spans, back) if reading is not None else None
    if reading is not None and against is not None:
        raise _ambiguous(prop.utterance, [replace(reading, source="unfit")], texts, start, against)
    if reading is None:
        raise _ambiguous(prop.utterance, options, texts, start)
    formula = reading.formula if start is None else add_return(reading.formula, start)
    lifted, mapping = relabel(formula)
    props = {mapping[p]: t for p, t in texts.items() if p in mapping}
    letters = tuple((mapping[f"p{k}"], s, e) for (s, e), k in zip(spans, numbers, strict=True))
    out = to_str(lifted)
    parse(out)  # the grammar guarantees this; keep the guarantee checked
    return Translation(
        prop.utterance,
        out,
        MappingProxyType(dict(sorted(props.items()))),
        letters,
        confidence=reading.confidence,
        source=reading.source,
        start=mapping.get(start) if start else None,
        roles=MappingProxyType({mapping[p]: tuple(r) for p, r in sorted(roles.items())}),
    )


def _in_words(
    r: Reading, texts: Mapping[str, str], start: str | None
) -> tuple[Formula, dict[str, str], str, str | None]:
    formula = r.formula if start is None else add_return(r.formula, start)
    lifted, mapping = relabel(formula)
    props = {mapping[p]: t for p, t in texts.items() if p in mapping}
    letter = mapping.get(start) if start is not None else None
    return lifted, dict(sorted(props.items())), say(lifted, props), letter


def options_in_words(candidates: Sequence[Mapping[str, object]]) -> str:
    """The candidate readings of a question, numbered: ``(1) go to X or (2) ...``.

    A reading the words rule out (``fits_words`` false: offered only because
    too few fit) says so.
    """
    return " or ".join(
        f"({i}) {c['words']}" + (" (though your words say otherwise)" if "fits_words" in c else "")
        for i, c in enumerate(candidates, 1)
    )


# a correction said in the middle of a command
_SELF_FIX = re.compile(
    r"\b(?:no,?\s+wait|wait,?\s+no|actually,?\s+(?:no|make\s+(?:it|that))|i\s+mean|"
    r"scratch\s+that|never\s*mind|make\s+that|sorry,?\s+(?:no|i\s+mean))\b",
    re.IGNORECASE,
)
_THEN = re.compile(r"\b(?:then|next|after that|afterwards|later)\b", re.IGNORECASE)


def _against_the_words(
    text: str, spans: Sequence[tuple[int, int]], back: int | None
) -> str | None:
    """Why any reading would go against the words, which no reading can mend (None: nothing).

    "go to Woonsocket, no wait, go to North Smithfield" corrects itself; "go to
    Lincoln, come back, then Cumberland" names a place after the return, which
    is flown last.
    """
    fix = _SELF_FIX.search(text, spans[0][1], spans[-1][0]) if len(spans) > 1 else None
    if fix is not None:
        return f"it corrects itself ({fix.group(0)!r}); say the command as meant"
    last = spans[-1]
    if back is not None and back < last[0] and _THEN.search(text, back, last[0]) is not None:
        return (
            f"it comes back before it goes to {text[last[0] : last[1]]!r}, and a return is "
            "flown only at the end"
        )
    return None


def _ambiguous(
    utterance: str,
    options: list[Reading],
    texts: Mapping[str, str],
    start: str | None,
    why: str = "",
) -> AmbiguousReadingError:
    """The error that asks which reading was meant (``why``: what makes it unclear)."""
    shown = []
    for r in options:
        lifted, props, words, letter = _in_words(r, texts, start)
        option: dict[str, object] = {
            "lifted": to_str(lifted),
            "propositions": props,
            "words": words,
            "confidence": round(r.confidence, 4),
        }
        if letter is not None:
            option["start"] = letter
        if r.source == "unfit":
            option["fits_words"] = False
        shown.append(option)
    said = options_in_words(shown)
    if not shown:
        said = "(no reading fits the command's words)"
    because = f" ({why})" if why else ""
    msg = (
        f"the command {utterance!r} is unclear{because}: did you mean {said}? "
        "Say which, or rephrase the command"
    )
    return AmbiguousReadingError(msg, tuple(shown), why)
