"""``nav-chat`` commands of the plan part: ``plan-ltl`` and ``bench paper``."""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path
from typing import Any

import typer

from navchat.errors import BadInputError, NavChatError

__all__ = ["parse_binds", "register"]

_BIND = re.compile(r"^\s*([a-z_][a-z0-9_]*)\s*=\s*(.+?)\s*$")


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


def _print_plan(plan: Any) -> None:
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
        f"length {plan.length_m / 1000:.2f} km, {len(wps)} waypoints, "
        f"planned in {plan.timing_s['plan']:.2f} s, checked"
    )
    console.print(plan.explanation, soft_wrap=True)


def register(app: typer.Typer) -> None:
    """Add this module's commands to ``app``."""

    @app.command("plan-ltl")
    def plan_ltl_cmd(
        formula: str = typer.Argument(..., help='Lifted LTLf, e.g. "F(b & F(a)) & G(!c)".'),
        bind: list[str] = typer.Option([], "--bind", "-b", help="PROP=NAME or PROP=osm:TYPE/ID."),
        map_spec: str | None = typer.Option(
            None, "--map", help="Bundle, OSM file or built-in name."
        ),
        start: str | None = typer.Option(None, "--start", help="LAT,LON or a place name."),
        planner: str = typer.Option("exact", "--planner", help="exact, na-ns, na-s, a-s or a-ns."),
        accept_m: float = typer.Option(
            50.0, "--accept-m", help="Radius around point features (m)."
        ),
        as_json: bool = typer.Option(False, "--json", help="Print the JSON plan record."),
        no_thin: bool = typer.Option(
            False, "--no-thin", help="Keep every landmark of the graph path (no string pulling)."
        ),
        clearance_m: float = typer.Option(
            25.0, "--clearance-m", help="Metres kept from places to avoid (0: none)."
        ),
    ) -> int:
        """Plan a verified route for a formula with named places (no language model)."""
        from navchat.api import Navigator

        lifted: str = formula
        try:
            bindings = parse_binds(bind)
            nav = Navigator.open(map_spec, progress=sys.stderr.isatty())
            plan = nav.plan_ltl(
                formula,
                bindings,
                start=start,
                planner=planner,
                accept_m=accept_m,
                thin=not no_thin,
                clearance_m=clearance_m,
            )
        except NavChatError as err:
            if as_json:
                typer.echo(
                    json.dumps({"status": "error", "lifted": lifted, "error": err.to_dict()})
                )
            raise
        if as_json:
            typer.echo(json.dumps(nav.record(plan)))
        else:
            _print_plan(plan)
        return 0

    bench_app = typer.Typer(help="Benchmarks.", no_args_is_help=True)
    app.add_typer(bench_app, name="bench")

    @bench_app.command("startup")
    def bench_startup_cmd(
        map_spec: str = typer.Option("providence-80km", "--map", help="Map to run on."),
        repeat: int = typer.Option(3, "--repeat", help="Runs per command."),
        as_json: bool = typer.Option(False, "--json", help="Print the rows as JSON."),
    ) -> int:
        """Fresh-process wall times of the main commands, against importing numpy."""
        from navchat.startup_bench import run_startup_bench

        if repeat < 1:
            msg = f"--repeat must be at least 1, not {repeat}"
            raise BadInputError(msg)
        return run_startup_bench(map_spec=map_spec, repeat=repeat, as_json=as_json)

    @bench_app.command("paper")
    def bench_paper_cmd(
        map_spec: str = typer.Option("providence-80km", "--map", help="Map to run on."),
        planners: str = typer.Option("exact,a-s,na-s", "--planners", help="Comma-separated."),
        templates: str | None = typer.Option(None, "--templates", help="e.g. 1,7 (1-based)."),
        records: Path | None = typer.Option(None, "--records", help="Write plan records (JSONL)."),
        time_cap: float = typer.Option(60.0, "--time-cap", help="Seconds per task and planner."),
        as_json: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
    ) -> int:
        """The paper's 112-task benchmark (pvd.csv), as a table like its Figure 6."""
        from navchat.planner.bench import run_paper_bench

        return run_paper_bench(
            map_spec=map_spec,
            planners=[p.strip() for p in planners.split(",") if p.strip()],
            templates=templates,
            records=records,
            time_cap_s=time_cap,
            as_json=as_json,
        )
