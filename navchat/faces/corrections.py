"""Corrections in words to the current task of a chat.

After a plan, a line such as "no, avoid Cumberland too", "also go through
Smithfield", "and then come back", "instead of Warren go to Bristol" or "not
Lincoln, Cumberland" changes the task instead of starting a new one.
:func:`correct` turns such a line and the current reading into the new
reading and a sentence saying what changed; it returns None for a line that
is not a correction (a new command). Only lines that mark themselves as a
correction ("no", "also", "too", "instead", "not X, Y", "and then come back")
are taken, so "avoid Cumberland and go to Warren" stays a new command.

>>> from types import MappingProxyType
>>> from navchat.nl.translate import Translation
>>> t = Translation("go to Warren", "F(a)", MappingProxyType({"a": "Warren"}))
>>> new, said = correct("no, avoid Cumberland too", t)
>>> new.lifted, dict(new.propositions), said
('F(a) & G(!b)', {'a': 'Warren', 'b': 'Cumberland'}, "also never enter 'Cumberland' (b)")
"""

from __future__ import annotations

import re
from dataclasses import replace
from types import MappingProxyType

from navchat.ltl.formula import Always, And, Eventually, Formula, Not, Prop, parse, to_str
from navchat.nl.lifting import canonical
from navchat.nl.reading import add_return
from navchat.nl.translate import START_EXPRESSION, Translation

__all__ = ["correct"]

_PLACE = r"(?P<place>[^,;.!?]+?)"
_END = r"\s*(?:too|as well|also)?\s*[.!]?$"
_AVOID = re.compile(
    r"^(?:no[,.]?\s+|and\s+|also[,]?\s+|oh[,]?\s+|wait[,]?\s+)+(?:also\s+)?"
    r"(?:avoid|never enter|stay out of|keep out of|keep away from|stay away from|"
    r"don'?t (?:enter|go through|go into|fly over))\s+" + _PLACE + _END,
    re.IGNORECASE,
)
_AVOID_TOO = re.compile(
    r"^(?:avoid|never enter|stay out of|keep out of)\s+" + _PLACE + r"\s+(?:too|as well)\s*[.!]?$",
    re.IGNORECASE,
)
_VIA = re.compile(
    r"^(?:no[,.]?\s+|and\s+|also[,]?\s+)+(?:also\s+)?(?:go|fly|pass|drive)\s+(?:through|via|by)\s+"
    + _PLACE
    + r"(?:\s+(?:first|on the way))?"
    + _END,
    re.IGNORECASE,
)
_BACK = re.compile(
    r"^(?:and\s+|also\s+|no[,]?\s+)*(?:then\s+)?(?:come back|return(?: home| to the start)?|"
    r"and back)\s*(?:too|as well)?\s*[.!]?$",
    re.IGNORECASE,
)
_INSTEAD = re.compile(
    r"^(?:no[,.]?\s+)?instead of\s+(?P<old>[^,;]+?)[,]?\s+(?:go to|visit|use|fly to|head to)?\s*"
    r"(?P<new>[^,;.!?]+?)\s*[.!]?$",
    re.IGNORECASE,
)
_NOT_BUT = re.compile(
    r"^(?:no[,.]?\s+)?not\s+(?P<old>[^,;]+?)(?:,\s*|\s+but\s+)(?P<new>[^,;.!?]+?)\s*[.!]?$",
    re.IGNORECASE,
)


def _letter(t: Translation, expression: str) -> str | None:
    """The letter whose expression is ``expression`` (any case), if any."""
    key = " ".join(expression.lower().split())
    for letter, text in t.propositions.items():
        if " ".join(text.lower().split()) == key:
            return letter
    return None


def _new_letter(t: Translation) -> str:
    used = set(t.propositions)
    return next(c for c in "abcdefghijklmnopqrstuvwxyz" if c not in used)


def _and(f: Formula, g: Formula) -> Formula:
    """``f & g`` flat, without repeating a conjunct ``f`` has already."""
    args: list[Formula] = list(f.args) if isinstance(f, And) else [f]
    if to_str(g) not in {to_str(a) for a in args}:
        args.append(g)
    return args[0] if len(args) == 1 else And(tuple(args))


def _with(t: Translation, formula: Formula, props: dict[str, str], **kw: object) -> Translation:
    return replace(
        t,
        lifted=to_str(canonical(formula)),
        propositions=MappingProxyType(dict(sorted(props.items()))),
        source="corrected",
        **kw,  # type: ignore[arg-type]
    )


def _insert_before_goal(f: Formula, via: Prop) -> Formula | None:
    """``F(x & F(a))`` → ``F(x & F(via & F(a)))``: a stop before the final goal."""
    if not isinstance(f, Eventually):
        return None
    g = f.arg
    if isinstance(g, Prop):
        return Eventually(And((via, Eventually(g))))
    if isinstance(g, And) and len(g.args) == 2 and isinstance(g.args[0], Prop):
        inner = _insert_before_goal(g.args[1], via)
        return None if inner is None else Eventually(And((g.args[0], inner)))
    return None


def _add_via(f: Formula, via: Prop) -> Formula:
    parts: list[Formula] = list(f.args) if isinstance(f, And) else [f]
    for i, part in enumerate(parts):
        new = _insert_before_goal(part, via)
        if new is not None:
            parts[i] = new
            return parts[0] if len(parts) == 1 else And(tuple(parts))
    return _and(f, Eventually(via))


def correct(line: str, t: Translation) -> tuple[Translation, str] | None:
    """The corrected reading of the current task and what changed, or None.

    See the module docstring for the corrections understood.
    """
    text = line.strip()
    f = parse(t.lifted)
    props = dict(t.propositions)
    m = _AVOID.match(text) or _AVOID_TOO.match(text)
    if m is not None:
        place = m.group("place").strip()
        letter = _letter(t, place) or _new_letter(t)
        props.setdefault(letter, place)
        return _with(t, _and(f, Always(Not(Prop(letter)))), props), (
            f"also never enter {place!r} ({letter})"
        )
    m = _VIA.match(text)
    if m is not None:
        place = m.group("place").strip()
        letter = _letter(t, place) or _new_letter(t)
        props.setdefault(letter, place)
        return _with(t, _add_via(f, Prop(letter)), props), f"also go through {place!r} ({letter})"
    if _BACK.match(text) and t.start is None:
        letter = _new_letter(t)
        props[letter] = START_EXPRESSION
        return _with(t, add_return(f, letter), props, start=letter), "then come back to the start"
    m = _INSTEAD.match(text) or _NOT_BUT.match(text)
    if m is not None:
        old, new = m.group("old").strip(), m.group("new").strip()
        found = _letter(t, old)
        if found is None:
            return None
        props[found] = new
        return _with(t, f, props), f"{found} is now {new!r} instead of {old!r}"
    return None
