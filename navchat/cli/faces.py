"""``nav-chat chat`` (the dialogue) and ``nav-chat batch`` (a file of commands)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from navchat.cli.options import (
    CLEARANCE_DEFAULT,
    K_DEFAULT,
    PLANNER_DEFAULT,
    THRESHOLD_DEFAULT,
    ClearanceOption,
    KOption,
    MapOption,
    PlannerOption,
    StartOption,
    ThresholdOption,
    check_output_path,
)
from navchat.paths import state_dir
from navchat.planner.options import PlanOptions

__all__ = ["batch", "chat", "register"]

_ERR = Console(stderr=True, soft_wrap=True)


def register(app: typer.Typer) -> None:
    """Add ``batch`` and ``chat`` to ``app``."""
    app.command("batch")(batch)
    app.command("chat")(chat)


def batch(
    file: Annotated[
        Path, typer.Argument(
            help="One utterance per line, or JSONL with 'utterance', 'start' ('-': stdin)."
        )
    ],
    out: Annotated[
        Path | None, typer.Option("-o", "--out", help="Write JSON lines here (default stdout).")
    ] = None,
    map_spec: MapOption = None,
    k: KOption = K_DEFAULT,
    threshold: ThresholdOption = THRESHOLD_DEFAULT,
    planner: PlannerOption = PLANNER_DEFAULT,
    clearance_m: ClearanceOption = CLEARANCE_DEFAULT,
) -> int:
    """Plan every line of a file; one result record per line, errors included."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from navchat.api import Navigator
    from navchat.faces.batch import run_batch
    from navchat.faces.lines import iter_lines, open_lines
    from navchat.faces.sink import RecordSink

    options = PlanOptions(
        planner=planner, k=k, threshold=threshold, clearance_m=clearance_m
    )  # checked before any line
    if out is not None:
        check_output_path(out, "records")
    total = _count_lines(file)
    nav = Navigator.open(map_spec, progress=sys.stderr.isatty(), warm=False)
    ok = failed = 0
    columns = (TextColumn("planning"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with (
        open_lines(file) as stream,
        RecordSink(out, sys.stdout) as sink,
        Progress(*columns, console=_ERR, transient=True, disable=out is None) as bar,
    ):
        task = bar.add_task("batch", total=total)
        for record in run_batch(nav, iter_lines(stream), options):
            sink.write(record)
            if record["status"] == "ok":
                ok += 1
            else:
                failed += 1
                message, where = record["error"]["message"], f"line {record['line']}"
                said = message if message.startswith(f"{where} ") else f"{where}: {message}"
                _ERR.print(said, markup=False, highlight=False)  # the line named once
            bar.advance(task)
    _ERR.print(f"{ok} planned, {failed} failed" + (f"; records in {out}" if out else ""))
    return 0 if failed == 0 else 1


def _count_lines(file: Path) -> int | None:
    """Lines of a regular file that hold a command (for the progress bar), else None."""
    from navchat.faces.lines import iter_lines, open_lines

    if not file.is_file():
        return None
    with open_lines(file) as stream:
        return sum(1 for x in iter_lines(stream) if x.error or x.text.strip()[:1] not in ("", "#"))


def chat(
    map_spec: MapOption = None,
    start: StartOption = None,
    pictures: Annotated[
        Path | None,
        typer.Option(
            "--pictures", help="Folder for plan pictures (default: nav-chat's state folder)."
        ),
    ] = None,
    planner: PlannerOption = PLANNER_DEFAULT,
    clearance_m: ClearanceOption = CLEARANCE_DEFAULT,
) -> int:
    """Talk to the planner: type commands, see the reading, the places, the plan."""
    from navchat.api import Navigator
    from navchat.faces.chat import ChatSession

    PlanOptions(planner=planner, clearance_m=clearance_m)  # checked before the map loads
    console = Console()
    console.print("nav-chat: loading the map and the language model …")
    nav = Navigator.open(map_spec, progress=sys.stderr.isatty())
    folder = pictures if pictures is not None else state_dir() / "plans"
    session = ChatSession(
        nav, start=start, picture_dir=folder, planner=planner, clearance_m=clearance_m
    )
    _line_editing(state_dir() / "chat-history")
    console.print("Ready. Type a command for the robot, or 'help' (Ctrl-D or 'quit' to leave).")
    while not session.done:
        try:
            line = input("you> ")
        except EOFError:
            console.print("\nBye.")
            break
        except KeyboardInterrupt:  # at the prompt: a fresh line, as in a shell
            console.print("\n(Ctrl-D or 'quit' to leave)")
            continue
        try:
            answer = session.handle(line)
        except KeyboardInterrupt:  # while planning: that command is cancelled, nothing else
            answer = "Cancelled. Your earlier plans are kept."
        if answer:
            console.print(answer, markup=False, highlight=False)
    return 0


def _line_editing(history: Path) -> None:
    """Arrow keys, editing and the Up-arrow history in the prompt (where readline exists)."""
    try:
        import atexit
        import readline
    except ImportError:  # not on every platform; the chat works without it
        return
    try:
        history.parent.mkdir(parents=True, exist_ok=True)
        if history.is_file():
            readline.read_history_file(history)
        readline.set_history_length(1000)
        atexit.register(_save_history, history)
    except OSError:
        pass


def _save_history(history: Path) -> None:
    import contextlib
    import readline

    with contextlib.suppress(OSError):
        readline.write_history_file(history)
