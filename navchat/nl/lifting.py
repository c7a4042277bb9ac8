"""Lifted formulas over mention placeholders: canonical order, tokens, letters, grammar.

The translation model reads an utterance whose place mentions are numbered in
the order they appear (``P1``, ``P2``, …) and writes a formula over those
numbers in Spot-style prefix tokens. This module holds everything about that
target language that is not learned:

* :func:`canonical` sorts the top-level conjuncts (until, eventually,
  always, other) so one meaning has one target;
* :func:`to_tokens` / :func:`from_tokens` convert to and from prefix tokens;
* :func:`assign_letters` renames mentions to the paper's letters (``a`` the
  goal, ``b`` a waypoint, ``c`` avoided until ``b``, ``d`` avoided always);
* :class:`Grammar` is the decoding constraint: every prefix it allows can be
  completed to a well-formed formula that uses every mention exactly as needed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from navchat.errors import BadFormulaError
from navchat.ltl.formula import (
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
    propositions,
    substitute,
)

__all__ = [
    "BINARY",
    "MAX_MENTIONS",
    "UNARY",
    "VOCAB",
    "Grammar",
    "assign_letters",
    "canonical",
    "from_tokens",
    "mention",
    "to_tokens",
]

MAX_MENTIONS = 6
UNARY = ("!", "F", "G", "X")
BINARY = ("&", "|", "U", "->", "<->")
PAD, BOS, EOS = "<pad>", "<s>", "</s>"
VOCAB: tuple[str, ...] = (
    PAD,
    BOS,
    EOS,
    *UNARY,
    *BINARY,
    *(f"p{i}" for i in range(1, MAX_MENTIONS + 1)),
)
_UNARY_CLS: dict[str, Callable[[Formula], Formula]] = {
    "!": Not,
    "F": Eventually,
    "G": Always,
    "X": Next,
}
_BINARY_CLS: dict[str, Callable[[Formula, Formula], Formula]] = {
    "U": Until,
    "->": Implies,
    "<->": Equiv,
}


def mention(i: int) -> str:
    """The proposition name of the ``i``-th mention (1-based)."""
    return f"p{i}"


def _rank(f: Formula) -> int:
    if isinstance(f, Until):
        return 0
    if isinstance(f, Eventually):
        return 1
    if isinstance(f, Always):
        return 2
    return 3


def _first_index(f: Formula) -> tuple[int, str]:
    props = propositions(f)
    if not props:
        return (0, "")
    name = props[0]
    return (int(name[1:]) if name[:1] == "p" and name[1:].isdigit() else 0, name)


def canonical(f: Formula) -> Formula:
    """Sort the top-level conjuncts: ``U`` first, then ``F``, ``G``, the rest.

    Ties keep the order of the first proposition, so ``F(b) & F(a)`` stays
    distinct from ``F(a) & F(b)`` only by naming, never by layout.
    """
    if not isinstance(f, And):
        return f
    args = sorted(f.args, key=lambda g: (_rank(g), _first_index(g)))
    return And(tuple(args))


def to_tokens(f: Formula) -> list[str]:
    """Prefix tokens of ``f`` (n-ary ``&``/``|`` nest to the right).

    Raises
    ------
    BadFormulaError
        When ``f`` uses an operator outside the model's vocabulary.
    """
    if isinstance(f, Prop):
        return [f.name]
    if isinstance(f, Not):
        return ["!", *to_tokens(f.arg)]
    if isinstance(f, Eventually):
        return ["F", *to_tokens(f.arg)]
    if isinstance(f, Always):
        return ["G", *to_tokens(f.arg)]
    if isinstance(f, Next):
        return ["X", *to_tokens(f.arg)]
    if isinstance(f, And | Or):
        op = "&" if isinstance(f, And) else "|"
        head, rest = f.args[0], f.args[1:]
        tail = rest[0] if len(rest) == 1 else type(f)(rest)
        return [op, *to_tokens(head), *to_tokens(tail)]
    if isinstance(f, Until | Implies | Equiv):
        op = {Until: "U", Implies: "->", Equiv: "<->"}[type(f)]
        return [op, *to_tokens(f.left), *to_tokens(f.right)]
    if isinstance(f, WeakNext | Release | WeakUntil | StrongRelease | Const):
        msg = f"operator of {type(f).__name__} is outside the translation model's vocabulary"
        raise BadFormulaError(msg)
    msg = f"cannot tokenise {f!r}"
    raise BadFormulaError(msg)


def from_tokens(tokens: Sequence[str]) -> Formula:
    """Inverse of :func:`to_tokens`.

    Raises
    ------
    BadFormulaError
        When the tokens do not form exactly one formula.
    """
    pos = 0

    def rec() -> Formula:
        nonlocal pos
        if pos >= len(tokens):
            msg = "token sequence ends before the formula is complete"
            raise BadFormulaError(msg)
        tok = tokens[pos]
        pos += 1
        if tok in _UNARY_CLS:
            return _UNARY_CLS[tok](rec())
        if tok in ("&", "|"):
            left = rec()
            right = rec()
            cls = And if tok == "&" else Or
            args: list[Formula] = []
            for g in (left, right):
                args.extend(g.args if isinstance(g, cls) else (g,))
            return cls(tuple(args))
        if tok in _BINARY_CLS:
            left = rec()
            return _BINARY_CLS[tok](left, rec())
        if tok.startswith("p") and tok[1:].isdigit():
            return Prop(tok)
        msg = f"unexpected token {tok!r}"
        raise BadFormulaError(msg)

    f = rec()
    if pos != len(tokens):
        msg = "tokens left over after a complete formula"
        raise BadFormulaError(msg)
    return f


def _roles(f: Formula) -> dict[str, tuple[int, int]]:
    """Per proposition: (max reach depth if positive else -1, negative kind)."""
    depth: dict[str, int] = {}
    neg: dict[str, int] = {}

    def walk(g: Formula, d: int, blocked: bool, negated: bool, in_until: bool) -> None:
        if isinstance(g, Prop):
            if negated:
                kind = 0 if in_until else 1
                neg[g.name] = min(neg.get(g.name, 9), kind)
            else:
                depth[g.name] = max(depth.get(g.name, -1), 0 if blocked else d)
        elif isinstance(g, Not):
            walk(g.arg, d, blocked, not negated, in_until)
        elif isinstance(g, Eventually):
            walk(g.arg, d + 1, blocked, negated, in_until)
        elif isinstance(g, And | Or):
            for a in g.args:
                walk(a, d, blocked, negated, in_until)
        elif isinstance(g, Until):
            walk(g.left, d, blocked, negated, True)
            walk(g.right, d + 1, blocked, negated, in_until)
        elif isinstance(g, Always | Next | WeakNext):
            walk(g.arg, d, True, negated, in_until)
        elif isinstance(g, Implies | Equiv | Release | WeakUntil | StrongRelease):
            walk(g.left, d, True, negated, in_until)
            walk(g.right, d, True, negated, in_until)

    walk(f, 0, False, False, False)
    names = propositions(f)
    return {n: (depth.get(n, -1), neg.get(n, 1)) for n in names}


def assign_letters(f: Formula) -> dict[str, str]:
    """Map mention names to the paper's letters.

    Places the formula reaches come first, the deepest (the final goal)
    first: ``a``; then places only ever avoided, those avoided until
    something before those avoided always. Ties keep the mention order.
    For the paper's seven templates this gives exactly the paper's letters.

    Examples
    --------
    >>> from navchat.ltl.formula import parse, to_str
    >>> m = assign_letters(parse("F(p1) & G(!p2)"))
    >>> m == {"p1": "a", "p2": "b"}
    True
    """
    roles = _roles(f)
    order = list(propositions(f))

    def key(name: str) -> tuple[int, int, int]:
        depth, kind = roles[name]
        if depth >= 0:
            return (0, -depth, order.index(name))
        return (1, kind, order.index(name))

    ranked = sorted(order, key=key)
    letters = "abcdefghijklmnopqrstuvwxyz"
    return {name: letters[i] for i, name in enumerate(ranked)}


def relabel(f: Formula) -> tuple[Formula, dict[str, str]]:
    """Canonical lifted formula in letters and the mention → letter map."""
    mapping = assign_letters(f)
    return canonical(substitute(f, mapping)), mapping


@dataclass
class Grammar:
    """Prefix-token decoding constraint for ``n`` mentions.

    ``allowed()`` lists the tokens that keep the prefix completable into a
    formula that uses every mention at least once within ``max_len`` tokens;
    the formula is complete (and decoding stops) when no operand is pending.
    """

    n: int
    max_len: int = 48
    need: int = 1
    length: int = 0
    used: set[int] = field(default_factory=set)

    def done(self) -> bool:
        """Whether the tokens so far form one complete formula."""
        return self.need == 0

    def allowed(self) -> list[str]:
        """Tokens allowed next."""
        if self.need == 0:
            return [EOS]
        unused = self.n - len(self.used)
        budget = self.max_len - self.length - 1  # tokens left after this one

        def fits(slots: int, left_unused: int) -> bool:
            # Fewest tokens that finish: one terminal per slot, and one more
            # binary operator plus terminal per mention that has no slot yet.
            least = slots if left_unused <= slots else 2 * left_unused - slots
            return least <= budget and (slots > 0 or left_unused == 0)

        out: list[str] = []
        if fits(self.need + 1, unused):
            out.extend(BINARY)
        if fits(self.need, unused):
            out.extend(UNARY)
        for i in range(1, self.n + 1):
            if fits(self.need - 1, unused - (0 if i in self.used else 1)):
                out.append(mention(i))
        return out

    def push(self, token: str) -> None:
        """Advance by one token.

        Raises
        ------
        BadFormulaError
            When the token is not allowed here.
        """
        if token not in self.allowed():
            msg = f"token {token!r} is not allowed here"
            raise BadFormulaError(msg)
        self.length += 1
        if token in BINARY:
            self.need += 1
        elif token in UNARY:
            pass
        else:
            self.need -= 1
            self.used.add(int(token[1:]))
