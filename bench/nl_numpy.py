"""Benchmark: the numpy run time against the torch model, utterance by utterance.

Every utterance of the evaluation sets (``nav-chat eval nl``'s) is read by
both backends in the same run, interleaved (so load on the machine hits both
alike). The table counts the utterances whose settled reading differs (the
record of ``Translation.to_dict``, or the error's, confidence rounded to
1e-3), the largest difference of the greedy reading's log-probability, and
the mean wall and CPU milliseconds per utterance of each backend.

Usage::

    python bench/nl_numpy.py [--size 1000] [--model models/nl]
"""

from __future__ import annotations

import argparse
import time
from typing import Any

from rich.console import Console
from rich.table import Table


def main() -> None:
    """Print the table (and the first differing utterances, if any)."""
    from navchat.errors import NavChatError
    from navchat.nl.training.evaluate import eval_sets
    from navchat.nl.translate import Translator

    parser = argparse.ArgumentParser()
    parser.add_argument("--model", default=None)
    parser.add_argument("--size", type=int, default=1000)
    args = parser.parse_args()
    backends = {b: Translator.load(args.model, backend=b) for b in ("numpy", "torch")}
    import torch

    torch.set_num_threads(1)  # as the torch translator read (the numpy one limits BLAS itself)

    def read(tr: Translator, text: str) -> tuple[Any, float | None, float, float]:
        w0, c0 = time.perf_counter(), time.process_time()
        try:
            rec: Any = tr.translate(text).to_dict()
        except NavChatError as err:
            rec = err.to_dict()
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        first: float | None = None
        if "confidence" in rec:
            rec["confidence"] = round(rec["confidence"], 3)
            first = tr.propose(text).first.logp  # not timed: the same greedy pass again
        return rec, first, wall, cpu

    table = Table("set", "n", "differ", "max |Δ logp|", "numpy ms (cpu)", "torch ms (cpu)")
    diffs: list[tuple[str, Any, Any]] = []
    for (name, split), examples in eval_sets(0, args.size).items():
        differ, gap = 0, 0.0
        spent = {b: [0.0, 0.0] for b in backends}
        for ex in examples:
            out = {}
            for b, tr in backends.items():
                rec, first, wall, cpu = read(tr, ex.utterance)
                out[b] = rec, first
                spent[b][0] += wall
                spent[b][1] += cpu
            (a, fa), (t, ft) = out["numpy"], out["torch"]
            if a != t:
                differ += 1
                diffs.append((ex.utterance, a, t))
            if fa is not None and ft is not None:
                gap = max(gap, abs(fa - ft))
        n = max(1, len(examples))
        ms = {b: f"{1000 * w / n:.1f} ({1000 * c / n:.1f})" for b, (w, c) in spent.items()}
        table.add_row(
            f"{name}/{split}", str(len(examples)), str(differ), f"{gap:.1e}",
            ms["numpy"], ms["torch"],
        )  # fmt: skip
    console = Console()
    console.print(table)
    for text, a, t in diffs[:10]:
        console.print(f"{text!r}\n  numpy {a}\n  torch {t}")


if __name__ == "__main__":
    main()
