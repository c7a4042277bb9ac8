"""``nav-chat ground``: ranked candidate features for a referring expression."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from navchat.cli.options import (
    K_DEFAULT,
    THRESHOLD_DEFAULT,
    JsonOption,
    KOption,
    MapOption,
    ThresholdOption,
)
from navchat.errors import BadInputError, NavChatError, error_record

if TYPE_CHECKING:
    from navchat.api import Navigator

__all__ = ["ground", "register"]


def register(app: typer.Typer) -> None:
    """Add the ``ground`` command to ``app``."""
    app.command("ground")(ground)


def ground(
    expression: Annotated[
        str, typer.Argument(help="A referring expression, e.g. 'the state forest'.")
    ] = "",
    map_spec: MapOption = None,
    k: KOption = K_DEFAULT,
    threshold: ThresholdOption = THRESHOLD_DEFAULT,
    as_json: JsonOption = False,
    file: Annotated[
        Path | None, typer.Option("--file", help="One expression per line; JSON lines out.")
    ] = None,
) -> None:
    """Ground a referring expression to map features across the three levels."""
    from rich.console import Console
    from rich.table import Table

    from navchat.api import Navigator

    if file is None and not expression.strip():
        msg = "give an expression to ground, or --file FILE with one per line"
        raise BadInputError(msg)
    nav = Navigator.open(map_spec, progress=sys.stderr.isatty(), warm=False)
    if file is not None:
        _ground_file(nav, file, k, threshold)
        return
    grounding = nav.ground(expression, k=k, threshold=threshold)
    if as_json:
        typer.echo(json.dumps(grounding.to_dict(), ensure_ascii=False))
        return
    table = Table(title=f"{expression!r} → {grounding.level} level")
    for col in ("score", "name", "kind", "osm", "lat, lon"):
        table.add_column(col)
    for c in grounding.candidates:
        f = c.feature
        table.add_row(f"{c.score:.3f}", f.name, c.kind, f.ref, f"{f.lat:.5f}, {f.lon:.5f}")
    Console().print(table)
    if grounding.relation and grounding.anchor is not None:
        Console().print(f"{grounding.describe_relation()}; anchor {grounding.anchor.feature.ref}")
    if grounding.ambiguous:
        Console().print("[yellow]ambiguous:[/] several places match about equally well")
    if grounding.approximate:
        Console().print(f"[yellow]approximate:[/] {grounding.reason}", highlight=False)
    if grounding.namesakes:
        said = " or ".join(f"({i}) {n.describe()}" for i, n in enumerate(grounding.namesakes, 1))
        first = grounding.namesakes[0].expression
        Console().print(
            f"[yellow]named in two states:[/] {said}; plan asks which (say {first!r})",
            highlight=False,
        )


def _ground_file(nav: Navigator, file: Path, k: int, threshold: float) -> None:
    from navchat.faces.lines import iter_lines, open_lines

    with open_lines(file) as stream:
        for line in iter_lines(stream):
            text = line.text.strip()
            if line.error is None and not text:
                continue
            try:
                if line.error is not None:
                    raise BadInputError(line.error)
                record = nav.ground(text, k=k, threshold=threshold).to_dict()
            except NavChatError as err:
                record = error_record(err, expression=text)
            record["line"] = line.number
            typer.echo(json.dumps(record, ensure_ascii=False))
