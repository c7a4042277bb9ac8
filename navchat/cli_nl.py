"""``nav-chat`` commands of the nl part: ``translate``, ``train`` and ``eval nl``."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import typer

from navchat.errors import BadInputError, NavChatError

__all__ = ["register"]


def _translator(model: Path | None) -> Any:
    from navchat.nl.translate import Translator

    return Translator.load(model)


def _print_translation(t: Any) -> None:
    from rich.console import Console

    console = Console()
    console.print(f"[bold]{t.lifted}[/bold]")
    for letter, text in t.propositions.items():
        console.print(f"  {letter} = {text}")


def _translate_file(path: Path, model: Path | None) -> int:
    from navchat.nl.translate import check_utterance

    try:
        lines = path.read_text("utf-8", errors="replace").splitlines()
    except OSError as ex:
        msg = f"cannot read {path}: {ex.strerror or ex}"
        raise BadInputError(msg) from ex
    tr = _translator(model)
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue  # blank lines separate nothing; they are not commands
        record: dict[str, Any]
        try:
            check_utterance(line)
            record = tr.translate(line).to_dict()
        except NavChatError as err:
            record = {"status": "error", "utterance": line, "error": err.to_dict()}
        record["line"] = number
        sys.stdout.write(json.dumps(record, ensure_ascii=False) + "\n")
    sys.stdout.flush()
    return 0


def register(app: typer.Typer) -> None:
    """Add this module's commands to ``app``."""

    @app.command("translate")
    def translate_cmd(
        utterance: str | None = typer.Argument(None, help="An English command."),
        file: Path | None = typer.Option(
            None, "--file", "-f", help="One utterance per line; writes one JSON record per line."
        ),
        as_json: bool = typer.Option(False, "--json", help="Print the JSON record."),
        model: Path | None = typer.Option(None, "--model", help="Model folder (default: shipped)."),
    ) -> int:
        """Lifted LTLf and the referring expressions of a command (no map needed)."""
        if file is not None:
            if utterance is not None:
                msg = "give either an UTTERANCE or --file, not both"
                raise BadInputError(msg)
            return _translate_file(file, model)
        if utterance is None:
            msg = 'give an UTTERANCE (nav-chat translate "go to Boston") or --file FILE'
            raise BadInputError(msg)
        try:
            t = _translator(model).translate(utterance)
        except NavChatError as err:
            if as_json:  # the record too, with the readings to choose from
                record = {"status": "error", "utterance": utterance, "error": err.to_dict()}
                typer.echo(json.dumps(record, ensure_ascii=False))
            raise
        if as_json:
            typer.echo(json.dumps(t.to_dict(), ensure_ascii=False))
        else:
            _print_translation(t)
        return 0

    @app.command("train")
    def train_cmd(
        out: Path | None = typer.Option(None, "--out", "-o", help="Folder for the new model."),
        smoke: bool = typer.Option(False, "--smoke", help="A tiny model in under a minute."),
        encoder: str = typer.Option("minilm", "--encoder", help="minilm (shipped) or scratch."),
        seed: int = typer.Option(0, "--seed"),
    ) -> int:
        """Train the translation model (about 20 minutes on 2 CPU cores; --smoke: seconds)."""
        from dataclasses import replace

        from navchat.nl.train import TrainSettings, train
        from navchat.nl.translate import default_model_path

        if encoder not in ("minilm", "scratch"):
            msg = f"--encoder {encoder!r}: use minilm or scratch"
            raise BadInputError(msg)
        settings = TrainSettings.smoke() if smoke else TrainSettings()
        settings = replace(settings, seed=seed, model=replace(settings.model, encoder=encoder))
        target = out if out is not None else default_model_path()
        summary = train(target, settings)
        info = summary["training"]
        typer.echo(
            f"wrote {target} ({info['parameters']:,} parameters, {info['rows']:,} rows, "
            f"{info['seconds']:.0f} s)"
        )
        return 0

    eval_app = typer.Typer(help="Evaluate a part of nav-chat.", no_args_is_help=True)

    def _cold_start_seconds(model: Path | None) -> float:
        """Wall time of a new Python process that imports nav-chat and loads the model."""
        import subprocess
        import sys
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
    def eval_nl_cmd(
        model: Path | None = typer.Option(None, "--model", help="Model folder (default: shipped)."),
        size: int = typer.Option(1000, "--size", help="At most this many utterances per set."),
        seed: int = typer.Option(0, "--seed"),
        as_json: bool = typer.Option(False, "--json", help="Print the rows as JSON."),
        errors: bool = typer.Option(False, "--errors", help="Also print a few misreadings."),
        unchecked: bool = typer.Option(
            False, "--unchecked", help="Read as before issue 10: greedy, no roles check."
        ),
    ) -> int:
        """Accuracy (strict and planner-equivalent), flips, asked, span F1, latency per set."""
        import time

        from rich.console import Console
        from rich.table import Table

        from navchat.nl.evaluate import eval_sets, evaluate
        from navchat.nl.train import progress_bar

        if size < 1:
            msg = "--size must be at least 1"
            raise BadInputError(msg)
        t0 = time.perf_counter()
        tr = _translator(model)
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
            f"{load:.2f} s in all; a fresh process (Python and torch imports included) "
            f"is ready to translate in {cold:.2f} s"
        )
        if errors:
            for r in rows:
                for utt, gold, pred in r.errors:
                    console.print(f"[{r.dataset}/{r.split}] {utt!r}: gold {gold}, read {pred}")
        return 0

    app.add_typer(eval_app, name="eval")
