"""The options every command shares, declared once, and the CLI's small readers.

Each option is an ``Annotated`` type (typer's documented style): a command
writes ``map_spec: MapOption = None`` and gets the same flag, help and default
as every other command.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Annotated, Any

import typer

from navchat.errors import BadInputError
from navchat.planner.options import PLANNERS, PlanOptions

__all__ = [
    "AcceptOption",
    "ClearanceOption",
    "JsonOption",
    "KOption",
    "MapOption",
    "NoThinOption",
    "PlannerOption",
    "StartOption",
    "ThresholdOption",
    "check_output_path",
    "read_records",
    "write_text",
]

_DEFAULTS = PlanOptions()

MapOption = Annotated[
    str | None,
    typer.Option(
        "--map", "-m", help="Bundle directory, OSM file or built-in name (default providence-80km)."
    ),
]
StartOption = Annotated[
    str | None, typer.Option("--start", help="LAT,LON or a place name (default: the map's centre).")
]
PlannerOption = Annotated[str, typer.Option("--planner", help=f"One of {', '.join(PLANNERS)}.")]
KOption = Annotated[int, typer.Option("--k", help="Ground each place to at most K candidates.")]
ThresholdOption = Annotated[
    float, typer.Option("--threshold", help="Minimum grounding similarity in [0, 1].")
]
AcceptOption = Annotated[
    float, typer.Option("--accept-m", help="Acceptance radius around point features (m).")
]
JsonOption = Annotated[bool, typer.Option("--json", help="Print the JSON record.")]
ClearanceOption = Annotated[
    float,
    typer.Option("--clearance-m", help="Metres kept from every place to avoid (0: none)."),
]
NoThinOption = Annotated[
    bool, typer.Option("--no-thin", help="Keep every landmark of the graph path.")
]

#: Defaults of the shared options, taken from :class:`PlanOptions`.
PLANNER_DEFAULT = _DEFAULTS.planner
K_DEFAULT = _DEFAULTS.k
THRESHOLD_DEFAULT = _DEFAULTS.threshold
ACCEPT_DEFAULT = _DEFAULTS.accept_m
CLEARANCE_DEFAULT = _DEFAULTS.clearance_m


#: A plan file larger than this is not a plan file (a batch of 10,000 plans is ~100 MB).
MAX_RECORDS_BYTES = 256 << 20


def read_records(file: Path) -> list[dict[str, Any]]:
    """The plan records in ``file``: one JSON object, or one per line (JSONL).

    Raises
    ------
    BadInputError
        When the file is missing, too large, not UTF-8, or holds no JSON objects.
    """
    hint = "write one with 'nav-chat plan --json > plan.json' or 'nav-chat batch -o plans.jsonl'"
    from navchat.faces.lines import open_lines

    with open_lines(file) as fh:
        data = fh.read(MAX_RECORDS_BYTES + 1)
    if len(data) > MAX_RECORDS_BYTES:
        msg = f"{file} is over {MAX_RECORDS_BYTES >> 20} MB: not a file of plan records"
        raise BadInputError(msg)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        msg = f"{file} is not UTF-8 text ({err.reason} at byte {err.start}); {hint}"
        raise BadInputError(msg) from None
    try:
        records = [json.loads(text)]
    except (json.JSONDecodeError, RecursionError):
        try:
            records = [json.loads(s) for s in text.splitlines() if s.strip()]
        except (json.JSONDecodeError, RecursionError) as err:
            msg = f"{file} is not a JSON plan record nor JSON lines ({err}); {hint}"
            raise BadInputError(msg) from None
    if not records or not all(isinstance(r, dict) for r in records):
        msg = f"{file} holds JSON but not plan record objects; {hint}"
        raise BadInputError(msg)
    return records


def check_output_path(path: Path, what: str = "output") -> Path:
    """``path`` if a file can be written there; checked before any work is done.

    Raises
    ------
    BadInputError
        When ``path`` is a folder, its folder does not exist, or it is not writable.
    """
    if path.is_dir():
        msg = f"{path} is a folder: give a file name for the {what} (e.g. {path / 'plan.json'})"
        raise BadInputError(msg)
    folder = path.parent
    if not folder.is_dir():
        msg = f"cannot write the {what} to {path}: the folder {folder} does not exist; create it"
        raise BadInputError(msg)
    writable = os.access(path, os.W_OK) if path.exists() else os.access(folder, os.W_OK)
    if not writable:
        msg = f"cannot write the {what} to {path}: permission denied; choose another path"
        raise BadInputError(msg)
    return path


def write_text(path: Path, text: str, what: str = "output") -> None:
    """Write ``text`` to ``path``.

    Raises
    ------
    BadInputError
        When the file cannot be written (a full disk, a vanished folder), with the reason.
    """
    try:
        with path.open("w", encoding="utf-8") as fh:
            fh.write(text)
    except OSError as err:
        msg = f"cannot write the {what} to {path}: {err.strerror or err}"
        raise BadInputError(msg) from None
