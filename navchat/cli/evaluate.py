"""``nav-chat eval ...``: accuracy tables of the parts (``eval nl``, ``eval ground``)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

from navchat.cli.nl import ModelOption, translator
from navchat.errors import BadInputError

__all__ = ["eval_app", "register"]

eval_app = typer.Typer(name="eval", help="Evaluate a part of nav-chat.", no_args_is_help=True)


def register(app: typer.Typer) -> None:
    """Add the ``eval`` command group (``eval nl``, ``eval ground``) to ``app``."""
    from navchat.cli.eval_ground import eval_ground

    eval_app.command("ground")(eval_ground)
    app.add_typer(eval_app, name="eval")


def _cold_start_seconds(model: Path | None) -> float:
    """Wall time of a new Python process that imports nav-chat and loads the model."""
    import subprocess
    import time

    code = (
        "import sys; from navchat.nl.translate import Translator; "
        "Translator.load(sys.argv[1] if len(sys.argv) > 1 else None)"
    )
    t0 = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-c", code, *([str(model)] if model else [])],
        capture_output=True,
        check=False,
    )
    return time.perf_counter() - t0 if done.returncode == 0 else float("nan")


@eval_app.command("nl")
def eval_nl(
    model: ModelOption = None,
    size: Annotated[
        int, typer.Option("--size", help="At most this many utterances per set.")
    ] = 1000,
    seed: Annotated[int, typer.Option("--seed")] = 0,
    as_json: Annotated[bool, typer.Option("--json", help="Print the rows as JSON.")] = False,
    errors: Annotated[bool, typer.Option("--errors", help="Also print a few misreadings.")] = False,
    unchecked: Annotated[
        bool, typer.Option("--unchecked", help="Read as before: greedy, no roles check.")
    ] = False,
) -> int:
    """Accuracy (strict and planner-equivalent), flips, asked, span F1, latency per set."""
    import time

    from rich.console import Console
    from rich.table import Table

    from navchat.nl.training.evaluate import eval_sets, evaluate
    from navchat.nl.training.train import progress_bar

    if size < 1:
        msg = "--size must be at least 1"
        raise BadInputError(msg)
    t0 = time.perf_counter()
    tr = translator(model)
    tr.check_roles = not unchecked
    tr.beam = 1 if unchecked else tr.beam
    load = time.perf_counter() - t0
    cold = _cold_start_seconds(model)
    sets = eval_sets(seed, size)
    with progress_bar() as prog:
        task = prog.add_task("evaluating", total=sum(map(len, sets.values())), info="")
        rows = evaluate(tr, sets, lambda k: prog.advance(task, k))
    if as_json:
        out = {
            "load_s": round(load, 3),
            "model_load_s": round(tr.load_seconds, 3),
            "import_s": round(tr.import_seconds, 3),
            "cold_start_s": round(cold, 3),
            "rows": [
                {k: v for k, v in r.__dict__.items() if k != "errors" or errors} for r in rows
            ],
        }
        typer.echo(json.dumps(out))
        return 0
    console = Console()
    table = Table(
        "dataset", "split", "n", "equivalence", "planner-equiv.", "flips", "asked",
        "span F1", "mean ms", "p95 ms",
    )  # fmt: skip
    for r in rows:
        table.add_row(
            r.dataset,
            r.split,
            str(r.n),
            f"{100 * r.accuracy:.1f}%",
            f"{100 * r.planner_accuracy:.1f}%",
            str(r.flips),
            f"{100 * r.ambiguous:.1f}%",
            f"{100 * r.span_f1:.1f}%",
            f"{r.mean_ms:.1f}",
            f"{r.p95_ms:.1f}",
        )
    console.print(table)
    console.print(
        f"model load {tr.load_seconds:.2f} s (weights + MiniLM, after imports); "
        f"importing MiniLM's libraries {tr.import_seconds:.2f} s; "
        f"{load:.2f} s in all; a fresh process (Python and its imports included) "
        f"is ready to translate in {cold:.2f} s"
    )
    if errors:
        for r in rows:
            for utt, gold, pred in r.errors:
                console.print(f"[{r.dataset}/{r.split}] {utt!r}: gold {gold}, read {pred}")
    return 0
