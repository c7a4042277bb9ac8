"""The paper's benchmark: the 112 tasks of ``pvd.csv`` (section IV-B, Figure 6).

Every task is planned from the paper's start point (the Providence twins'
centre) by each chosen planner. Per template the table gives, for each
planner: tasks solved (every returned plan is checked), median and largest
time, median Bellman backups, median path length, and how often the planner
found the shortest path any planner found on that task -- the paper's
Figure 6 as a table. Every planner's route gets the same waypoint thinning
(:mod:`navchat.planner.thin`) and corner moves, and ``exact`` then its
visibility search (:mod:`navchat.planner.visibility`); the flown length and
waypoint count are reported, while "shortest" and "exact longer" compare the
graph paths (``stats["graph_length_m"]``), the quantity the planners'
searches optimise. Whether exact's *flown* route is ever longer than a paper
configuration's is counted per template and in total. Times are wall and CPU
(``time.process_time``) per task; exact's are given as ratios to every other
planner's median in the same run. On the 30 km twin only the 42 tasks whose places exist
are run, as in the paper.
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path
from typing import Any

from navchat.errors import (
    BadInputError,
    NavChatError,
    TimeCapError,
    UnknownPlaceError,
    error_record,
)
from navchat.maps.hmap import HierarchicalMap
from navchat.planner.bind import resolve
from navchat.planner.clearance import DEFAULT_CLEARANCE_M
from navchat.planner.core import plan_ltl
from navchat.planner.options import PLANNERS
from navchat.planner.paper_tasks import PaperTask, generated_tasks, load_tasks

__all__ = ["PaperTask", "load_tasks", "run_paper_bench", "run_tasks"]


def _fits(hmap: HierarchicalMap, task: PaperTask) -> bool:
    try:
        for name in task.bindings.values():
            resolve(hmap, name)
    except UnknownPlaceError:
        return False
    return True


def run_tasks(
    hmap: HierarchicalMap,
    tasks: list[PaperTask],
    planners: list[str],
    *,
    time_cap_s: float = 60.0,
    records: Any = None,
    progress: bool = False,
) -> list[dict[str, Any]]:
    """Plan every task with every planner; one result dict per (task, planner)."""
    from rich.progress import Progress

    results = []
    with Progress(disable=not progress, transient=True, console=_stderr_console()) as bar:
        job = bar.add_task("paper benchmark", total=len(tasks) * len(planners))
        for task in tasks:
            for planner in planners:
                t0, c0 = time.perf_counter(), time.process_time()
                info = {"template": task.template_index, "formula": task.formula,
                        "goal": task.goal, "distance_km": task.distance_km}  # fmt: skip
                try:
                    plan = plan_ltl(hmap, task.formula, task.bindings, planner=planner,
                                    time_cap_s=time_cap_s)  # fmt: skip
                    rec = plan.to_dict()
                    res: dict[str, Any] = {"ok": True, "length_m": plan.length_m, **plan.stats,
                                           "waypoints": len(plan.waypoints),
                                           "clear_m": plan.min_clearance_m}  # fmt: skip
                except NavChatError as err:
                    rec = error_record(err, lifted=task.formula)
                    code = "time_cap" if isinstance(err, TimeCapError) else err.code
                    res = {"ok": False, "error": code, "message": err.message}
                res.update(task=task, planner=planner, time_s=time.perf_counter() - t0,
                           cpu_s=time.process_time() - c0)  # fmt: skip
                results.append(res)
                if records is not None:
                    records.write(json.dumps({**rec, "task": info, "planner": planner}) + "\n")
                bar.advance(job)
    return results


def _stderr_console() -> Any:
    from rich.console import Console

    return Console(file=sys.stderr)


def summarise(results: list[dict[str, Any]], planners: list[str]) -> dict[str, Any]:
    """Per template and planner: solved, times, backups, lengths, shortest counts.

    ``shortest`` counts the tasks where the planner's graph path is the
    shortest that any of the paper's configurations found (the paper's
    Figure 6, lower right); ``length_vs_exact`` is the median ratio of its
    flown (thinned) length to the exact planner's on the same task.
    ``exact_longer_than_a_paper_planner`` compares graph paths,
    ``exact_flown_longer_than_a_paper_planner`` the thinned routes.
    """
    lengths: dict[tuple[int, str], dict[str, float]] = {}
    flown: dict[tuple[int, str], dict[str, float]] = {}
    for r in results:
        if r["ok"]:
            key = _key(r["task"])
            lengths.setdefault(key, {})[r["planner"]] = _graph_m(r)
            flown.setdefault(key, {})[r["planner"]] = r["length_m"]
    paper_best = {
        k: min((v for p, v in d.items() if p != "exact"), default=float("inf"))
        for k, d in lengths.items()
    }
    longer = sum(
        1
        for d in lengths.values()
        if "exact" in d and any(d["exact"] > v + 1e-6 for v in d.values())
    )
    flown_longer = sum(
        1 for d in flown.values() if "exact" in d and any(d["exact"] > v + 1e-6 for v in d.values())
    )
    out: dict[str, Any] = {
        "times_s": _times(results, planners, "time_s"),
        "cpu_s": _times(results, planners, "cpu_s"),
        "templates": {},
        "exact_longer_than_a_paper_planner": longer,
        "exact_flown_longer_than_a_paper_planner": flown_longer,
    }
    for t in sorted({r["task"].template_index for r in results}):
        row: dict[str, Any] = {}
        for p in planners:
            rs = [r for r in results if r["task"].template_index == t and r["planner"] == p]
            ok = [r for r in rs if r["ok"]]
            times = [r["time_s"] for r in rs]
            keys = [_key(r["task"]) for r in ok]
            ratios = [
                r["length_m"] / flown[k]["exact"]
                for r, k in zip(ok, keys, strict=True)
                if flown[k].get("exact")
            ]
            row[p] = {
                "tasks": len(rs),
                "solved": len(ok),
                "verified": len(ok),
                "errors": sorted({r["error"] for r in rs if not r["ok"]}),
                "median_time_s": statistics.median(times) if times else None,
                "max_time_s": max(times) if times else None,
                "median_backups": statistics.median([r["bellman_backups"] for r in ok])
                if ok
                else None,
                "median_length_km": statistics.median([r["length_m"] for r in ok]) / 1000
                if ok
                else None,
                "median_graph_km": statistics.median([_graph_m(r) for r in ok]) / 1000
                if ok
                else None,
                "median_waypoints": _median(ok, "waypoints"),
                "closest_m": min(
                    (r["clear_m"] for r in ok if r.get("clear_m") is not None), default=None
                ),
                "median_path_nodes": _median(ok, "path_nodes"),
                "length_vs_exact": statistics.median(ratios) if ratios else None,
                "shortest": sum(
                    _graph_m(r) <= paper_best[k] + 1e-6 for r, k in zip(ok, keys, strict=True)
                ),
            }
        _compare_exact(row, flown, t)
        formula = next(r["task"].formula for r in results if r["task"].template_index == t)
        out["templates"][formula] = row
    return out


def _key(task: PaperTask) -> tuple[int, str]:
    """One task's key: its template and places (generated tasks may share a goal)."""
    return task.template_index, json.dumps(task.bindings, sort_keys=True)


def _times(results: list[dict[str, Any]], planners: list[str], key: str) -> dict[str, Any]:
    """Median and largest of one time (``time_s`` wall, ``cpu_s`` CPU) per planner."""
    per = {p: [r[key] for r in results if r["planner"] == p and key in r] for p in planners}
    return {p: {"median": statistics.median(ts), "max": max(ts)} for p, ts in per.items() if ts}


def _compare_exact(
    row: dict[str, Any], flown: dict[tuple[int, str], dict[str, float]], template: int
) -> None:
    """Add exact's time ratio to each planner's and the template's flown-longer count."""
    ex = row.get("exact")
    if ex is None:
        return
    for cell in row.values():
        mine, theirs = ex["median_time_s"], cell["median_time_s"]
        cell["exact_time_ratio"] = mine / theirs if mine is not None and theirs else None
    ex["flown_longer"] = sum(
        1
        for (t, _), d in flown.items()
        if t == template and "exact" in d and any(d["exact"] > v + 1e-6 for v in d.values())
    )


def _median(rs: list[dict[str, Any]], key: str) -> float | None:
    vals = [r[key] for r in rs if key in r]
    return statistics.median(vals) if vals else None


def _graph_m(r: dict[str, Any]) -> float:
    """The graph path's length (before thinning) of one result."""
    return float(r.get("graph_length_m", r["length_m"]))


def _print(summary: dict[str, Any], planners: list[str], map_name: str, warmup_s: float) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"paper benchmark on {map_name} ({summary['source']})", show_lines=False)
    cols = ("template", "planner", "solved", "median s", "max s", "exact ÷", "backups",
            "length km", "graph km", "× exact", "waypoints", "nodes", "shortest",
            "longer", "closest m")  # fmt: skip
    for col in cols:
        table.add_column(col, justify="left" if col in ("template", "planner") else "right")
    totals = {p: [0, 0] for p in planners}
    for formula, row in summary["templates"].items():
        for i, p in enumerate(planners):
            c = row[p]
            totals[p][0] += c["solved"]
            totals[p][1] += c["tasks"]
            fmt = lambda x, spec: "-" if x is None else format(x, spec)  # noqa: E731
            longer = f"{c['flown_longer']}/{c['tasks']}" if "flown_longer" in c else ""
            table.add_row(formula if i == 0 else "", p, f"{c['solved']}/{c['tasks']}",
                          fmt(c["median_time_s"], ".3f"), fmt(c["max_time_s"], ".3f"),
                          "" if p == "exact" else fmt(c.get("exact_time_ratio"), ".2f"),
                          fmt(c["median_backups"], ",.0f"), fmt(c["median_length_km"], ".2f"),
                          fmt(c["median_graph_km"], ".2f"), fmt(c["length_vs_exact"], ".3f"),
                          fmt(c["median_waypoints"], ".0f"), fmt(c["median_path_nodes"], ".0f"),
                          f"{c['shortest']}/{c['tasks']}", longer,
                          fmt(c.get("closest_m"), ".1f"))  # fmt: skip
        table.add_section()
    console = Console(width=max(Console().width, 150))
    console.print(table)
    console.print(
        "length: flown after thinning and corner moves (and exact's visibility search); graph: "
        "the graph path before thinning; × exact: flown length over exact's; waypoints / nodes: "
        "after / before thinning; shortest: the graph path is the shortest any paper "
        "configuration found; exact ÷: exact's median time over this planner's (same run); "
        "longer: tasks where exact's flown route is longer than some paper configuration's; "
        "closest m: the checker's smallest distance, over the template's tasks, from the flight "
        f"to a place while the task forbids it (asked: {DEFAULT_CLEARANCE_M:g} m)"
    )
    for p, (solved, n) in totals.items():
        console.print(f"{p}: {solved}/{n} planned and verified")
    console.print(_overall_times(summary, planners))
    console.print(_overall_times(summary, planners, (("first_times_s", "first plan, wall"),)))
    longer = summary["exact_longer_than_a_paper_planner"]
    flown_longer = summary["exact_flown_longer_than_a_paper_planner"]
    console.print(
        f"exact's graph path longer than some paper configuration's on {longer} tasks; "
        f"exact's thinned route longer on {flown_longer} tasks; "
        f"warm-up (every planner planned every task once, untimed) {warmup_s:.1f} s; first "
        "plan: that pass, the first plan to the task's places in this process (exact meets "
        "them first and labels them for the others)"
    )


def _overall_times(
    summary: dict[str, Any],
    planners: list[str],
    kinds: tuple[tuple[str, str], ...] = (("times_s", "wall"), ("cpu_s", "CPU")),
) -> str:
    """Exact's median and largest time per task against every other planner's, same run.

    Wall time, and CPU time of the process (the fairer one on a busy machine).
    """
    lines = []
    for key, what in kinds:
        times = summary.get(key, {})
        if "exact" not in times:
            continue
        ex = times["exact"]
        text = f"exact ({what}): median {ex['median']:.3f} s, max {ex['max']:.3f} s per task"
        for p in planners:
            if p != "exact" and p in times and times[p]["median"]:
                ratio = ex["median"] / times[p]["median"]
                text += f"; {ratio:.2f}× {p}'s median ({times[p]['median']:.3f} s)"
        lines.append(text)
    return "\n".join(lines)


def run_paper_bench(
    *,
    map_spec: str = "providence-80km",
    planners: list[str],
    templates: str | None = None,
    records: Path | None = None,
    time_cap_s: float = 60.0,
    as_json: bool = False,
    generated: int = 0,
    seed: int = 0,
) -> int:
    """The ``nav-chat bench paper`` command.

    ``generated`` tasks (:func:`~navchat.planner.paper_tasks.generated_tasks`, drawn with ``seed``)
    replace the 112 of ``pvd.csv`` when it is positive.

    Raises
    ------
    BadInputError
        For an unknown planner or template number, or a negative ``generated``.
    """
    from navchat.maps.store import open_map

    for p in planners:
        if p not in PLANNERS:
            msg = f"unknown planner {p!r}; choose from {', '.join(PLANNERS)}"
            raise BadInputError(msg)
    hmap = open_map(map_spec, progress=sys.stderr.isatty())
    if generated < 0:
        msg = f"--generated takes a number of tasks, 0 or more, not {generated}"
        raise BadInputError(msg)
    source = f"{generated} generated tasks, seed {seed}" if generated else "pvd.csv"
    tasks = [t for t in (generated_tasks(generated, seed) if generated else load_tasks())
             if _fits(hmap, t)]  # fmt: skip
    if templates:
        try:
            wanted = {int(x) for x in templates.split(",") if x.strip()}
        except ValueError:
            msg = f"--templates takes template numbers 1-7 separated by commas, not {templates!r}"
            raise BadInputError(msg) from None
        tasks = [t for t in tasks if t.template_index in wanted]
    if not tasks:
        msg = f"no task of pvd.csv fits the map {map_spec!r} (its places are not on it)"
        raise BadInputError(msg)
    # Warm times: every planner plans every task once, untimed, so the timed pass finds what a
    # running navigator keeps after a place's first use (its labelling, outline corners, compiled
    # kernels), whichever planner happens to meet a place first.
    t0 = time.perf_counter()
    first = run_tasks(hmap, tasks, planners, time_cap_s=time_cap_s, progress=sys.stderr.isatty())
    warmup = time.perf_counter() - t0
    out = records.open("w", encoding="utf-8") if records else None
    try:
        results = run_tasks(hmap, tasks, planners, time_cap_s=time_cap_s, records=out,
                            progress=sys.stderr.isatty())  # fmt: skip
    finally:
        if out is not None:
            out.close()
    summary = summarise(results, planners)
    summary.update(map=map_spec, tasks=len(tasks), warmup_s=warmup, source=source,
                   first_times_s=_times(first, planners, "time_s"))  # fmt: skip
    if as_json:
        print(json.dumps(summary))
    else:
        _print(summary, planners, map_spec, warmup)
    return 0
