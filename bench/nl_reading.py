"""Benchmark: what the reading safety net costs per utterance.

Each utterance of the people's sets and the paper's readings is translated
twice in the same run, interleaved (so load on the machine hits both alike):
the baseline is greedy decoding with no roles check (the translator before
issue 10), the other the shipped path (a beam of 5, roles, the choice). The
ratio column is ``net / baseline``.

Usage::

    python bench/nl_reading.py [--model models/nl]
"""

from __future__ import annotations

import argparse
import contextlib
import statistics
import time

from rich.console import Console
from rich.table import Table


def main() -> None:
    """Print the table."""
    from navchat.errors import NavChatError
    from navchat.nl.training.datasets import checkset, paper_tasks, people
    from navchat.nl.translate import BEAM, Translator

    parser = argparse.ArgumentParser()
    parser.add_argument("--model", default=None)
    args = parser.parse_args()
    tr = Translator.load(args.model)

    def baseline(text: str) -> None:
        # The old path: the same encoder passes, greedy decoding, no check.
        tr.check_roles, tr.beam = False, 1
        try:
            tr.translate(text)
        finally:
            tr.check_roles, tr.beam = True, BEAM

    sets = {
        "paper/readme": [e.utterance for e in paper_tasks()],
        "people/dev": [e.utterance for e in people("dev")],
        "people/test": [e.utterance for e in people("test")],
        "people/check": [e.utterance for e in checkset()],
    }
    table = Table("set", "n", "greedy, no net: mean ms", "beam + roles: mean ms", "ratio")
    for name, texts in sets.items():
        base, net = [], []
        for text in texts:
            for fn, out in ((baseline, base), (tr.translate, net)):
                t0 = time.perf_counter()
                with contextlib.suppress(NavChatError):
                    fn(text)
                out.append(1000 * (time.perf_counter() - t0))
        b, n = statistics.fmean(base), statistics.fmean(net)
        table.add_row(name, str(len(texts)), f"{b:.1f}", f"{n:.1f}", f"{n / b:.2f}")
    Console().print(table)


if __name__ == "__main__":
    main()
