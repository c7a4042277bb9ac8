"""LTLf formulas as small immutable trees (the syntax tree of :mod:`navchat.ltl.formula`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

__all__ = [
    "Always",
    "And",
    "Const",
    "Equiv",
    "Eventually",
    "Formula",
    "Implies",
    "Next",
    "Not",
    "Or",
    "Prop",
    "Release",
    "StrongRelease",
    "Until",
    "WeakNext",
    "WeakUntil",
    "flat",
    "propositions",
    "substitute",
]


@dataclass(frozen=True)
class Prop:
    """An atomic proposition."""

    name: str


@dataclass(frozen=True)
class Const:
    """``true`` or ``false``."""

    value: bool


@dataclass(frozen=True)
class Not:
    """Negation."""

    arg: Formula


@dataclass(frozen=True)
class And:
    """Conjunction of two or more formulas (kept flat)."""

    args: tuple[Formula, ...]


@dataclass(frozen=True)
class Or:
    """Disjunction of two or more formulas (kept flat)."""

    args: tuple[Formula, ...]


@dataclass(frozen=True)
class Implies:
    """``left -> right``."""

    left: Formula
    right: Formula


@dataclass(frozen=True)
class Equiv:
    """``left <-> right``."""

    left: Formula
    right: Formula


@dataclass(frozen=True)
class Next:
    """Strong next ``X``: there is a next step and ``arg`` holds there."""

    arg: Formula


@dataclass(frozen=True)
class WeakNext:
    """Weak next ``WX``: at the last step true, else ``arg`` holds next."""

    arg: Formula


@dataclass(frozen=True)
class Eventually:
    """``F``: ``arg`` holds now or at some later step."""

    arg: Formula


@dataclass(frozen=True)
class Always:
    """``G``: ``arg`` holds now and at every later step."""

    arg: Formula


@dataclass(frozen=True)
class Until:
    """Strong until ``U``."""

    left: Formula
    right: Formula


@dataclass(frozen=True)
class Release:
    """Weak release ``R`` (dual of ``U``)."""

    left: Formula
    right: Formula


@dataclass(frozen=True)
class WeakUntil:
    """Weak until ``W``: ``(left U right) | G(left)``."""

    left: Formula
    right: Formula


@dataclass(frozen=True)
class StrongRelease:
    """Strong release ``M``: ``right U (left & right)``."""

    left: Formula
    right: Formula


Formula = (
    Prop
    | Const
    | Not
    | And
    | Or
    | Implies
    | Equiv
    | Next
    | WeakNext
    | Eventually
    | Always
    | Until
    | Release
    | WeakUntil
    | StrongRelease
)


def flat(cls: type[And] | type[Or], args: Sequence[Formula]) -> Formula:
    if len(args) == 1:
        return args[0]
    flat: list[Formula] = []
    for a in args:
        flat.extend(a.args if isinstance(a, cls) else (a,))
    return cls(tuple(flat))


def propositions(f: Formula) -> tuple[str, ...]:
    """The propositions of ``f`` in order of first appearance."""
    seen: dict[str, None] = {}

    def walk(g: Formula) -> None:
        if isinstance(g, Prop):
            seen.setdefault(g.name, None)
        elif isinstance(g, And | Or):
            for a in g.args:
                walk(a)
        elif isinstance(g, Not | Next | WeakNext | Eventually | Always):
            walk(g.arg)
        elif not isinstance(g, Const):
            walk(g.left)
            walk(g.right)

    walk(f)
    return tuple(seen)


def substitute(f: Formula, mapping: Mapping[str, str]) -> Formula:
    """Rename propositions (lifted ↔ grounded); names not in ``mapping`` stay.

    Examples
    --------
    >>> from navchat.ltl.formula import parse, to_str
    >>> to_str(substitute(parse("F(a) & G(!b)"), {"a": "boston", "b": "lincoln"}))
    'F(boston) & G(!lincoln)'
    """
    if isinstance(f, Prop):
        return Prop(mapping.get(f.name, f.name))
    if isinstance(f, Const):
        return f
    if isinstance(f, And | Or):
        return type(f)(tuple(substitute(a, mapping) for a in f.args))
    if isinstance(f, Not | Next | WeakNext | Eventually | Always):
        return type(f)(substitute(f.arg, mapping))
    return type(f)(substitute(f.left, mapping), substitute(f.right, mapping))
