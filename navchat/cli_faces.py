"""The product's faces on the command line: plan, batch, chat, render and export."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import typer
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from navchat.errors import BadInputError, exit_code_of

_ERR = Console(stderr=True, soft_wrap=True)

MAP_OPTION = typer.Option(None, "--map", help="Bundle dir, OSM file or built-in name.")
START_OPTION = typer.Option(None, "--start", help="LAT,LON or a place name.")
PLANNER_OPTION = typer.Option("exact", "--planner", help="exact, na-ns, na-s, a-s or a-ns.")
K_OPTION = typer.Option(5, "--k", help="Ground each place to at most K candidates.")
THRESHOLD_OPTION = typer.Option(0.55, "--threshold", help="Minimum grounding similarity.")


def register(app: typer.Typer) -> None:
    """Add this module's commands to ``app``."""
    app.command("plan")(plan)
    app.command("batch")(batch)
    app.command("chat")(chat)
    app.command("render")(render)
    app.command("export")(export)


def plan(
    utterance: str = typer.Argument(
        ..., help="The command, e.g. 'go to Boston via the state forest'."
    ),
    map_spec: str = MAP_OPTION,
    start: str = START_OPTION,
    k: int = K_OPTION,
    threshold: float = THRESHOLD_OPTION,
    planner: str = PLANNER_OPTION,
    accept_m: float = typer.Option(50.0, "--accept-m", help="Acceptance radius of point features."),
    as_json: bool = typer.Option(False, "--json", help="Print the JSON plan record."),
    picture: Path = typer.Option(None, "--picture", help="Also draw the plan into this PNG/HTML."),
    no_thin: bool = typer.Option(False, "--no-thin", help="Keep every landmark of the graph path."),
) -> int:
    """Plan one plain-English command."""
    from navchat.api import Navigator

    nav = Navigator.open(map_spec, progress=sys.stderr.isatty())
    record = nav.plan_record(
        utterance,
        start=start,
        k=k,
        threshold=threshold,
        planner=planner,
        accept_m=accept_m,
        thin=not no_thin,
    )
    if record["status"] == "ok" and picture is not None:
        nav.render(record, picture)
    if as_json:
        typer.echo(json.dumps(record, ensure_ascii=False))
    elif record["status"] == "ok":
        _print_plan(record, picture)
    return _exit_code(record)


def _exit_code(record: dict[str, Any]) -> int:
    if record["status"] == "ok":
        return 0
    err = record["error"]
    _ERR.print(f"nav-chat: error: {err['message']}", markup=False, highlight=False)
    return exit_code_of(err["code"])


def _print_plan(record: dict[str, Any], picture: Path | None) -> None:
    console = Console()
    console.print(
        f"[bold]{record['lifted']}[/]  ({record['planner']}, {record['length_m'] / 1000:.1f} km)"
    )
    for letter, prop in record.get("propositions", {}).items():
        names = ", ".join(f["name"] for f in prop.get("features", [])[:5])
        console.print(f"  {letter} = {prop.get('expression')!r} → {names} ({prop.get('level')})")
    for i, wp in enumerate(record["waypoints"], 1):
        labels = ",".join(wp.get("labels", []))
        console.print(f"  {i:3d}. {wp['lat']:.6f}, {wp['lon']:.6f}  {wp.get('name', '')}  {labels}")
    console.print(record.get("explanation", ""), markup=False)
    if picture is not None:
        console.print(f"picture: {picture}")


def batch(
    file: Path = typer.Argument(
        ..., help="One utterance per line, or JSONL with 'utterance', 'start'."
    ),
    out: Path = typer.Option(None, "-o", "--out", help="Write JSON lines here (default stdout)."),
    map_spec: str = MAP_OPTION,
    k: int = K_OPTION,
    threshold: float = THRESHOLD_OPTION,
    planner: str = PLANNER_OPTION,
) -> int:
    """Plan every line of a file; one result record per line, errors included."""
    from navchat.api import Navigator
    from navchat.batch import run_batch

    lines = _read_lines(file)
    nav = Navigator.open(map_spec, progress=sys.stderr.isatty())
    total = sum(1 for s in lines if s.strip() and not s.lstrip().startswith("#"))
    sink = out.open("w", encoding="utf-8") if out is not None else sys.stdout
    ok = failed = 0
    columns = (TextColumn("planning"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    try:
        with Progress(*columns, console=_ERR, transient=True, disable=out is None) as bar:
            task = bar.add_task("batch", total=total)
            for record in run_batch(nav, lines, planner=planner, k=k, threshold=threshold):
                sink.write(json.dumps(record, ensure_ascii=False) + "\n")
                sink.flush()
                if record["status"] == "ok":
                    ok += 1
                else:
                    failed += 1
                    _ERR.print(
                        f"line {record['line']}: {record['error']['message']}",
                        markup=False,
                        highlight=False,
                    )
                bar.advance(task)
    finally:
        if out is not None:
            sink.close()
    _ERR.print(f"{ok} planned, {failed} failed" + (f"; records in {out}" if out else ""))
    return 0 if failed == 0 else 1


def _read_lines(file: Path) -> list[str]:
    try:
        return file.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        msg = f"no such file: {file}"
        raise BadInputError(msg) from None
    except (OSError, UnicodeDecodeError) as err:
        msg = f"cannot read {file} as UTF-8 text: {err}"
        raise BadInputError(msg) from err


def chat(
    map_spec: str = MAP_OPTION,
    start: str = START_OPTION,
    pictures: Path = typer.Option(
        Path("nav-chat-plans"), "--pictures", help="Folder for plan pictures."
    ),
    planner: str = PLANNER_OPTION,
) -> int:
    """Talk to the planner: type commands, see the reading, the places, the plan."""
    from navchat.api import Navigator
    from navchat.chat import ChatSession

    if sys.stdin.isatty():
        import contextlib

        # Line editing and history (Up arrow) for input(); absent on some platforms.
        with contextlib.suppress(ImportError):
            import readline  # noqa: F401
    console = Console()
    console.print("nav-chat: loading the map and the language model …")
    nav = Navigator.open(map_spec, progress=sys.stderr.isatty())
    session = ChatSession(nav, start=start, picture_dir=pictures, planner=planner)
    console.print("Ready. Type a command for the robot, or 'help'.")
    while not session.done:
        try:
            line = input("you> ")
        except (EOFError, KeyboardInterrupt):
            console.print("\nBye.")
            break
        answer = session.handle(line)
        if answer:
            console.print(answer, markup=False, highlight=False)
    return 0


def _read_record(file: Path) -> dict[str, Any]:
    """The plan record in ``file``: one JSON object, or the first line of a JSONL file."""
    lines = [s for s in _read_lines(file) if s.strip()]
    try:
        try:
            record = json.loads("\n".join(lines))
        except json.JSONDecodeError:
            record = json.loads(lines[0]) if lines else None
    except (json.JSONDecodeError, IndexError) as err:
        msg = f"{file} is not a JSON plan record ({err}); write one with 'nav-chat plan --json'"
        raise BadInputError(msg) from err
    if not isinstance(record, dict):
        msg = f"{file} holds JSON but not a plan record object"
        raise BadInputError(msg)
    return record


def render(
    plan_file: Path = typer.Argument(..., help="A plan record (nav-chat plan --json > plan.json)."),
    out: Path = typer.Option(..., "-o", "--out", help="FILE.png or FILE.html"),
    map_spec: str = typer.Option(
        None, "--map", help="The map the plan was made on (default: its own)."
    ),
) -> int:
    """Draw a plan on its map."""
    from navchat.api import Navigator

    record = _read_record(plan_file)
    nav = Navigator.open(map_spec or record.get("map"), progress=sys.stderr.isatty())
    nav.render(record, out)
    typer.echo(f"wrote {out}")
    return 0


def export(
    plan_file: Path = typer.Argument(..., help="A plan record (nav-chat plan --json > plan.json)."),
    fmt: str = typer.Option(
        ..., "--format", help="geojson, gpx, kml or qgc (QGroundControl .plan)."
    ),
    out: Path = typer.Option(..., "-o", "--out", help="The file to write."),
) -> int:
    """Export a plan for GIS tools or a ground station."""
    from navchat.exports import export_plan

    try:
        text = export_plan(_read_record(plan_file), fmt)
        out.write_text(text, encoding="utf-8")
    except OSError as err:
        msg = f"cannot write {out}: {err}"
        raise BadInputError(msg) from err
    typer.echo(f"wrote {out}")
    return 0
