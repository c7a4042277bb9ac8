"""Held-out evaluation of a :class:`~navchat.nl.translate.Translator`.

Accuracy is semantic: the predicted and the gold formula are grounded (each
letter replaced by the words of its referring expression) and compared for
equivalence (DFA-based, :func:`navchat.ltl.dfa.equivalent`), so letter
names and conjunct order never matter, while a wrong or missing place does.
Span F1 counts exact character spans. Beside strict equivalence each row
has planner-equivalent accuracy (:mod:`navchat.nl.equivalence`: readings a
planner stopping at the goal cannot tell apart), the number of avoid/visit
flips (the harmful misreadings), and the share of utterances the translator
asked about (``ambiguous_reading``) instead of reading; an ambiguous reading
counts as a miss in both accuracies, never as a flip.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from navchat.errors import AmbiguousReadingError, NavChatError
from navchat.ltl.formula import Formula, parse, substitute
from navchat.nl.equivalence import flips, planner_equivalent
from navchat.nl.features import mention_numbers
from navchat.nl.training.datagen import Example, generate
from navchat.nl.training.datasets import checkset, cleanup, lang2ltl, paper_tasks, people
from navchat.nl.translate import Translation, Translator

__all__ = ["EvalRow", "eval_sets", "evaluate", "same_meaning"]


@dataclass(frozen=True)
class EvalRow:
    """Metrics of one dataset split."""

    dataset: str
    split: str
    n: int
    accuracy: float
    span_f1: float
    mean_ms: float
    p95_ms: float
    errors: tuple[tuple[str, str, str], ...]  # (utterance, gold, predicted), a few
    planner_accuracy: float = 0.0
    flips: int = 0
    ambiguous: float = 0.0


def _key(text: str) -> str:
    return " ".join(text.lower().split())


def _sorted(f: Formula) -> str:
    from navchat.ltl.formula import And, Or, to_str

    def norm(g: Formula) -> Formula:
        if isinstance(g, And | Or):
            return type(g)(tuple(sorted((norm(a) for a in g.args), key=to_str)))
        return g

    return to_str(norm(f))


def same_meaning(f: Formula, g: Formula) -> bool:
    """Equivalent formulas (DFA check; sorted canonical strings when MONA is missing)."""
    if _sorted(f) == _sorted(g):
        return True
    try:
        from navchat.ltl.dfa import equivalent
    except ImportError:
        return False
    try:
        return bool(equivalent(f, g))
    except NavChatError:
        return False


def _grounded(ex: Example) -> tuple[Formula, dict[str, str]]:
    numbers = mention_numbers(ex.utterance, ex.spans)
    ids: dict[str, str] = {}
    mapping: dict[str, str] = {}
    for (s, e), n in zip(ex.spans, numbers, strict=True):
        key = _key(ex.utterance[s:e])
        ids.setdefault(key, f"q{len(ids)}")
        mapping[f"p{n}"] = ids[key]
    return substitute(parse(ex.target), mapping), ids


@dataclass(frozen=True)
class _Score:
    strict: bool
    planner: bool
    flips: int
    tp: int
    npred: int
    ngold: int
    shown: str


def _score(ex: Example, t: Translation | None) -> _Score:
    gold_spans = set(ex.spans)
    if t is None:
        return _Score(False, False, 0, 0, 0, len(gold_spans), "(error)")
    pred_spans = {(s, e) for _, s, e in t.spans}
    tp = len(gold_spans & pred_spans)
    gold_f, ids = _grounded(ex)
    # A predicted place is the gold place its span overlaps most ("blue rooms" is
    # "blue room"); span F1 above still counts exact spans only.
    gold_ids = [ids[_key(ex.utterance[s:e])] for s, e in ex.spans]
    mapping: dict[str, str] = {}
    for letter, s, e in t.spans:
        overlap = [max(0, min(e, ge) - max(s, gs)) for gs, ge in ex.spans]
        best = gold_ids[overlap.index(max(overlap))] if overlap and max(overlap) > 0 else None
        if best is not None and best not in {v for k, v in mapping.items() if k != letter}:
            mapping.setdefault(letter, best)
        else:
            mapping.setdefault(letter, f"x_{letter}")
    if t.start is not None:
        mapping[t.start] = "start_point"
    pred_f = substitute(parse(t.lifted), mapping)
    strict = same_meaning(gold_f, pred_f)
    planner = strict or planner_equivalent(gold_f, pred_f)
    flipped = len(flips(gold_f, pred_f))
    return _Score(strict, planner, flipped, tp, len(pred_spans), len(gold_spans), t.lifted)


def eval_sets(seed: int = 0, size: int = 1000) -> dict[tuple[str, str], list[Example]]:
    """The held-out sets, each at most ``size`` rows (the pattern split a quarter of it).

    Generated splits, the converted datasets' validation parts, and the paper's
    112 tasks read from their README readings.
    """
    return {
        ("generated", "val_gen"): generate("val_gen", size, seed),
        ("generated", "val_family"): generate("val_family", size, seed),
        ("generated", "val_pattern"): generate("val_pattern", max(1, size // 4), seed),
        ("lang2ltl", "val"): lang2ltl("val", seed)[:size],
        ("cleanup", "val"): cleanup("val", seed)[:size],
        ("paper", "readme"): paper_tasks()[:size],
        ("people", "dev"): people("dev")[:size],
        ("people", "test"): people("test")[:size],
        ("people", "check"): checkset()[:size],
    }


def evaluate(
    tr: Translator,
    sets: dict[tuple[str, str], list[Example]],
    progress: Callable[[int], None] | None = None,
) -> list[EvalRow]:
    """Score ``tr`` on every set (``progress`` is called once per utterance)."""
    rows: list[EvalRow] = []
    for (name, split), examples in sets.items():
        ok = ok_planner = flipped = asked = tp = npred = ngold = 0
        times: list[float] = []
        errors: list[tuple[str, str, str]] = []
        for ex in examples:
            t0 = time.perf_counter()
            try:
                t: Translation | None = tr.translate(ex.utterance)
            except AmbiguousReadingError:
                t = None
                asked += 1
            except NavChatError:
                t = None
            times.append((time.perf_counter() - t0) * 1000)
            sc = _score(ex, t)
            ok, ok_planner, flipped = ok + sc.strict, ok_planner + sc.planner, flipped + sc.flips
            tp, npred, ngold = tp + sc.tp, npred + sc.npred, ngold + sc.ngold
            if not sc.strict and len(errors) < 8:
                errors.append((ex.utterance, ex.target, sc.shown))
            if progress is not None:
                progress(1)
        prec = tp / npred if npred else 0.0
        rec = tp / ngold if ngold else 0.0
        f1 = 2 * prec * rec / (prec + rec) if prec + rec else 0.0
        n = max(1, len(examples))
        rows.append(
            EvalRow(
                name,
                split,
                len(examples),
                ok / n,
                f1,
                statistics.fmean(times) if times else 0.0,
                _p95(times),
                tuple(errors),
                planner_accuracy=ok_planner / n,
                flips=flipped,
                ambiguous=asked / n,
            )
        )
    return rows


def _p95(values: Sequence[float]) -> float:
    if not values:
        return 0.0
    s = sorted(values)
    return s[min(len(s) - 1, round(0.95 * (len(s) - 1)))]
