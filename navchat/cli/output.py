"""``nav-chat render`` (a plan on its map) and ``nav-chat export`` (a plan to a file format)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from navchat.cli.options import read_record
from navchat.errors import BadInputError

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

    record = read_record(plan_file)
    nav = Navigator.open(map_spec or record.get("map"), progress=sys.stderr.isatty())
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

    try:
        text = export_plan(read_record(plan_file), fmt)
        out.write_text(text, encoding="utf-8")
    except OSError as err:
        msg = f"cannot write {out}: {err}"
        raise BadInputError(msg) from err
    typer.echo(f"wrote {out}")
    return 0
