"""N-best constrained decoding: a beam over the grammar-allowed formulas.

Greedy decoding returns one reading and no sense of how sure it is. Here the
decoder keeps the ``width`` most probable prefixes at every step (each one a
row of a batch, so a step costs about what one greedy step costs), with the
decoding grammar applied to every row: every finished candidate is a
well-formed formula over every mention. A candidate's score is its
log-probability under the grammar-constrained distribution (at each step the
softmax over the tokens the grammar allows), so the scores of different
candidates compare. Greedy decoding (:func:`greedy_decode`) is the same
softmax, one row, best token each step. Both run on any :class:`Steps`
(the numpy network's at run time; a test's torch reference), in numpy.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from navchat.minilm.npops import log_softmax
from navchat.nl.lifting import EOS, VOCAB, Grammar

__all__ = ["RANGE", "Candidate", "Steps", "beam_decode", "greedy_decode"]

_TOK = {t: i for i, t in enumerate(VOCAB)}
RANGE = 4.0  # natural-log range kept below the best finished candidate (a factor of ~55)


@dataclass(frozen=True)
class Candidate:
    """One decoded formula: prefix tokens over mentions and its log-probability."""

    tokens: tuple[str, ...]
    logp: float


class Steps(Protocol):
    """A decoder fed one token per prefix at a time (:class:`navchat.nl.npnet.NumpySteps`)."""

    def step(self, tokens: list[int]) -> NDArray[Any]:
        """Feed one token per row; the next-token logits ``(B, V)``."""

    def reorder(self, rows: list[int]) -> None:
        """Keep (and repeat) the rows ``rows``, in that order."""


def greedy_decode(steps: Steps, n: int, max_len: int) -> Candidate:
    """The greedy reading and its log-probability under the grammar-constrained softmax.

    Parameters
    ----------
    steps : Steps
        A fresh decoder of the utterance.
    n : int
        Number of mentions (the reading uses each of them).
    max_len : int
        Most tokens a reading may have.
    """
    grammar = Grammar(n, max_len=max_len)
    logits = steps.step([_TOK["<s>"]])[0]
    out: list[str] = []
    logp = 0.0
    while not grammar.done():
        allowed = [t for t in grammar.allowed() if t != EOS]
        scores = log_softmax(logits[[_TOK[t] for t in allowed]])
        i = int(scores.argmax())
        best = allowed[i]
        logp += float(scores[i])
        grammar.push(best)
        out.append(best)
        if not grammar.done():
            logits = steps.step([_TOK[best]])[0]
    return Candidate(tuple(out), logp)


def beam_decode(steps: Steps, n: int, max_len: int, width: int = 5) -> list[Candidate]:
    """The ``width`` most probable grammar-allowed formulas, best first.

    Parameters
    ----------
    steps : Steps
        A fresh decoder of the utterance.
    n : int
        Number of mentions (every candidate uses each of them).
    max_len : int
        Most tokens a formula may have.
    width : int
        Prefixes kept per step, and candidates returned at most.
    """
    alive: list[tuple[list[str], float, Grammar]] = [([], 0.0, Grammar(n, max_len))]
    logits = steps.step([_TOK["<s>"]])
    done: list[Candidate] = []
    v = logits.shape[-1]
    while alive:
        # Grammar-constrained log-probabilities of every row at once.
        allowed = [[t for t in g.allowed() if t != EOS] for _, _, g in alive]
        mask = np.full((len(alive), v), -np.inf)
        for row, toks in enumerate(allowed):
            mask[row, [_TOK[t] for t in toks]] = 0.0
        scores = log_softmax(logits + mask) + np.asarray([lp for _, lp, _ in alive])[:, None]
        flat_scores = scores.ravel()
        k = min(2 * width, int(np.isfinite(flat_scores).sum()))
        top = np.argsort(-flat_scores, kind="stable")[:k]
        rows: list[int] = []
        nxt: list[tuple[list[str], float, Grammar]] = []
        for score, flat in zip(flat_scores[top].tolist(), top.tolist(), strict=True):
            if score <= _floor(done, width):
                break  # scores only fall: nothing left can enter the n-best
            row, token = divmod(flat, v)
            tokens, _, grammar = alive[row]
            g = _clone(grammar)
            g.push(VOCAB[token])
            if g.done():
                done.append(Candidate((*tokens, VOCAB[token]), score))
                done.sort(key=lambda c: -c.logp)
                del done[width:]
            elif len(nxt) < width:
                rows.append(row)
                nxt.append(([*tokens, VOCAB[token]], score, g))
        if not nxt:
            break
        steps.reorder(rows)
        alive = nxt
        logits = steps.step([_TOK[t[-1]] for t, _, _ in nxt])
    return done


def _floor(done: list[Candidate], width: int) -> float:
    """The score a prefix must beat to matter.

    It must be able to enter the n-best, and be within a factor of
    :data:`RANGE` of the best finished candidate: a reading fifty times less
    probable than another can never make the choice between them a close call.
    """
    worst = done[-1].logp if len(done) >= width else float("-inf")
    return max(worst, done[0].logp - RANGE) if done else worst


def _clone(g: Grammar) -> Grammar:
    return Grammar(g.n, g.max_len, g.need, g.length, set(g.used))
