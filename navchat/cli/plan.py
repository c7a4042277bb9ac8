"""``nav-chat plan`` (a plain-English command) and ``plan-ltl`` (a formula with named places)."""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console

from navchat.cli.options import (
    ACCEPT_DEFAULT,
    CLEARANCE_DEFAULT,
    K_DEFAULT,
    PLANNER_DEFAULT,
    THRESHOLD_DEFAULT,
    AcceptOption,
    ClearanceOption,
    JsonOption,
    KOption,
    MapOption,
    NoThinOption,
    PlannerOption,
    StartOption,
    ThresholdOption,
    check_output_path,
)
from navchat.errors import BadInputError, NavChatError, error_record, exit_code_of

__all__ = ["parse_binds", "plan", "plan_ltl", "register"]

_ERR = Console(stderr=True, soft_wrap=True)


def register(app: typer.Typer) -> None:
    """Add ``plan`` and ``plan-ltl`` to ``app``."""
    app.command("plan")(plan)
    app.command("plan-ltl")(plan_ltl)


def plan(
    utterance: Annotated[
        str, typer.Argument(help="The command, e.g. 'go to Boston via the state forest'.")
    ],
    map_spec: MapOption = None,
    start: StartOption = None,
    k: KOption = K_DEFAULT,
    threshold: ThresholdOption = THRESHOLD_DEFAULT,
    planner: PlannerOption = PLANNER_DEFAULT,
    accept_m: AcceptOption = ACCEPT_DEFAULT,
    clearance_m: ClearanceOption = CLEARANCE_DEFAULT,
    as_json: JsonOption = False,
    picture: Annotated[
        Path | None, typer.Option("--picture", help="Also draw the plan into this PNG/HTML.")
    ] = None,
    no_thin: NoThinOption = False,
    strict: Annotated[
        bool, typer.Option("--strict", help="Refuse a place grounded only to a look-alike.")
    ] = False,
) -> int:
    """Plan one plain-English command."""
    from navchat.api import Navigator

    if picture is not None:  # before the work: a finished plan is never lost to a bad path
        check_output_path(picture, "picture")
    nav = Navigator.open(map_spec, progress=sys.stderr.isatty(), warm=False)
    record = nav.plan_record(
        utterance,
        start=start,
        k=k,
        threshold=threshold,
        planner=planner,
        accept_m=accept_m,
        clearance_m=clearance_m,
        thin=not no_thin,
        strict=strict,
    )
    _warn_approximate(record)
    if record["status"] == "ok" and picture is not None:
        try:
            nav.render(record, picture)
        except NavChatError as err:  # the plan still prints; the picture's failure is said
            _ERR.print(f"nav-chat: warning: no picture: {err.message}", markup=False)
            picture = None
    if as_json:
        typer.echo(json.dumps(record, ensure_ascii=False))
    elif record["status"] == "ok":
        _print_plan(record, picture, nav.map)
    return _exit_code(record)


def _warn_approximate(record: dict[str, Any]) -> None:
    """One warning line on stderr per place grounded only to a look-alike."""
    if record["status"] != "ok":
        return
    for letter, prop in record.get("propositions", {}).items():
        if prop.get("approximate"):
            text = f"nav-chat: warning: {letter} = {prop.get('expression')!r} is approximate: "
            _ERR.print(text + str(prop.get("reason", "")), markup=False, highlight=False)
        if prop.get("namesake"):
            text = f"nav-chat: note: {letter} = {prop.get('expression')!r} is {prop['namesake']}"
            _ERR.print(text, markup=False, highlight=False)


def _exit_code(record: dict[str, Any]) -> int:
    if record["status"] == "ok":
        return 0
    err = record["error"]
    _ERR.print(f"nav-chat: error: {err['message']}", markup=False, highlight=False)
    return exit_code_of(err["code"])


def _print_plan(record: dict[str, Any], picture: Path | None, hmap: Any = None) -> None:
    from navchat.faces.milestones import place_name

    console = Console()
    console.print(
        f"[bold]{record['lifted']}[/]  ({record['planner']}, {record['length_m'] / 1000:.1f} km)"
    )
    for letter, prop in record.get("propositions", {}).items():
        names = ", ".join(f["name"] for f in prop.get("features", [])[:5])
        console.print(f"  {letter} = {prop.get('expression')!r} → {names} ({prop.get('level')})")
    for i, wp in enumerate(record["waypoints"], 1):
        labels = ",".join(wp.get("labels", []))
        name = str(wp.get("name", ""))
        where = place_name(hmap, wp["lat"], wp["lon"], name) if hmap is not None else name
        console.print(f"  {i:3d}. {wp['lat']:.6f}, {wp['lon']:.6f}  {where}  {labels}")
    console.print(record.get("explanation", ""), markup=False)
    if picture is not None:
        console.print(f"picture: {picture}")


def plan_ltl(
    formula: Annotated[str, typer.Argument(help='Lifted LTLf, e.g. "F(b & F(a)) & G(!c)".')],
    bind: Annotated[
        list[str] | None, typer.Option("--bind", "-b", help="PROP=NAME or PROP=osm:TYPE/ID.")
    ] = None,
    map_spec: MapOption = None,
    start: StartOption = None,
    planner: PlannerOption = PLANNER_DEFAULT,
    accept_m: AcceptOption = ACCEPT_DEFAULT,
    clearance_m: ClearanceOption = CLEARANCE_DEFAULT,
    as_json: JsonOption = False,
    no_thin: NoThinOption = False,
) -> int:
    """Plan a verified route for a formula with named places (no language model)."""
    from navchat.api import Navigator
    from navchat.ltl.formula import parse

    try:
        parse(formula)  # a malformed formula is refused before any map is opened or built
        bindings = parse_binds(bind or [])
        _warn_unused(formula, bindings)
        nav = Navigator.open(map_spec, progress=sys.stderr.isatty(), warm=False)
        result = nav.plan_ltl(
            formula,
            bindings,
            start=start,
            planner=planner,
            accept_m=accept_m,
            clearance_m=clearance_m,
            thin=not no_thin,
        )
    except NavChatError as err:
        if as_json:
            typer.echo(json.dumps(error_record(err, lifted=formula)))
        raise
    if as_json:
        typer.echo(json.dumps(nav.record(result)))
    else:
        _print_plan_object(result)
    return 0


_BIND = re.compile(r"^\s*([a-z_][a-z0-9_]*)\s*=\s*(.+?)\s*$")


def _warn_unused(formula: str, bindings: dict[str, str]) -> None:
    """Say which ``--bind`` letters the formula never uses (a typo, most likely)."""
    from navchat.ltl import parse, propositions

    try:
        used = set(propositions(parse(formula)))
    except NavChatError:
        return  # the planner reports the formula's own problem
    for letter in sorted(set(bindings) - used):
        _ERR.print(
            f"nav-chat: warning: --bind {letter}={bindings[letter]} is not used: "
            f"the formula has no proposition {letter!r}",
            markup=False,
            highlight=False,
        )


def parse_binds(binds: list[str]) -> dict[str, str]:
    """``["a=Vaduz", "b=osm:relation/1"]`` → ``{"a": "Vaduz", "b": "osm:relation/1"}``.

    Raises
    ------
    BadInputError
        When an item is not ``PROP=NAME`` or a proposition is bound twice.
    """
    out: dict[str, str] = {}
    for item in binds:
        m = _BIND.match(item)
        if m is None:
            msg = f"--bind {item!r} is not PROP=NAME (e.g. --bind a=Vaduz)"
            raise BadInputError(msg)
        if m.group(1) in out:
            msg = f"proposition {m.group(1)!r} is bound twice"
            raise BadInputError(msg)
        out[m.group(1)] = m.group(2)
    return out


def _print_plan_object(plan: Any) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console()
    console.print(f"[bold]{plan.lifted}[/bold]  planner [cyan]{plan.planner}[/cyan]")
    for prop, info in plan.propositions.items():
        feat = info["features"][0]
        more = f" (+{len(info['features']) - 1})" if len(info["features"]) > 1 else ""
        ref = f"osm:{feat['osm_type']}/{feat['osm_id']}"
        console.print(f"  {prop} = {feat['name']} ({feat['level']}, {ref}){more}")
    table = Table("#", "waypoint", "level", "lat", "lon", "labels", box=None)
    table.add_row("0", "start", "", f"{plan.start[0]:.5f}", f"{plan.start[1]:.5f}", "")
    wps = list(plan.waypoints)
    shown = wps if len(wps) <= 16 else [*wps[:7], None, *wps[-7:]]
    for i, w in enumerate(shown):
        if w is None:
            table.add_row("…", f"{len(wps) - 14} more", "", "", "", "")
            continue
        k = i + 1 if i < 8 or len(wps) <= 16 else len(wps) - (len(shown) - i) + 1
        table.add_row(
            str(k),
            w.name or "(unnamed)",
            w.level,
            f"{w.lat:.5f}",
            f"{w.lon:.5f}",
            ",".join(w.labels),
        )
    console.print(table)
    console.print(
        f"length {plan.length_m / 1000:.2f} km, {len(wps)} waypoint{'s' if len(wps) != 1 else ''}, "
        f"planned in {plan.timing_s['plan']:.2f} s, checked"
    )
    console.print(plan.explanation, soft_wrap=True)
