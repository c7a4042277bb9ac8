"""``nav-chat eval ground``: grounding accuracy tables and the paper's Figure 7."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from navchat.errors import BadInputError

__all__ = ["eval_ground"]


def _open_maps(names: list[str]) -> dict[str, Any]:
    from navchat.maps.store import known_maps, open_map

    unknown = [n for n in names if n not in known_maps()]
    if unknown:
        msg = f"unknown map(s) {', '.join(unknown)}; known maps: {', '.join(known_maps())}"
        raise BadInputError(msg)
    return {n: open_map(n) for n in names}


def _print_tables(names: list[Any], cats: list[Any], errors: bool) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console()
    table = Table("dataset", "group", "n", "top-1", "mean ms", title="names")
    for r in names:
        table.add_row(r.dataset, r.group, str(r.n), f"{100 * r.accuracy:.1f}%", f"{r.mean_ms:.1f}")
    console.print(table)
    by_set: dict[str, list[Any]] = {}
    for r in names:
        by_set.setdefault(r.dataset, []).append(r)
    for dataset, rows in by_set.items():
        n, right = sum(r.n for r in rows), sum(r.right for r in rows)
        console.print(f"{dataset}: {right}/{n} = {100 * right / max(n, 1):.1f}% top-1")
    table = Table(
        "map", "expression", "k", "returned", "of the kind", "precision", "recall",
        "top 5 of kind", "approximate", title="categories (judged by OSM tags)",
    )  # fmt: skip
    for c in cats:
        table.add_row(
            c.map, c.expression, str(c.k), str(c.returned), f"{c.of_kind}/{c.on_map} on map",
            f"{100 * c.precision:.0f}%", f"{100 * c.recall:.0f}%", f"{c.top5_of_kind}/5",
            "yes" if c.approximate else "",
        )  # fmt: skip
    console.print(table)
    if errors:
        for r in names:
            for text, meant, got in r.misses[:20]:
                console.print(f"[{r.dataset}/{r.group}] {text!r}: meant {meant}, got {got}")


def _print_figure7(lifted: str, rows: list[Any], png: Path | None) -> None:
    from rich.console import Console
    from rich.table import Table

    from navchat.faces.figure7 import COMMAND

    table = Table("k", *[f"{p} s / km" for p in dict.fromkeys(r.planner for r in rows)])
    table.title = f"Figure 7: {COMMAND!r} → {lifted}"
    for k in sorted({r.k for r in rows}):
        cells = [f"{r.seconds:.2f} / {r.length_m / 1000:.1f}" for r in rows if r.k == k]
        table.add_row(str(k), *cells)
    Console().print(table)
    if png is not None:
        Console().print(f"figure: {png}")


_MAPS = (
    "providence-80km,providence-30km,andorra,boston-small,harrisburg,helsinki,"
    "liechtenstein,litchfield,melun,monaco,porto"
)


def eval_ground(
    maps: Annotated[
        str,
        typer.Option(
            "--maps",
            help="Maps to evaluate on (comma-separated); typed names use providence-80km.",
        ),
    ] = _MAPS,
    planners: Annotated[
        str, typer.Option("--planners", help="Planners for Figure 7 (comma-separated).")
    ] = "exact,a-s,na-s,a-ns",
    figure: Annotated[Path, typer.Option("--figure", help="Figure 7 PNG.")] = Path("figure7.png"),
    no_figure: Annotated[bool, typer.Option("--no-figure", help="Skip Figure 7.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print the rows as JSON.")] = False,
    errors: Annotated[bool, typer.Option("--errors", help="Also print misses.")] = False,
) -> int:
    """Top-1 accuracy of typed and own names, categories by tags, and Figure 7."""
    from rich.console import Console
    from rich.progress import Progress

    from navchat.grounding.evaluate import eval_categories, eval_names

    names = [m.strip() for m in maps.split(",") if m.strip()]
    if "providence-80km" not in names:
        msg = "--maps must include providence-80km (the typed names and Figure 7 use it)"
        raise BadInputError(msg)
    opened = _open_maps(names)
    with Progress(console=Console(stderr=True), transient=True) as prog:
        task = prog.add_task("grounding names", total=None)
        rows = eval_names(opened, advance=lambda n: prog.advance(task, n))
    cats = eval_categories(opened)
    fig_rows: list[Any] = []
    lifted = ""
    if not no_figure:
        from navchat.api import Navigator
        from navchat.faces.figure7 import draw_figure7, run_figure7

        nav = Navigator.open("providence-80km", warm=False)
        chosen = [p.strip() for p in planners.split(",") if p.strip()]
        lifted, fig_rows = run_figure7(nav, chosen)
        draw_figure7(fig_rows, figure)
    if as_json:
        out = {
            "names": [
                {"dataset": r.dataset, "group": r.group, "n": r.n, "top1": r.accuracy,
                 "mean_ms": r.mean_ms, **({"misses": r.misses} if errors else {})}
                for r in rows
            ],
            "categories": [
                {**c.__dict__, "precision": c.precision, "recall": c.recall} for c in cats
            ],
            "figure7": {"lifted": lifted, "rows": [r.__dict__ for r in fig_rows]},
        }  # fmt: skip
        typer.echo(json.dumps(out))
        return 0
    _print_tables(rows, cats, errors)
    if fig_rows:
        _print_figure7(lifted, fig_rows, figure)
    return 0
