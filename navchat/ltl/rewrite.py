"""Corrections of a reading that an operator asks for by name ("always avoid b").

English leaves one choice open more than any other: whether "avoid b" holds
on the way to the goal (``!b U a``, the reading convention) or for the whole
mission (``G(!b)``). These rewrites switch one avoided place between the two
without retyping the formula.

>>> from navchat.ltl.formula import parse, to_str
>>> to_str(avoid_always(parse("(!c U b) & F(b & F(a))"), "c"))
'G(!c) & F(b & F(a))'
>>> to_str(avoid_always(parse("!b U a"), "b"))
'F(a) & G(!b)'
>>> to_str(avoid_on_the_way(parse("F(a) & G(!b)"), "b"))
'F(a) & (!b U a)'
"""

from __future__ import annotations

from navchat.errors import BadInputError
from navchat.ltl.ast import Always, And, Eventually, Not, Prop, Until
from navchat.ltl.formula import Formula, to_str

__all__ = ["avoid_always", "avoid_on_the_way", "avoided_on_the_way"]


def _conjuncts(f: Formula) -> tuple[Formula, ...]:
    return f.args if isinstance(f, And) else (f,)


def _join(parts: list[Formula]) -> Formula:
    return parts[0] if len(parts) == 1 else And(tuple(parts))


def _avoids_until(part: Formula, letter: str) -> bool:
    return isinstance(part, Until) and part.left == Not(Prop(letter))


def _reaches(f: Formula, target: Formula) -> bool:
    """Whether ``f`` (an ``F`` chain such as ``F(b & F(a))``) requires ``target`` at some step."""
    if isinstance(f, Eventually):
        if f.arg == target:
            return True
        return any(_reaches(g, target) or g == target for g in _conjuncts(f.arg))
    return False


def avoided_on_the_way(f: Formula) -> list[str]:
    """Letters avoided only until something holds (``!b U x`` conjuncts), in order."""
    out = []
    for part in _conjuncts(f):
        if isinstance(part, Until) and isinstance(part.left, Not):
            inner = part.left.arg
            if isinstance(inner, Prop) and inner.name not in out:
                out.append(inner.name)
    return out


def avoid_always(f: Formula, letter: str) -> Formula:
    """``f`` with ``!letter U x`` read as ``F(x) & G(!letter)`` (avoided the whole time).

    Raises
    ------
    BadInputError
        When ``f`` does not avoid ``letter`` on the way to something.
    """
    parts = list(_conjuncts(f))
    if not any(_avoids_until(p, letter) for p in parts):
        msg = f"{to_str(f)} does not avoid {letter} on the way to a place; nothing to change"
        raise BadInputError(msg)
    new: list[Formula] = []
    for p in parts:
        if _avoids_until(p, letter):
            assert isinstance(p, Until)
            reach = Eventually(p.right)
            # "go through b on the way to a" already says b is reached.
            if not any(_reaches(q, p.right) for q in parts if q is not p):
                new.append(reach)
            new.append(Always(Not(Prop(letter))))
        else:
            new.append(p)
    return _join(new)


def avoid_on_the_way(f: Formula, letter: str, goal: str = "a") -> Formula:
    """``f`` with ``G(!letter)`` read as ``!letter U goal`` (avoided until the goal).

    Raises
    ------
    BadInputError
        When ``f`` does not always avoid ``letter``, or ``letter`` is the goal.
    """
    if letter == goal:
        msg = f"{letter} is the goal: it cannot be avoided until itself"
        raise BadInputError(msg)
    parts = list(_conjuncts(f))
    always = Always(Not(Prop(letter)))
    if always not in parts:
        msg = f"{to_str(f)} does not always avoid {letter}; nothing to change"
        raise BadInputError(msg)
    return _join([Until(Not(Prop(letter)), Prop(goal)) if p == always else p for p in parts])
