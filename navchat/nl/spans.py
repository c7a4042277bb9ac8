"""Tidying the tagger's place spans into whole referring expressions.

The tagger reads word pieces; where it slips, it does so in a few ways that
English rules out: it splits one name at a hyphen or an apostrophe
("Elmgrove" + "Lloyd Brook"), it cuts a generic word off a name ("Whipple" +
"Brook", "the" + "ice rink"), or it takes a filler word for a place ("make
tracks for ...", "... asap", "Ok, Sutton"). A generic word such as "Brook"
cannot stand alone as a name, so it is joined to the name beside it; a filler
cannot be a place, so it is dropped. Two real names side by side ("Manchester
Stafford Springs") are left apart: only the tagger can tell those.

>>> text = "go to Elmgrove-Lloyd Brook, then Whipple Brook"
>>> [text[s:e] for s, e in tidy_spans(text, [(6, 14), (15, 26), (33, 40), (41, 46)])]
['Elmgrove-Lloyd Brook', 'Whipple Brook']
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from functools import cache
from importlib import resources

__all__ = ["GENERIC_WORDS", "MODIFIER_WORDS", "VERB_PHRASES", "tidy_spans"]


def _set(words: str) -> frozenset[str]:
    return frozenset(words.split())


# Place-type nouns: a name's head, never a name on its own.
GENERIC_WORDS = _set(
    """
    park pond lake hill hills woods wood brook river beach cemetery church school library
    hospital mill farm orchard bridge station reservoir marsh field common green mall airport
    course club marina lighthouse hall refuge area trail street avenue road boulevard lane
    drive place square plaza court parkway pike turnpike terrace forest center centre village
    falls springs heights corner corners junction crossing harbor harbour point neck island
    cove bay pier dam crest overlook rink arena tower quarry garage plant yard museum diner
    garden gardens preserve reservation sanctuary meadow meadows swamp grove ferry landing
    wharf dock port gate exit interchange highway route university college campus office store
    market shop depot terminal substation playground cathedral chapel temple synagogue mosque
    stadium theater theatre academy
    """
)
# Words that open a name but are not one ("the", "North", "St.").
MODIFIER_WORDS = _set(
    """
    the a an old new big little north south east west northeast northwest southeast southwest
    upper lower main central great grand st st. saint first second third
    """
)
# Whole spans that are never a place in a command: fillers, times, the robot itself.
_NOT_PLACES = _set(
    """
    ok okay right alright so now asap thanks thank please tracks route en steering traversing
    not non
    there here which who whom whose
    first then next later soon today tonight tomorrow immediately quickly directly straight
    robot drone truck van car rover uav quadcopter vehicle package parcel delivery cargo me us
    """
) | frozenset(
    f"{det} {noun}"
    for det in ("the", "this", "that", "my", "your", "our")
    for noun in _set(
        """
        robot drone truck van car rover uav quadcopter vehicle package parcel delivery cargo way
        route trip mission flight
        """
    )
)


@cache
def _generic_phrases() -> frozenset[str]:
    """Place-type phrases ("fire station", "town hall") from the generator's name parts."""
    text = resources.files("navchat.nl").joinpath("data/name_parts.json").read_text("utf-8")
    parts = json.loads(text)
    return frozenset(p.lower() for key in ("nouns", "types") for p in parts[key])


_NOT_PLACES |= frozenset(
    ("all costs", "all times", "any time", "any cost", "no point", "the way", "the whole way")
)
# Verbs of moving and searching: never a place, and never the start of one
# ("Find the pharmacy" names "the pharmacy").
VERB_PHRASES = _set(
    """
    find locate reach hit visit search seek explore survey inspect patrol scout tour check
    go head fly drive travel walk get come return leave enter pass cross avoid skip bypass
    stop swing drop pop make take bring deliver navigate proceed continue move ride run
    """
) | frozenset(
    w.strip()
    for w in """find me|go find|go and find|look for|search for|track down|swing by|stop by|
    stop at|drop by|pop over to|pop by|make your way to|make it to|head over to|head to|
    head for|get over to|
    get to|go to|go over to|fly to|fly over to|drive to|travel to|walk to|come to|check out|
    scout out|pay a visit to|find your way to|get yourself to|navigate to|proceed to|
    continue to|move to|ride to|run to|swing over to|zip over to|go past|go through""".split(  # noqa: SIM905
        "|"
    )
)
_LEADING_NOT = re.compile(r"(?-i:not|non)(?:\s+|-)(?=\S)")
# An ordinal said before a name ("first Lincoln, second Cumberland"): the order, not the name.
_LEADING_ORDINAL = re.compile(
    r"(?:second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth|next|last|lastly|finally)"
    r",?\s+(?=[A-Z0-9])"
)
_LEADING_VERB = re.compile(
    r"(?:"
    + "|".join(sorted((re.escape(v.strip()) for v in VERB_PHRASES), key=len, reverse=True))
    + r")\s+(?=(?:the|a|an|my|our|your|some|any|this|that)\s|(?-i:[A-Z0-9]))",
    re.IGNORECASE,
)
_ABBREVIATIONS = _set(
    """
    st ave rd mt ft dr jr sr blvd ln pkwy co inc
    """
)
_JOINERS = re.compile(r"[-'’/&]*")


def _words(text: str) -> list[str]:
    return [w.strip(".,") for w in text.lower().replace("-", " ").split()]


def _trim(text: str, s: int, e: int) -> tuple[int, int]:
    """Drop trailing punctuation that ends the sentence, not the name ("there.", "Boston,")."""
    while e > s and text[e - 1] in ',;:!?)"':
        e -= 1
    if e > s and text[e - 1] == ".":
        last = text[s : e - 1].split()[-1:] or [""]
        if last[0].lower() not in _ABBREVIATIONS and len(last[0]) > 1:
            e -= 1
    while s < e and text[s] in "(\"'":
        s += 1
    return s, e


_COMMA = re.compile(r"\s*,\s*")
# States after a place name, as people write them ("Scituate, RI", "Lincoln, Mass.").
_STATES = frozenset(
    {"ri", "r.i", "r.i.", "rhode island", "ma", "mass", "massachusetts", "ct", "conn"}
    | {"connecticut"}
)


def _joins(text: str, a: tuple[int, int], b: tuple[int, int]) -> bool:
    """Whether span ``a`` and the next span ``b`` are one name."""
    gap = text[a[1] : b[0]]
    if _COMMA.fullmatch(gap) and " ".join(_words(text[b[0] : b[1]])) in _STATES:
        return True  # "Scituate, RI": the state says which Scituate
    if _JOINERS.fullmatch(gap):
        return True  # "Elmgrove-Lloyd Brook", "St. John's" + "Brook" after widening
    if gap.strip():
        # "the" + "second" + "ice rink": only modifiers may sit between a
        # modifier-only span and the rest of its name.
        gap_words = _words(gap)
        return all(w in MODIFIER_WORDS for w in _words(text[a[0] : a[1]])) and all(
            w in MODIFIER_WORDS or w in GENERIC_WORDS for w in gap_words
        )
    first, second = _words(text[a[0] : a[1]]), _words(text[b[0] : b[1]])
    if all(w in MODIFIER_WORDS for w in first):
        return True  # "New" + "Braintree"
    # "Whipple" + "Brook", "the east falmouth" + "ranger station"; but not
    # "the beach" + "the park" (a new article starts a new name).
    if second[0] in ("the", "a", "an"):
        return False
    return all(w in GENERIC_WORDS for w in second) or " ".join(second) in _generic_phrases()


# "the school in Lincoln": a description placed by another place is one
# referring expression; grounding resolves it relative to its anchor.
_RELATION = re.compile(
    r"\s+(?:in|inside|within|near|next to|close to|around|outside(?: of)?|"
    r"(?:just )?(?:north|south|east|west) of)\s+",
    re.IGNORECASE,
)


def _described_by(text: str, a: tuple[int, int], b: tuple[int, int]) -> bool:
    """Whether ``a`` is a description ("the school") placed by ``b`` ("in Lincoln")."""
    if not _RELATION.fullmatch(text[a[1] : b[0]]):
        return False
    head = _words(text[a[0] : a[1]])
    return head[0] in ("the", "a", "an") or all(w in GENERIC_WORDS for w in head)


# Generic words that are never also a verb or a direction of the command
# ("crossing", "drive", "exit", "route" are both).
_TRAILING_HEADS = GENERIC_WORDS - _set(
    """
    crossing landing drive place route exit gate course point port dock shop store market
    office area field
    """
)


def _extend(text: str, s: int, e: int) -> tuple[int, int]:
    """Take in generic words the tagger left off the end ("Whipple-Union" + " Overlook")."""
    while True:
        m = re.match(r" ([A-Za-z]+)\b", text[e:])
        if m is None or m.group(1).lower() not in _TRAILING_HEADS:
            return s, e
        last = text[s:e].split()[-1]
        if m.group(1)[0].isupper() != last[0].isupper():
            return s, e  # "Boston park" is not "Boston Park"
        e += m.end()


def tidy_spans(text: str, spans: Sequence[tuple[int, int]]) -> list[tuple[int, int]]:
    """Whole referring expressions from the tagger's character ``spans`` (in order).

    Parts of one name are joined, a description and the place it is placed
    by become one expression ("the school in Lincoln"), trailing sentence
    punctuation is trimmed, and spans that are only fillers, modifiers or the
    vehicle are dropped.

    >>> text = "Ok Sutton, but bring the truck there asap"
    >>> [text[s:e] for s, e in tidy_spans(text, [(0, 2), (3, 10), (21, 30), (37, 41)])]
    ['Sutton']
    """
    trimmed = [_trim(text, s, e) for s, e in spans]
    merged: list[tuple[int, int]] = []
    for span in trimmed:
        if span[1] <= span[0]:
            continue
        if merged and (_joins(text, merged[-1], span) or _described_by(text, merged[-1], span)):
            merged[-1] = (merged[-1][0], span[1])
        else:
            merged.append(span)
    merged = [_extend(text, s, e) for s, e in merged]
    out = []
    for s, e in merged:
        m = _LEADING_VERB.match(text, s, e)
        if m is not None and (text[s].islower() or s == 0):
            s = m.end()  # "find the pharmacy", "Swing by Dunkin'" at the start
        m = _LEADING_NOT.match(text, s, e) or _LEADING_ORDINAL.match(text, s, e)
        if m is not None:
            s = m.end()  # "not yellow": the place is yellow; the words before it say not
        words = _words(text[s:e])
        if not words or " ".join(words) in _NOT_PLACES or " ".join(words) in VERB_PHRASES:
            continue
        if all(w in MODIFIER_WORDS for w in words):
            continue
        out.append((s, e))
    return out
