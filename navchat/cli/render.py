"""``nav-chat render``: a plan drawn on its map, as a PNG or an offline HTML map."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from navchat.cli.options import check_output_path, read_records
from navchat.errors import BadInputError
from navchat.output.records import check_plan_record

__all__ = ["PlanFileArgument", "register", "render"]

PlanFileArgument = Annotated[
    Path, typer.Argument(help="A plan record (nav-chat plan --json > plan.json).")
]


def register(app: typer.Typer) -> None:
    """Add ``render`` to ``app``."""
    app.command("render")(render)


def render(
    plan_file: PlanFileArgument,
    out: Annotated[Path, typer.Option("-o", "--out", help="FILE.png or FILE.html")],
    map_spec: Annotated[
        str | None,
        typer.Option("--map", "-m", help="The map the plan was made on (default: its own)."),
    ] = None,
) -> int:
    """Draw a plan on its map."""
    from navchat.api import Navigator

    check_output_path(out, "picture")
    records = read_records(plan_file)
    if len(records) > 1:
        msg = (
            f"{plan_file} holds {len(records)} plan records; render takes one "
            "(export takes a batch: 'nav-chat export FILE --format qgc -o DIR')"
        )
        raise BadInputError(msg)
    record = check_plan_record(records[0])
    planned_on = record.get("map")
    if map_spec is None and not isinstance(planned_on, str | None):
        msg = f"the record's 'map' is {planned_on!r}, not a map name: give --map"
        raise BadInputError(msg)
    nav = Navigator.open(map_spec or planned_on, progress=sys.stderr.isatty(), warm=False)
    nav.render(record, out)
    typer.echo(f"wrote {out}")
    return 0
