"""``nav-chat render`` (a plan on its map) and ``nav-chat export`` (a plan to a file format)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from navchat.cli.options import check_output_path, read_record, write_text
from navchat.errors import BadInputError
from navchat.output.records import check_plan_record

__all__ = ["export", "register", "render"]

PlanFileArgument = Annotated[
    Path, typer.Argument(help="A plan record (nav-chat plan --json > plan.json).")
]


def register(app: typer.Typer) -> None:
    """Add ``render`` and ``export`` to ``app``."""
    app.command("render")(render)
    app.command("export")(export)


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
    record = check_plan_record(read_record(plan_file))
    planned_on = record.get("map")
    if map_spec is None and not isinstance(planned_on, str | None):
        msg = f"the record's 'map' is {planned_on!r}, not a map name: give --map"
        raise BadInputError(msg)
    nav = Navigator.open(map_spec or planned_on, progress=sys.stderr.isatty())
    nav.render(record, out)
    typer.echo(f"wrote {out}")
    return 0


def export(
    plan_file: PlanFileArgument,
    fmt: Annotated[
        str, typer.Option("--format", help="geojson, gpx, kml or qgc (QGroundControl .plan).")
    ],
    out: Annotated[Path, typer.Option("-o", "--out", help="The file to write.")],
) -> int:
    """Export a plan for GIS tools or a ground station."""
    from navchat.output.exports import export_plan

    check_output_path(out, "export")
    write_text(out, export_plan(read_record(plan_file), fmt), "export")
    typer.echo(f"wrote {out}")
    return 0
