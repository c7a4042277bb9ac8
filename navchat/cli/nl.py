"""``nav-chat translate`` (a command to lifted LTLf) and ``nav-chat train`` (the model)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from navchat.errors import BadInputError, NavChatError, error_record

__all__ = ["register", "train", "translate", "translator"]

ModelOption = Annotated[
    Path | None, typer.Option("--model", help="Model folder (default: the shipped one).")
]


def translator(model: Path | None) -> Any:
    """The translation model in ``model`` (default: the shipped one)."""
    from navchat.nl.translate import Translator

    return Translator.load(model)


def _print_translation(t: Any) -> None:
    from rich.console import Console

    console = Console()
    console.print(f"[bold]{t.lifted}[/bold]")
    for letter, text in t.propositions.items():
        console.print(f"  {letter} = {text}")


def _translate_file(path: Path, model: Path | None) -> int:
    from navchat.faces.lines import iter_lines, open_lines
    from navchat.nl.translate import check_utterance

    with open_lines(path) as stream:
        tr = translator(model)
        for line in iter_lines(stream):
            if line.error is None and not line.text.strip():
                continue  # blank lines separate nothing; they are not commands
            record: dict[str, Any]
            try:
                if line.error is not None:
                    raise BadInputError(line.error)
                check_utterance(line.text)
                record = tr.translate(line.text).to_dict()
            except NavChatError as err:
                record = error_record(err, utterance=line.text)
            record["line"] = line.number
            sys.stdout.write(json.dumps(record, ensure_ascii=False) + "\n")
    sys.stdout.flush()
    return 0


def register(app: typer.Typer) -> None:
    """Add ``translate`` and ``train`` to ``app``."""
    app.command("translate")(translate)
    app.command("train")(train)


def translate(
    utterance: Annotated[str | None, typer.Argument(help="An English command.")] = None,
    file: Annotated[
        Path | None,
        typer.Option(
            "--file", "-f", help="One utterance per line; writes one JSON record per line."
        ),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the JSON record.")] = False,
    model: ModelOption = None,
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
        t = translator(model).translate(utterance)
    except NavChatError as err:
        if as_json:  # the record too, with the readings to choose from
            typer.echo(json.dumps(error_record(err, utterance=utterance), ensure_ascii=False))
        raise
    if as_json:
        typer.echo(json.dumps(t.to_dict(), ensure_ascii=False))
    else:
        _print_translation(t)
    return 0


def train(
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="Folder for the new model.")
    ] = None,
    smoke: Annotated[bool, typer.Option("--smoke", help="A tiny model in under a minute.")] = False,
    encoder: Annotated[
        str, typer.Option("--encoder", help="minilm (shipped) or scratch.")
    ] = "minilm",
    seed: Annotated[int, typer.Option("--seed")] = 0,
) -> int:
    """Train the translation model (about 30 minutes on one CPU thread; --smoke: seconds)."""
    from dataclasses import replace

    from navchat.nl.training.train import TrainSettings
    from navchat.nl.training.train import train as run_training
    from navchat.nl.translate import default_model_path

    if encoder not in ("minilm", "scratch"):
        msg = f"--encoder {encoder!r}: use minilm or scratch"
        raise BadInputError(msg)
    settings = TrainSettings.smoke() if smoke else TrainSettings()
    settings = replace(settings, seed=seed, model=replace(settings.model, encoder=encoder))
    target = out if out is not None else default_model_path()
    summary = run_training(target, settings)
    info = summary["training"]
    typer.echo(
        f"wrote {target} ({info['parameters']:,} parameters, {info['rows']:,} rows, "
        f"{info['seconds']:.0f} s)"
    )
    return 0
