"""LTLf formulas to deterministic finite automata (paper section III-A, Definition 3).

The translation is ltlf2dfa's: it turns the formula into a MONA program, and
MONA builds the minimal DFA. ltlf2dfa itself writes that program into its own
package folder and silently returns a bogus automaton when ``mona`` is
missing, so this module only borrows its program generator, runs ``mona`` in a
fresh temporary directory per call, and parses MONA's transition listing.

Letters are sets of true propositions, coded as bit masks over
:attr:`DFA.props` (bit ``i`` set when ``props[i]`` is true).

Examples
--------
>>> from navchat.ltl.formula import parse
>>> d = to_dfa(parse("F(a)"))
>>> d.accepts([frozenset(), frozenset({"a"})])
True
>>> equivalent(parse("!(F(a))"), parse("G(!a)"))
True
"""

from __future__ import annotations

import functools
import re
import shutil
import subprocess
import tempfile
from collections import deque
from collections.abc import Collection, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navchat.errors import BadFormulaError, InternalError, MonaMissingError, UnsatisfiableError
from navchat.ltl.formula import Formula, parse, propositions, to_ltlf2dfa, to_str

__all__ = [
    "DFA",
    "agree_on",
    "equivalent",
    "to_dfa",
]

_MONA_TIMEOUT_S = 60
_MAX_PROPS = 12  # 4096 letters; the paper's tasks use at most 4


@dataclass(frozen=True, eq=False)
class DFA:
    """A complete deterministic finite automaton over sets of propositions.

    Attributes
    ----------
    props : tuple of str
        The propositions; letter bit ``i`` stands for ``props[i]``.
    table : ndarray of int16, shape (n_states, 2 ** len(props))
        ``table[q, letter]`` is the successor state (read-only).
    initial : int
        The state before any letter is read.
    accepting : frozenset of int
        Accepting states; a non-empty trace is accepted when it ends in one.
    """

    props: tuple[str, ...]
    table: NDArray[np.int16]
    initial: int
    accepting: frozenset[int]

    @property
    def n_states(self) -> int:
        """Number of states."""
        return int(self.table.shape[0])

    @property
    def n_letters(self) -> int:
        """Number of letters, ``2 ** len(props)``."""
        return int(self.table.shape[1])

    def letter(self, true_props: Collection[str]) -> int:
        """The bit mask of a set of true propositions (others are ignored)."""
        return sum(1 << i for i, p in enumerate(self.props) if p in true_props)

    def letter_set(self, mask: int) -> frozenset[str]:
        """The set of true propositions of a bit mask."""
        return frozenset(p for i, p in enumerate(self.props) if mask >> i & 1)

    def step(self, q: int, letter: int | Collection[str]) -> int:
        """The successor of ``q`` on a letter (mask or set of propositions)."""
        mask = letter if isinstance(letter, int | np.integer) else self.letter(letter)
        return int(self.table[q, int(mask)])

    def run(self, trace: Iterable[int | Collection[str]], q: int | None = None) -> int:
        """The state reached from ``q`` (default initial) after reading ``trace``."""
        state = self.initial if q is None else q
        for letter in trace:
            state = self.step(state, letter)
        return state

    def accepts(self, trace: Iterable[int | Collection[str]]) -> bool:
        """Whether a non-empty trace is accepted (LTLf semantics)."""
        items = list(trace)
        return bool(items) and self.run(items) in self.accepting

    def live_states(self, letters: Iterable[int] | None = None) -> frozenset[int]:
        """States from which an accepting state is reachable.

        Parameters
        ----------
        letters : iterable of int, optional
            Only these letters may be read (the ones the map can produce);
            all letters when omitted.
        """
        allowed = range(self.n_letters) if letters is None else sorted(set(letters))
        cols = self.table[:, list(allowed)] if allowed else np.zeros((self.n_states, 0), int)
        live = set(self.accepting)
        changed = True
        while changed:
            changed = False
            for q in range(self.n_states):
                if q not in live and any(int(t) in live for t in cols[q]):
                    live.add(q)
                    changed = True
        return frozenset(live)

    def sinks(self) -> frozenset[int]:
        """Rejecting states that no letter leaves (dead ends)."""
        return frozenset(
            q
            for q in range(self.n_states)
            if q not in self.accepting and bool(np.all(self.table[q] == q))
        )

    def reachable(self, q: int | None = None, letters: Iterable[int] | None = None) -> set[int]:
        """States reachable from ``q`` (default initial), optionally on given letters only."""
        allowed = list(range(self.n_letters)) if letters is None else sorted(set(letters))
        start = self.initial if q is None else q
        seen = {start}
        todo = deque([start])
        while todo:
            s = todo.popleft()
            for a in allowed:
                t = int(self.table[s, a])
                if t not in seen:
                    seen.add(t)
                    todo.append(t)
        return seen


def _mona_program(f: Formula) -> str:
    # ltlf2dfa's parser and MONA program generator; only the text is used.
    from ltlf2dfa.base import MonaProgram
    from ltlf2dfa.parser.ltlf import LTLfParser

    text = to_ltlf2dfa(f)
    try:
        parsed = _parser(LTLfParser)(text)
    except Exception as err:  # lark raises many types; all mean "cannot read"
        msg = f"ltlf2dfa cannot read the formula {to_str(f)!r}: {err}"
        raise BadFormulaError(msg) from err
    return str(MonaProgram(parsed).mona_program())


@functools.cache
def _parser(cls: type) -> Any:
    """One ltlf2dfa parser per process: building its grammar takes tens of milliseconds."""
    return cls()


def _run_mona(program: str) -> str:
    exe = shutil.which("mona")
    if exe is None:
        msg = (
            "the 'mona' program is not installed; LTLf formulas cannot be turned into automata "
            "(install it: apt-get install mona)"
        )
        raise MonaMissingError(msg)
    with tempfile.TemporaryDirectory(prefix="navchat-mona-") as tmp:
        path = Path(tmp) / "formula.mona"
        path.write_text(program, encoding="utf-8")
        try:
            done = subprocess.run(
                [exe, "-q", "-u", "-w", str(path)],
                capture_output=True,
                text=True,
                timeout=_MONA_TIMEOUT_S,
                check=False,
                cwd=tmp,
            )
        except subprocess.TimeoutExpired as err:
            msg = f"mona took longer than {_MONA_TIMEOUT_S} s; simplify the formula"
            raise BadFormulaError(msg) from err
    if "Transitions:" not in done.stdout:
        msg = f"mona failed (exit {done.returncode}): {done.stderr.strip() or done.stdout[-200:]}"
        raise InternalError(msg)
    return done.stdout


_STATE_LINE = re.compile(r"^State (\d+): ([01X]*) -> state (\d+)\s*$")


def _parse_mona(output: str, props: tuple[str, ...]) -> DFA:
    """Read MONA's listing; its state 0 is a dummy that reads no trace position."""
    free_line = re.search(r"free variables:([^\n]*)\n", output)
    free = free_line.group(1).split() if free_line else []
    bit_of = {p.upper(): i for i, p in enumerate(props)}
    acc_line = re.search(r"Accepting states:([^\n]*)\n", output)
    mona_acc = {int(s) for s in (acc_line.group(1).split() if acc_line else [])}
    count = re.search(r"Automaton has (\d+) state", output)
    if count is None:
        msg = "cannot read mona's automaton size"
        raise InternalError(msg)
    n_mona = int(count.group(1))
    n_letters = 1 << len(props)
    masks = np.arange(n_letters)
    table = np.full((max(n_mona - 1, 1), n_letters), -1, dtype=np.int16)
    for line in output.splitlines():
        m = _STATE_LINE.match(line)
        if m is None or int(m.group(1)) == 0:
            continue
        src, guard, dst = int(m.group(1)) - 1, m.group(2), int(m.group(3)) - 1
        hit = np.ones(n_letters, dtype=bool)
        for var, val in zip(free, guard, strict=False):
            if val == "X":
                continue
            bit = (masks >> bit_of[var]) & 1
            hit &= bit == int(val)
        table[src, hit] = dst
    if n_mona <= 1:  # unsatisfiable formulas come out as the single dummy state
        table[:] = 0
        return _freeze(props, table, 0, frozenset())
    if (table < 0).any():
        msg = "mona's automaton is not complete; this is a bug in reading its output"
        raise InternalError(msg)
    return _freeze(props, table, 0, frozenset(q - 1 for q in mona_acc if q > 0))


def _freeze(props: tuple[str, ...], table: NDArray[np.int16], q0: int, acc: frozenset[int]) -> DFA:
    table = np.ascontiguousarray(table, dtype=np.int16)
    table.setflags(write=False)
    return DFA(props=props, table=table, initial=q0, accepting=acc)


@functools.lru_cache(maxsize=256)
def _cached(text: str) -> DFA:
    import navchat.ltl.dfa_cache as dfa_cache  # on disk: MONA runs once per formula per machine

    hit = dfa_cache.load(text)
    if hit is not None:
        return _freeze(hit["props"], hit["table"], hit["initial"], hit["accepting"])
    f = parse(text)
    props = propositions(f)
    if len(props) > _MAX_PROPS:
        msg = f"the formula has {len(props)} propositions; at most {_MAX_PROPS} are supported"
        raise BadFormulaError(msg)
    dfa = _parse_mona(_run_mona(_mona_program(f)), props)
    dfa_cache.store(text, dfa.props, dfa.table, dfa.initial, dfa.accepting)
    return dfa


def to_dfa(f: Formula, *, check_satisfiable: bool = False) -> DFA:
    """Translate an LTLf formula into its minimal DFA (cached by canonical text).

    Parameters
    ----------
    f : Formula
        A lifted or grounded formula.
    check_satisfiable : bool
        Raise when no non-empty trace is accepted.

    Raises
    ------
    UnsatisfiableError
        When ``check_satisfiable`` and the formula accepts no finite trace.
    MonaMissingError
        When the ``mona`` program is not installed.
    BadFormulaError
        When the formula cannot be translated.
    """
    dfa = _cached(to_str(f))
    if check_satisfiable:
        after_one = {int(t) for t in dfa.table[dfa.initial]}
        if not any(q in dfa.live_states() for q in after_one):
            msg = f"the formula {to_str(f)!r} cannot be satisfied by any route"
            raise UnsatisfiableError(msg)
    return dfa


def equivalent(f: Formula, g: Formula) -> bool:
    """Whether two formulas accept the same non-empty finite traces.

    Breadth-first search over the product of their DFAs, on letters over the
    union of their propositions.

    Raises
    ------
    MonaMissingError
        When the ``mona`` program is not installed.
    """
    df, dg = to_dfa(f), to_dfa(g)
    union = tuple(dict.fromkeys(df.props + dg.props))
    letters = [
        frozenset(p for i, p in enumerate(union) if m >> i & 1) for m in range(1 << len(union))
    ]
    return agree_on(df, dg, letters)


def agree_on(
    df: DFA, dg: DFA, letters: list[frozenset[str]], *, end_on_acceptance: bool = False
) -> bool:
    """Whether two automata accept the same words over ``letters`` (product breadth-first).

    With ``end_on_acceptance`` a word stops at its first accepted prefix: the
    two must agree on when a task is done, not on what could follow it.
    """
    lf = [df.letter(s) for s in letters]
    lg = [dg.letter(s) for s in letters]
    start = (df.initial, dg.initial)
    seen = {start}
    todo = deque([start])
    while todo:
        a, b = todo.popleft()
        for x, y in zip(lf, lg, strict=True):
            nxt = (int(df.table[a, x]), int(dg.table[b, y]))
            done_f, done_g = nxt[0] in df.accepting, nxt[1] in dg.accepting
            if done_f != done_g:
                return False
            if end_on_acceptance and done_f:
                continue  # both done: the flight ends here
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return True
