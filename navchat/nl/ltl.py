"""LTLf syntax: formulas as small immutable trees, parsing, printing, semantics.

Two surface syntaxes are read:

* infix, as in the paper and ltlf2dfa: ``F(b & F(a)) & G(!c)``, ``~b U a``;
* Spot prefix, as in the Lang2LTL datasets: ``& F a G ! b``.

Operators, loosest first: ``<->``, ``->``, ``|``, ``&``, then the binary
temporal ``U R W M`` (right associative), then the unary ``! ~ X WX N F G``.
Propositions are lower-case identifiers (``a``, ``landmark_1``).

Examples
--------
>>> f = parse("F(a) & G(~b)")
>>> to_str(f)
'F(a) & G(!b)'
>>> propositions(f)
('a', 'b')
>>> evaluate(parse("!b U a"), [set(), {"a"}])
True
>>> to_str(parse_prefix("& F a G ! b"))
'F(a) & G(!b)'
"""

from __future__ import annotations

import re
from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import dataclass

from navchat.errors import BadFormulaError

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
    "evaluate",
    "parse",
    "parse_prefix",
    "propositions",
    "substitute",
    "to_ltlf2dfa",
    "to_str",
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

_UNARY: dict[str, Callable[[Formula], Formula]] = {
    "!": Not,
    "~": Not,
    "X": Next,
    "WX": WeakNext,
    "N": WeakNext,
    "F": Eventually,
    "G": Always,
}
_TEMPORAL_BINARY: dict[str, Callable[[Formula, Formula], Formula]] = {
    "U": Until,
    "R": Release,
    "W": WeakUntil,
    "M": StrongRelease,
}
_TOKEN = re.compile(
    r"\s*(?:(?P<op><->|->|=>|&&|\|\||[!~&|()])|(?P<word>[A-Za-z_][A-Za-z0-9_]*)|(?P<bad>\S))"
)
_RESERVED = {"true", "false", "tt", "ff"}


def _tokenize(text: str) -> list[tuple[str, int]]:
    tokens: list[tuple[str, int]] = []
    pos = 0
    text = text.rstrip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:  # only trailing white space is left
            break
        if m.group("bad") is not None:
            bad, at = m.group("bad"), m.start("bad")
            msg = f"unexpected character {bad!r} at position {at} of the formula"
            raise BadFormulaError(msg)
        tok = m.group("op") or m.group("word")
        tok = {"&&": "&", "||": "|", "=>": "->"}.get(tok, tok)
        tokens.append((tok, m.start()))
        pos = m.end()
    return tokens


class _Parser:
    def __init__(self, text: str) -> None:
        self.text = text
        self.tokens = _tokenize(text)
        self.i = 0

    def peek(self) -> str | None:
        return self.tokens[self.i][0] if self.i < len(self.tokens) else None

    def take(self) -> str:
        tok = self.peek()
        if tok is None:
            msg = f"formula {self.text!r} ends too early: an operand is missing at the end"
            raise BadFormulaError(msg)
        self.i += 1
        return tok

    def fail(self, what: str) -> BadFormulaError:
        pos = self.tokens[self.i][1] if self.i < len(self.tokens) else len(self.text)
        return BadFormulaError(f"{what} at position {pos} of formula {self.text!r}")

    def parse(self) -> Formula:
        if not self.tokens:
            msg = "the formula is empty: write one such as 'F(a) & G(!b)'"
            raise BadFormulaError(msg)
        f = self.equiv()
        if self.peek() is not None:
            raise self.fail(f"unexpected {self.peek()!r}")
        return f

    def equiv(self) -> Formula:
        left = self.implies()
        while self.peek() == "<->":
            self.take()
            left = Equiv(left, self.implies())
        return left

    def implies(self) -> Formula:
        left = self.disj()
        if self.peek() == "->":
            self.take()
            return Implies(left, self.implies())
        return left

    def disj(self) -> Formula:
        args = [self.conj()]
        while self.peek() == "|":
            self.take()
            args.append(self.conj())
        return _flat(Or, args)

    def conj(self) -> Formula:
        args = [self.temporal()]
        while self.peek() == "&":
            self.take()
            args.append(self.temporal())
        return _flat(And, args)

    def temporal(self) -> Formula:
        left = self.unary()
        tok = self.peek()
        if tok in _TEMPORAL_BINARY:
            self.take()
            return _TEMPORAL_BINARY[tok](left, self.temporal())
        return left

    def unary(self) -> Formula:
        tok = self.peek()
        if tok is None:
            raise self.fail("an operand is missing")
        if tok in _UNARY:
            self.take()
            return _UNARY[tok](self.unary())
        if tok == "(":
            self.take()
            inner = self.equiv()
            if self.peek() != ")":
                raise self.fail("a closing ')' is missing")
            self.take()
            return inner
        if tok in {")", "&", "|", "->", "<->"} or tok in _TEMPORAL_BINARY:
            raise self.fail(f"an operand is missing before {tok!r}")
        self.take()
        return _atom(tok, self)


def _atom(word: str, parser: _Parser | None = None) -> Formula:
    low = word.lower()
    if low in {"true", "tt"}:
        return Const(True)
    if low in {"false", "ff"}:
        return Const(False)
    if word != low:
        msg = f"unknown operator {word!r}: use ! & | -> <-> X WX F G U R W M and lower-case names"
        raise BadFormulaError(msg)
    return Prop(word)


def _flat(cls: type[And] | type[Or], args: Sequence[Formula]) -> Formula:
    if len(args) == 1:
        return args[0]
    flat: list[Formula] = []
    for a in args:
        flat.extend(a.args if isinstance(a, cls) else (a,))
    return cls(tuple(flat))


def parse(text: str) -> Formula:
    """Parse an infix LTLf formula.

    Raises
    ------
    BadFormulaError
        When the text is not a well-formed formula; the message names the spot.

    Examples
    --------
    >>> parse("(!c U b) & F(b & F(a))") == parse("(~c U b) && F (b && F a)")
    True
    """
    return _Parser(text).parse()


_PREFIX_UNARY: dict[str, Callable[[Formula], Formula]] = {
    "!": Not,
    "F": Eventually,
    "G": Always,
    "X": Next,
    "N": WeakNext,
}
_PREFIX_BINARY: dict[str, Callable[[Formula, Formula], Formula]] = {
    "&": lambda a, b: _flat(And, [a, b]),
    "|": lambda a, b: _flat(Or, [a, b]),
    "i": Implies,
    "e": Equiv,
    "U": Until,
    "R": Release,
    "W": WeakUntil,
    "M": StrongRelease,
}


def parse_prefix(text: str) -> Formula:
    """Parse a Spot prefix formula, as written in the Lang2LTL datasets.

    Any token that is not an operator is a proposition (lower-cased).

    Raises
    ------
    BadFormulaError
        When operands are missing or left over.
    """
    tokens = text.split()
    pos = 0

    def rec() -> Formula:
        nonlocal pos
        if pos >= len(tokens):
            msg = f"prefix formula {text!r} ends too early"
            raise BadFormulaError(msg)
        tok = tokens[pos]
        pos += 1
        if tok in _PREFIX_UNARY:
            return _PREFIX_UNARY[tok](rec())
        if tok in _PREFIX_BINARY:
            left = rec()
            return _PREFIX_BINARY[tok](left, rec())
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", tok):
            msg = f"unexpected token {tok!r} in prefix formula {text!r}"
            raise BadFormulaError(msg)
        return _atom(tok.lower())

    f = rec()
    if pos != len(tokens):
        msg = f"prefix formula {text!r} has tokens left over after position {pos}"
        raise BadFormulaError(msg)
    return f


_BINARY_SYMBOL = {Until: "U", Release: "R", WeakUntil: "W", StrongRelease: "M"}
_UNARY_SYMBOL = {Next: "X", WeakNext: "WX", Eventually: "F", Always: "G"}


def to_str(f: Formula) -> str:
    """Print a formula canonically, in the paper's style.

    Unary temporal operators take parentheses (``F(a)``), negation of an atom
    does not (``!a``), and binary temporal operators are parenthesised
    whenever they sit inside another binary operator.
    """
    return _show(f, top=True)


def _show(f: Formula, top: bool = False) -> str:
    if isinstance(f, Prop):
        return f.name
    if isinstance(f, Const):
        return "true" if f.value else "false"
    if isinstance(f, Not):
        inner = _show(f.arg, top=True)
        simple = isinstance(f.arg, Prop | Const | Not) or type(f.arg) in _UNARY_SYMBOL
        return f"!{inner}" if simple else f"!({inner})"
    if type(f) in _UNARY_SYMBOL:
        return f"{_UNARY_SYMBOL[type(f)]}({_show(f.arg, top=True)})"  # type: ignore[union-attr]
    if isinstance(f, And | Or):
        sep = " & " if isinstance(f, And) else " | "
        parts = []
        for a in f.args:
            s = _show(a, top=True)
            if not _is_simple(a):
                s = f"({s})"
            parts.append(s)
        out = sep.join(parts)
        return out if top or isinstance(f, And) else f"({out})"
    if isinstance(f, Implies | Equiv):
        sym = "->" if isinstance(f, Implies) else "<->"
        out = f"{_show(f.left)} {sym} {_show(f.right)}"
        return out if top else f"({out})"
    sym = _BINARY_SYMBOL[type(f)]
    left, right = _show(f.left), _show(f.right)  # type: ignore[union-attr]
    if not _is_simple(f.left):  # type: ignore[union-attr]
        left = f"({left})"
    if not _is_simple(f.right) and type(f.right) not in _BINARY_SYMBOL:  # type: ignore[union-attr]
        right = f"({right})"
    out = f"{left} {sym} {right}"
    return out if top else f"({out})"


def _is_simple(f: Formula) -> bool:
    return isinstance(f, Prop | Const | Not) or type(f) in _UNARY_SYMBOL


def to_ltlf2dfa(f: Formula) -> str:
    """Print fully parenthesised for ltlf2dfa (and MONA), with ``WX`` for weak next."""
    if isinstance(f, Prop):
        return f.name
    if isinstance(f, Const):
        return "true" if f.value else "false"
    if isinstance(f, Not):
        return f"!({to_ltlf2dfa(f.arg)})"
    if isinstance(f, And | Or):
        sep = " & " if isinstance(f, And) else " | "
        return "(" + sep.join(to_ltlf2dfa(a) for a in f.args) + ")"
    if isinstance(f, Implies):
        return f"({to_ltlf2dfa(f.left)} -> {to_ltlf2dfa(f.right)})"
    if isinstance(f, Equiv):
        return f"({to_ltlf2dfa(f.left)} <-> {to_ltlf2dfa(f.right)})"
    if isinstance(f, WeakUntil):  # ltlf2dfa has no W
        return to_ltlf2dfa(Or((Until(f.left, f.right), Always(f.left))))
    if isinstance(f, StrongRelease):  # nor M
        return to_ltlf2dfa(Until(f.right, And((f.left, f.right))))
    if type(f) in _UNARY_SYMBOL:
        return f"{_UNARY_SYMBOL[type(f)]}({to_ltlf2dfa(f.arg)})"  # type: ignore[union-attr]
    sym = _BINARY_SYMBOL[type(f)]
    return f"({to_ltlf2dfa(f.left)} {sym} {to_ltlf2dfa(f.right)})"  # type: ignore[union-attr]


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


def evaluate(f: Formula, trace: Sequence[Collection[str]]) -> bool:
    """Whether the finite trace satisfies ``f`` at its first step (LTLf semantics).

    ``trace[i]`` is the set of propositions true at step ``i``. Strong next is
    false at the last step, weak next true.

    Raises
    ------
    ValueError
        When the trace is empty (LTLf traces have at least one step).
    """
    if len(trace) == 0:
        msg = "an LTLf trace needs at least one step"
        raise ValueError(msg)
    return _holds(f, [frozenset(s) for s in trace])[0]


def _holds(f: Formula, trace: list[frozenset[str]]) -> list[bool]:
    n = len(trace)
    if isinstance(f, Prop):
        return [f.name in s for s in trace]
    if isinstance(f, Const):
        return [f.value] * n
    if isinstance(f, Not):
        return [not v for v in _holds(f.arg, trace)]
    if isinstance(f, And | Or):
        cols = [_holds(a, trace) for a in f.args]
        agg = all if isinstance(f, And) else any
        return [agg(c[i] for c in cols) for i in range(n)]
    if isinstance(f, Implies):
        a, b = _holds(f.left, trace), _holds(f.right, trace)
        return [(not x) or y for x, y in zip(a, b, strict=True)]
    if isinstance(f, Equiv):
        a, b = _holds(f.left, trace), _holds(f.right, trace)
        return [x == y for x, y in zip(a, b, strict=True)]
    if isinstance(f, Next | WeakNext):
        a = _holds(f.arg, trace)
        return [*a[1:], isinstance(f, WeakNext)]
    out = [False] * n
    if isinstance(f, Eventually | Always):
        a = _holds(f.arg, trace)
        acc = isinstance(f, Always)
        for i in range(n - 1, -1, -1):
            acc = (acc or a[i]) if isinstance(f, Eventually) else (acc and a[i])
            out[i] = acc
        return out
    left, right = _holds(f.left, trace), _holds(f.right, trace)
    if isinstance(f, WeakUntil):
        strong = _holds(Until(f.left, f.right), trace)
        always = _holds(Always(f.left), trace)
        return [s or g for s, g in zip(strong, always, strict=True)]
    if isinstance(f, StrongRelease):
        return _holds(Until(f.right, And((f.left, f.right))), trace)
    nxt = isinstance(f, Release)  # value "after the end": U false, R true
    for i in range(n - 1, -1, -1):
        nxt = (
            (right[i] or (left[i] and nxt))
            if isinstance(f, Until)
            else (right[i] and (left[i] or nxt))
        )
        out[i] = nxt
    return out
