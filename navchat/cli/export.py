"""``nav-chat export``: a plan record, or a batch of them, to files other tools read.

One record (``nav-chat plan --json > plan.json``) goes to ``-o FILE``. A JSONL
file of records (``nav-chat batch -o plans.jsonl``) goes to ``-o DIR``, one
file per record named by its record number (``plans-001.plan``, ...); records
that are not plans, or cannot be exported, are listed and the run goes on.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console

from navchat.cli.options import check_output_path, read_records, write_text
from navchat.errors import BadInputError, NavChatError

__all__ = ["export", "register"]

_ERR = Console(stderr=True, soft_wrap=True)
_SUFFIX = {"geojson": ".geojson", "gpx": ".gpx", "kml": ".kml", "qgc": ".plan"}
_SUFFIX["waypoints"] = ".waypoints"


def register(app: typer.Typer) -> None:
    """Add ``export`` to ``app``."""
    app.command("export")(export)


def _export_one(record: dict[str, Any], fmt: str, out: Path, options: dict[str, Any]) -> list[Path]:
    """Write ``record`` to ``out`` (and a fence file beside a ``.waypoints``); the paths."""
    from navchat.output.exports import export_plan

    text = export_plan(record, fmt, **options)
    written = [out]
    if options.get("fence") and "areas" not in record:
        from navchat.ltl.formula import parse
        from navchat.planner.areas import whole_task_letters

        avoid, stay = whole_task_letters(parse(str(record.get("lifted") or "true")))
        if avoid or stay:
            _ERR.print(
                f"nav-chat: warning: {out.name}: no geofence, the record was made before plans "
                f"carried their areas ({', '.join(avoid + stay)}); plan it again to fence them",
                markup=False,
                highlight=False,
            )
    fence = None
    if fmt == "waypoints":
        from navchat.output.missions import MissionOptions, to_waypoints_fence

        fence = to_waypoints_fence(record, MissionOptions(**{"firmware": "ardupilot", **options}))
    write_text(out, text, "export")
    if options.get("end") == "rtl":
        from navchat.output.missions import return_close_passes, return_crossings

        crossed = return_crossings(record)
        for name, metres in return_close_passes(record):
            _ERR.print(
                f"nav-chat: warning: {out.name}: return to launch flies straight home "
                f"{metres:.0f} m from {name}, within the plan's {record['clearance_m']:g} m "
                "clearance (use --end land or none)",
                markup=False,
                highlight=False,
            )
        if crossed:
            _ERR.print(
                f"nav-chat: warning: {out.name}: return to launch flies straight home across "
                f"{', '.join(crossed)}, which the plan avoids and fences; the autopilot's fence "
                "breach action will interrupt the return (use --end land or none)",
                markup=False,
                highlight=False,
            )
    if fence is not None:
        fence_path = out.with_name(out.name.removesuffix(out.suffix) + ".fence" + out.suffix)
        write_text(fence_path, fence, "fence")
        written.append(fence_path)
    return written


def export(
    plan_file: Annotated[
        Path, typer.Argument(help="A plan record (plan --json > plan.json) or a batch output.")
    ],
    fmt: Annotated[
        str,
        typer.Option("--format", help="geojson, gpx, kml, qgc (QGroundControl .plan), waypoints."),
    ],
    out: Annotated[
        Path, typer.Option("-o", "--out", help="The file to write; a folder for a batch.")
    ],
    firmware: Annotated[
        str | None, typer.Option("--firmware", help="px4, ardupilot or generic.")
    ] = None,
    vehicle: Annotated[
        str, typer.Option("--vehicle", help="multirotor, fixedwing or rover.")
    ] = "multirotor",
    altitude_m: Annotated[
        float, typer.Option("--altitude-m", help="Waypoint height above home (m).")
    ] = 50.0,
    speed_ms: Annotated[
        float | None, typer.Option("--speed-ms", help="Mission speed (m/s).")
    ] = None,
    end: Annotated[str, typer.Option("--end", help="rtl, land (multirotor) or none.")] = "none",
    no_fence: Annotated[bool, typer.Option("--no-fence", help="Leave the geofence out.")] = False,
    fence_vertices: Annotated[
        int | None,
        typer.Option("--fence-vertices", help="Fence items allowed (default: the firmware's)."),
    ] = None,
) -> int:
    """Export plans for a ground station (QGroundControl, Mission Planner) or GIS tools."""
    from navchat.output.exports import EXPORT_FORMATS, MISSION_FORMATS

    fmt = fmt.lower()
    if fmt not in EXPORT_FORMATS:
        msg = f"unknown export format {fmt!r}: choose one of {', '.join(EXPORT_FORMATS)}"
        raise BadInputError(msg)
    options: dict[str, Any] = {}
    if fmt in MISSION_FORMATS:
        from navchat.output.missions import MissionOptions

        default_fw = "ardupilot" if fmt == "waypoints" else "generic"
        options = {
            "firmware": (firmware or default_fw).lower(),
            "vehicle": vehicle.lower(),
            "altitude_m": altitude_m,
            "speed_ms": speed_ms,
            "end": end.lower(),
            "fence": not no_fence,
            "fence_vertices": fence_vertices,
        }
        MissionOptions(**options)  # bad options fail once, before any file is written
    records = read_records(plan_file)
    if len(records) == 1 and not out.is_dir():
        check_output_path(out, "export")
        for path in _export_one(records[0], fmt, out, options):
            typer.echo(f"wrote {path}")
        return 0
    return _export_batch(records, plan_file, fmt, out, options)


def _export_batch(
    records: list[dict[str, Any]], source: Path, fmt: str, out: Path, options: dict[str, Any]
) -> int:
    """One file per record into the directory ``out``; failures listed, exit 1 if any."""
    if out.exists() and not out.is_dir():
        msg = f"{source} holds {len(records)} records: give a directory with -o, not a file"
        raise BadInputError(msg)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        msg = f"cannot make the folder {out}: {err.strerror or err}"
        raise BadInputError(msg) from None
    stem = source.name.split(".")[0] or "plan"
    width = max(3, len(str(len(records))))
    written = failed = 0
    for number, record in enumerate(records, start=1):
        path = out / f"{stem}-{number:0{width}d}{_SUFFIX[fmt]}"
        where = f"record {number}" + (f" (line {record['line']})" if "line" in record else "")
        if record.get("status") != "ok":
            reason = (record.get("error") or {}).get("message", "not a successful plan")
            _ERR.print(f"{where}: not exported: {reason}", markup=False, highlight=False)
            failed += 1
            continue
        try:
            _export_one(record, fmt, path, options)
        except NavChatError as err:
            _ERR.print(f"{where}: not exported: {err.message}", markup=False, highlight=False)
            failed += 1
            continue
        written += 1
    typer.echo(f"wrote {written} of {len(records)} records to {out}/ ({failed} not exported)")
    return 0 if failed == 0 else 1
