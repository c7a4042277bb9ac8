"""Parsers for the two surface syntaxes of LTLf (infix and Spot prefix)."""

from __future__ import annotations

import re
from collections.abc import Callable

from navchat.errors import BadFormulaError
from navchat.ltl.ast import (
    Always,
    And,
    Const,
    Equiv,
    Eventually,
    Formula,
    Implies,
    Next,
    Not,
    Or,
    Prop,
    Release,
    StrongRelease,
    Until,
    WeakNext,
    WeakUntil,
    flat,
)

__all__ = ["MAX_FORMULA_CHARS", "MAX_FORMULA_DEPTH", "parse", "parse_prefix"]

#: Longer or deeper formulas are refused before any work: no robot task needs them, and
#: recursion (here, in printing, in MONA) would fail on them slowly or not at all.
MAX_FORMULA_CHARS = 2000
MAX_FORMULA_DEPTH = 100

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
        return flat(Or, args)

    def conj(self) -> Formula:
        args = [self.temporal()]
        while self.peek() == "&":
            self.take()
            args.append(self.temporal())
        return flat(And, args)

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
        return _atom(tok)


def _atom(word: str) -> Formula:
    low = word.lower()
    if low in {"true", "tt"}:
        return Const(True)
    if low in {"false", "ff"}:
        return Const(False)
    if word != low:
        msg = f"unknown operator {word!r}: use ! & | -> <-> X WX F G U R W M and lower-case names"
        raise BadFormulaError(msg)
    return Prop(word)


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
    return _guarded(text, lambda: _Parser(text).parse())


def _children(f: Formula) -> tuple[Formula, ...]:
    kids = getattr(f, "args", None)
    if kids is not None:
        return tuple(kids)
    if hasattr(f, "arg"):
        return (getattr(f, "arg"),)  # noqa: B009 (the union has no common attribute)
    if hasattr(f, "left"):
        return (getattr(f, "left"), getattr(f, "right"))  # noqa: B009
    return ()


def _depth(f: Formula) -> int:
    """Nesting depth, without recursion (the tree may be deep)."""
    deepest, todo = 0, [(f, 1)]
    while todo:
        g, d = todo.pop()
        deepest = max(deepest, d)
        todo.extend((c, d + 1) for c in _children(g))
    return deepest


def _guarded(text: str, read: Callable[[], Formula]) -> Formula:
    """Run a parser on ``text`` within the size and depth limits."""
    if len(text) > MAX_FORMULA_CHARS:
        msg = (
            f"the formula is {len(text):,} characters long; at most {MAX_FORMULA_CHARS:,} "
            "are accepted: split the task"
        )
        raise BadFormulaError(msg)
    try:
        f = read()
    except RecursionError:
        f = None
    if f is None or _depth(f) > MAX_FORMULA_DEPTH:
        msg = f"the formula nests too deeply (at most {MAX_FORMULA_DEPTH} levels): simplify it"
        raise BadFormulaError(msg)
    return f


_PREFIX_UNARY: dict[str, Callable[[Formula], Formula]] = {
    "!": Not,
    "F": Eventually,
    "G": Always,
    "X": Next,
    "N": WeakNext,
}
_PREFIX_BINARY: dict[str, Callable[[Formula, Formula], Formula]] = {
    "&": lambda a, b: flat(And, [a, b]),
    "|": lambda a, b: flat(Or, [a, b]),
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

    def whole() -> Formula:
        f = rec()
        if pos != len(tokens):
            msg = f"prefix formula {text!r} has tokens left over after position {pos}"
            raise BadFormulaError(msg)
        return f

    return _guarded(text, whole)
