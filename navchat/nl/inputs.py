"""Checks on what the user typed, before and after the tagger reads it.

An utterance must be text, not empty, not too long, free of control
characters, in Latin script, and (once the places are taken out) made of
English words; each failure is a :class:`~navchat.errors.BadInputError` that
says what to do.
"""

from __future__ import annotations

import json
import re
import unicodedata
from functools import cache

from navchat.errors import BadInputError
from navchat.nl.vocabulary import phrases
from navchat.textcheck import check_text

__all__ = ["MAX_CHARS", "check_english", "check_no_times", "check_utterance"]

MAX_CHARS = 1000


def check_utterance(text: object) -> str:
    """Reject input no reading can come from; returns the text with tabs as spaces.

    Raises
    ------
    BadInputError
        For an empty utterance, one without words, one longer than
        ``MAX_CHARS``, one with control characters, or one not in Latin script.
    """
    text = check_text(text, "utterance", MAX_CHARS)
    letters = [ch for ch in text if ch.isalpha()]
    if not letters:
        msg = "the utterance has no words: type a command such as 'go to Boston'"
        raise BadInputError(msg)
    latin = sum(1 for ch in letters if ch.isascii() or "LATIN" in unicodedata.name(ch, ""))
    if latin / len(letters) < 0.7:
        msg = "the utterance is not in English: nav-chat understands English commands only"
        raise BadInputError(msg)
    return text


#: Everyday words of commands that the phrasing vocabulary may not hold.
_COMMON_WORDS = frozenset(
    """
    a an the to of in on at and or but not no never always go get me my you your i we us is
    are be been was it its this that there here from for with by via through into onto over
    under near far then first last after before until till while when if once every each
    all any some please thanks thank ok okay also just only now later soon again do does
    did don't dont can could would should must will shall let's lets want need like make
    sure keep stay avoid visit reach head take bring find way trip route path
    """.split()  # noqa: SIM905 (a word list reads better as prose)
)


@cache
def _english_words() -> frozenset[str]:
    data = phrases()
    text = json.dumps(data["macros"]) + json.dumps(data["patterns"]) + json.dumps(data)
    words = set(re.findall(r"[a-z']+", text.lower()))
    words |= _COMMON_WORDS
    return frozenset(words)


def check_english(text: str, spans: list[tuple[int, int]]) -> None:
    """Reject a command whose words outside the places are mostly not English.

    The tagger takes unknown foreign words for names, so a command made only
    of "places" (more than one) is not English either.
    """
    rest, pos = "", 0
    for s, e in spans:
        rest += " " + text[pos:s]
        pos = e
    rest += " " + text[pos:]
    words = re.findall(r"[^\W\d_]+(?:'[^\W\d_]+)?", rest.lower())
    known = sum(1 for w in words if w in _english_words())
    # A long command read as one big "place" with no instruction around it is
    # foreign text the tagger could not read ("aller à Boston s'il vous plaît").
    long_place = not words and len(text.split()) > 3
    only_places = not words and len(spans) > 1
    if only_places or long_place or (len(words) >= 2 and known / len(words) < 0.5):
        msg = "the utterance does not read as English: nav-chat understands English commands only"
        raise BadInputError(msg)


# A time of day or a meal, said as when (after "before", "by", "until"...): not a place.
_TIME = re.compile(
    r"(?:the\s+)?(?:sunset|sundown|sunrise|sunup|dawn|dusk|daybreak|nightfall|dark|noon|midday|"
    r"midnight|tonight|today|tomorrow|lunch(?:time)?|dinner(?:time)?|breakfast|morning|"
    r"afternoon|evening|night|weekend|\d{1,2}(?::\d\d)?\s*(?:am|pm|a\.m\.|p\.m\.)|"
    r"\d{1,2}\s*o'?clock)",
    re.IGNORECASE,
)
_WHEN = re.compile(
    r"\b(?:before|after|by|until|till|til|at|around|ahead of|no later than)\s*$", re.IGNORECASE
)


def check_no_times(text: str, spans: list[tuple[int, int]]) -> None:
    """Refuse a time the tagger took for a place ("reach Tiverton before sunset").

    nav-chat plans where the robot goes, not when; flying to a landmark
    called "Coastal Sunset" instead would be a route for a misread command.

    >>> check_no_times("go to Warren before sunset", [(6, 12), (20, 26)])
    Traceback (most recent call last):
    ...
    navchat.errors.BadInputError: 'before sunset' is a time, not a place: ...
    """
    for s, e in spans:
        when = _WHEN.search(text[:s])
        if when is not None and _TIME.fullmatch(text[s:e].strip()):
            said = f"{text[when.start() : s].strip()} {text[s:e].strip()}"
            msg = (
                f"{said!r} is a time, not a place: nav-chat plans where the robot goes, "
                "not when; leave it out of the command"
            )
            raise BadInputError(msg)
