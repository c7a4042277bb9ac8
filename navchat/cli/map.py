"""``nav-chat map ...``: build, describe and draw hierarchical maps."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from navchat.cli.options import JsonOption, MapOption
from navchat.errors import BadInputError

__all__ = ["map_app", "parse_latlon", "register"]

map_app = typer.Typer(
    name="map",
    help="Build, inspect and draw hierarchical maps from OpenStreetMap files.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def parse_latlon(text: str) -> tuple[float, float]:
    """Parse ``"LAT,LON"`` in degrees.

    Raises
    ------
    BadInputError
        When it is not two numbers or they are out of range.
    """
    parts = text.replace(" ", "").split(",")
    try:
        lat, lon = (float(p) for p in parts)
    except ValueError:
        msg = f"--center must be LAT,LON in degrees (e.g. 41.826,-71.403), got {text!r}"
        raise BadInputError(msg) from None
    if not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0):
        msg = f"--center {text!r} is out of range (latitude -90..90, longitude -180..180)"
        raise BadInputError(msg)
    return lat, lon


def _info_table(info: dict[str, Any]) -> Any:
    from rich.table import Table

    table = Table(title="levels", show_edge=False)
    for col in ("level", "locations", "edges", "boundaries closed", "approximated"):
        table.add_column(col, justify="left" if col == "level" else "right")
    for name, lv in info["levels"].items():
        closed = str(lv["closed"]) if "closed" in lv else ""
        approx = str(lv["approximated"]) if "approximated" in lv else ""
        table.add_row(name, f"{lv['count']:,}", f"{lv['edges']:,}", closed, approx)
    return table


@map_app.command("build")
def build_cmd(
    source: Annotated[str, typer.Argument(help="A .osm/.osm.pbf/.osm.bz2 file or a map name.")],
    out: Annotated[
        Path | None,
        typer.Option("-o", "--out", help="Bundle directory to write (default: the cache)."),
    ] = None,
    center: Annotated[
        str | None, typer.Option("--center", help="Centre LAT,LON of the map.")
    ] = None,
    radius_km: Annotated[
        float | None, typer.Option("--radius-km", help="Keep locations within R km of the centre.")
    ] = None,
) -> None:
    """Build a map bundle from an OpenStreetMap file or a built-in name."""
    from rich.console import Console

    from navchat.maps.store import build_bundle

    c = parse_latlon(center) if center is not None else None
    path, hmap, seconds = build_bundle(source, out, center=c, radius_km=radius_km)
    console = Console()
    info = hmap.info()
    console.print(f"built [bold]{path}[/bold] in {seconds:.1f} s")
    console.print(_info_table(info))
    for w in hmap.warnings:
        typer.echo(f"nav-chat: warning: {w}", err=True)


@map_app.command("info")
def info_cmd(
    map_: MapOption = None,
    as_json: JsonOption = False,
) -> None:
    """Counts per level, edges, bbox, centre, radius, format version and source."""
    from navchat.maps.store import open_map

    hmap = open_map(map_)
    info = hmap.info()
    if as_json:
        typer.echo(json.dumps(info, ensure_ascii=False))
        return
    from rich.console import Console

    console = Console()
    console.print(_info_table(info))
    b = info["bbox"]  # (minlon, minlat, maxlon, maxlat) in the JSON, as GeoJSON has it
    radius = "whole source" if info["radius_km"] is None else f"{info['radius_km']:g} km"
    # On screen one order for every coordinate, the order of --center and --start: lat, lon.
    console.print("coordinates in degrees, latitude first (lat, lon)")
    console.print(f"centre   {info['center'][0]:.6f}, {info['center'][1]:.6f}   radius {radius}")
    console.print(f"bbox     south-west {b[1]:.5f}, {b[0]:.5f}   north-east {b[3]:.5f}, {b[2]:.5f}")
    console.print(f"source   {info['source'].get('path', '?')}")
    console.print(f"sha256   {info['source'].get('sha256', '?')}")
    console.print(f"format   {info['format_version']}")
    for w in info["warnings"]:
        console.print(f"[yellow]warning[/yellow]  {w}")


@map_app.command("render")
def render_cmd(
    out: Annotated[Path, typer.Option("-o", "--out", help="PNG file to write.")],
    map_: MapOption = None,
) -> None:
    """Draw the three levels, their graphs and the hierarchy (paper Figure 2)."""
    from navchat.maps.store import open_map
    from navchat.output.map_render import render_map

    if out.suffix.lower() != ".png":
        msg = f"map render writes PNG: give -o FILE.png, got {out.name}"
        raise BadInputError(msg)
    hmap = open_map(map_)
    render_map(hmap, out)
    typer.echo(str(out))


def register(app: typer.Typer) -> None:
    """Add the ``map`` command group to ``app``."""
    app.add_typer(map_app, name="map")
