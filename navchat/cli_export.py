"""``nav-chat export``: a plan record, or a batch of them, to files other tools read.

One record (``nav-chat plan --json > plan.json``) goes to ``-o FILE``. A JSONL
file of records (``nav-chat batch -o plans.jsonl``) goes to ``-o DIR``, one
file per record named by its record number (``plans-001.plan``, ...); records
that are not plans, or cannot be exported, are listed and the run goes on.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import typer
from rich.console import Console

from navchat.errors import BadInputError, NavChatError

__all__ = ["export", "read_records", "register"]

_ERR = Console(stderr=True, soft_wrap=True)
_SUFFIX = {"geojson": ".geojson", "gpx": ".gpx", "kml": ".kml", "qgc": ".plan"}
_SUFFIX["waypoints"] = ".waypoints"


def register(app: typer.Typer) -> None:
    """Add ``export`` to ``app``."""
    app.command("export")(export)


def read_records(file: Path) -> list[dict[str, Any]]:
    """The plan records in ``file``: one JSON object, or one per line (JSONL).

    Raises
    ------
    BadInputError
        When the file is missing, not UTF-8, or holds no JSON objects.
    """
    try:
        text = file.read_text(encoding="utf-8")
    except FileNotFoundError:
        msg = f"no such file: {file}"
        raise BadInputError(msg) from None
    except (OSError, UnicodeDecodeError) as err:
        msg = f"cannot read {file} as UTF-8 text: {err}"
        raise BadInputError(msg) from err
    hint = "write one with 'nav-chat plan --json > plan.json' or 'nav-chat batch -o plans.jsonl'"
    try:
        whole = json.loads(text)
        records = [whole]
    except json.JSONDecodeError:
        try:
            records = [json.loads(s) for s in text.splitlines() if s.strip()]
        except json.JSONDecodeError as err:
            msg = f"{file} is not a JSON plan record nor JSON lines ({err}); {hint}"
            raise BadInputError(msg) from err
    if not records or not all(isinstance(r, dict) for r in records):
        msg = f"{file} holds JSON but not plan record objects; {hint}"
        raise BadInputError(msg)
    return records


def _write(path: Path, text: str) -> None:
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as err:
        msg = f"cannot write {path}: {err}"
        raise BadInputError(msg) from err


def _export_one(record: dict[str, Any], fmt: str, out: Path, options: dict[str, Any]) -> list[Path]:
    """Write ``record`` to ``out`` (and a fence file beside a ``.waypoints``); the paths."""
    from navchat.exports import export_plan

    text = export_plan(record, fmt, **options)
    written = [out]
    if options.get("fence") and "areas" not in record:
        from navchat.nl.ltl import parse
        from navchat.task_areas import whole_task_letters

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
        from navchat.missions import MissionOptions, to_waypoints_fence

        fence = to_waypoints_fence(record, MissionOptions(**{"firmware": "ardupilot", **options}))
    _write(out, text)
    if options.get("end") == "rtl":
        from navchat.missions import return_crossings

        crossed = return_crossings(record)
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
        _write(fence_path, fence)
        written.append(fence_path)
    return written


def export(
    plan_file: Path = typer.Argument(
        ..., help="A plan record (plan --json > plan.json) or a batch output (JSONL)."
    ),
    fmt: str = typer.Option(
        ..., "--format", help="geojson, gpx, kml, qgc (QGroundControl .plan) or waypoints."
    ),
    out: Path = typer.Option(
        ..., "-o", "--out", help="The file to write; a directory for a batch of records."
    ),
    firmware: str = typer.Option(None, "--firmware", help="px4, ardupilot or generic."),
    vehicle: str = typer.Option("multirotor", "--vehicle", help="multirotor, fixedwing, rover."),
    altitude_m: float = typer.Option(50.0, "--altitude-m", help="Waypoint height above home."),
    speed_ms: float = typer.Option(None, "--speed-ms", help="Mission speed, m/s."),
    end: str = typer.Option("none", "--end", help="rtl, land (multirotor) or none."),
    no_fence: bool = typer.Option(False, "--no-fence", help="Leave the geofence out."),
    fence_vertices: int = typer.Option(
        None, "--fence-vertices", help="Fence items allowed (default: the firmware's budget)."
    ),
) -> int:
    """Export plans for a ground station (QGroundControl, Mission Planner) or GIS tools."""
    from navchat.exports import EXPORT_FORMATS, MISSION_FORMATS

    fmt = fmt.lower()
    if fmt not in EXPORT_FORMATS:
        msg = f"unknown export format {fmt!r}: choose one of {', '.join(EXPORT_FORMATS)}"
        raise BadInputError(msg)
    options: dict[str, Any] = {}
    if fmt in MISSION_FORMATS:
        from navchat.missions import MissionOptions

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
    out.mkdir(parents=True, exist_ok=True)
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
