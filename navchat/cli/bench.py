"""``nav-chat bench ...``: benchmarks that print tables (the paper's 112 tasks, start-up)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from navchat.errors import BadInputError

__all__ = ["bench_app", "register"]

bench_app = typer.Typer(name="bench", help="Benchmarks.", no_args_is_help=True)


def register(app: typer.Typer) -> None:
    """Add the ``bench`` command group to ``app``."""
    app.add_typer(bench_app, name="bench")


@bench_app.command("paper")
def bench_paper(
    map_spec: Annotated[
        str, typer.Option("--map", "-m", help="Map to run on.")
    ] = "providence-80km",
    planners: Annotated[
        str, typer.Option("--planners", help="Comma-separated.")
    ] = "exact,a-s,na-s",
    templates: Annotated[
        str | None, typer.Option("--templates", help="e.g. 1,7 (1-based).")
    ] = None,
    records: Annotated[
        Path | None, typer.Option("--records", help="Write plan records (JSONL).")
    ] = None,
    time_cap: Annotated[
        float, typer.Option("--time-cap", help="Seconds per task and planner.")
    ] = 60.0,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
    generated: Annotated[
        int,
        typer.Option(
            "--generated",
            help="Run N tasks of the seven templates over random "
            "places of pvd.csv instead of its 112.",
        ),
    ] = 0,
    seed: Annotated[int, typer.Option("--seed", help="Seed of --generated.")] = 0,
) -> int:
    """The paper's 112-task benchmark (pvd.csv), as a table like its Figure 6."""
    from navchat.planner.suite import run_paper_bench

    return run_paper_bench(
        map_spec=map_spec,
        planners=[p.strip() for p in planners.split(",") if p.strip()],
        templates=templates,
        records=records,
        time_cap_s=time_cap,
        as_json=as_json,
        generated=generated,
        seed=seed,
    )


@bench_app.command("startup")
def bench_startup(
    map_spec: Annotated[
        str, typer.Option("--map", "-m", help="Map to run on.")
    ] = "providence-80km",
    repeat: Annotated[int, typer.Option("--repeat", help="Runs per command.")] = 3,
    as_json: Annotated[bool, typer.Option("--json", help="Print the rows as JSON.")] = False,
) -> int:
    """Fresh-process wall times of the main commands, against importing numpy."""
    from navchat.faces.startup_bench import run_startup_bench

    if repeat < 1:
        msg = f"--repeat must be at least 1, not {repeat}"
        raise BadInputError(msg)
    return run_startup_bench(map_spec=map_spec, repeat=repeat, as_json=as_json)
