"""``nav-chat bench startup``: wall times of fresh processes, against importing numpy.

Each command runs in a new Python process (the same interpreter and
environment as this one) ``repeat`` times. The table gives the median and
the fastest wall time, the median CPU time (user + system of the child
process), and the median wall time over the median of ``python -c "import
numpy"`` measured in the same run, so a busy or slow machine shows as a
slower baseline rather than as a slower nav-chat; on a busy machine the CPU
column is the steadier one. ``Navigator.open()`` (with its warm-up) and
the first and second plan after it are timed inside one process (their
CPU time is that process's own).
"""

from __future__ import annotations

import json
import os
import resource
import statistics
import subprocess
import sys
import time
from typing import Any

from navchat.planner.kernels.compiled import backend

__all__ = ["run_startup_bench"]

_UTTERANCE = "go to Boston and go through the state forest on the way"
_IN_PROCESS = """
import json, time
from navchat import Navigator
o0, s0 = time.process_time(), time.perf_counter()
nav = Navigator.open({map!r})
c0, t0 = time.process_time(), time.perf_counter(); nav.plan({utt!r})
c1, t1 = time.process_time(), time.perf_counter(); nav.plan({utt!r})
c2, t2 = time.process_time(), time.perf_counter()
print(json.dumps([t0 - s0, t1 - t0, t2 - t1, c0 - o0, c1 - c0, c2 - c1]))
"""
_INNER = ("Navigator.open() (warm-up included)", "first plan after open()",
          "second plan after open()")  # fmt: skip


_AVOID = ("F(a) & G(!b)", "--bind", "a=lincoln", "--bind", "b=pawtucket")
_VIA = ("F(b & F(a))", "--bind", "a=Boston", "--bind", "b=Douglas State Forest")


def _cli(*args: str) -> list[str]:
    code = f"from navchat.cli import main; raise SystemExit(main({list(args)!r}))"
    return [sys.executable, "-c", code]


def _commands(map_spec: str) -> list[tuple[str, list[str]]]:
    m = ["--map", map_spec]
    return [
        ('python -c "import numpy"', [sys.executable, "-c", "import numpy"]),
        ("nav-chat --help", _cli("--help")),
        ("nav-chat translate", _cli("translate", _UTTERANCE)),
        ("nav-chat ground", _cli("ground", "the state forest", *m)),
        ("nav-chat plan-ltl F(a) & G(!b)", _cli("plan-ltl", *_AVOID, *m)),
        ("nav-chat plan-ltl F(b & F(a))", _cli("plan-ltl", *_VIA, *m)),
        ("nav-chat plan", _cli("plan", _UTTERANCE, *m)),
    ]


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _child_env() -> dict[str, str]:
    """The environment of the timed processes: this one's, with Python's default bytecode cache.

    With ``PYTHONDONTWRITEBYTECODE`` set (some sandboxes set it), every fresh
    process compiles nav-chat's modules from source again, which a user's
    install does not do; the table says when it was lifted.
    """
    return {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def _run(cmd: list[str]) -> tuple[float, float, str]:
    """Wall and CPU seconds of one fresh process, and its standard output."""
    cpu0, t0 = _children_cpu(), time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, check=False, env=_child_env())
    wall, cpu = time.perf_counter() - t0, _children_cpu() - cpu0
    if done.returncode != 0:
        msg = f"{cmd[-1][:60]!r} exited {done.returncode}: {done.stderr.strip()[-200:]}"
        raise RuntimeError(msg)
    return wall, cpu, done.stdout


def _row(name: str, walls: list[float], cpus: list[float]) -> dict[str, Any]:
    return {"name": name, "median_s": statistics.median(walls), "min_s": min(walls),
            "cpu_s": statistics.median(cpus), "runs": walls}  # fmt: skip


def measure(map_spec: str, repeat: int) -> list[dict[str, Any]]:
    """One row per command: ``name``, ``median_s``, ``min_s``, ``cpu_s``, ``runs``."""
    rows: list[dict[str, Any]] = []
    for name, cmd in _commands(map_spec):
        runs = [_run(cmd) for _ in range(repeat)]
        rows.append(_row(name, [r[0] for r in runs], [r[1] for r in runs]))
    inner: list[list[float]] = []
    script = _IN_PROCESS.format(map=map_spec, utt=_UTTERANCE)
    for _ in range(repeat):
        out = _run([sys.executable, "-c", script])[2]
        inner.append(json.loads(out.strip().splitlines()[-1]))
    for k, name in enumerate(_INNER):
        rows.append(_row(name, [r[k] for r in inner], [r[k + 3] for r in inner]))
    return rows


def run_startup_bench(*, map_spec: str, repeat: int = 3, as_json: bool = False) -> int:
    """The ``nav-chat bench startup`` command: print the table (or JSON)."""
    from rich.console import Console
    from rich.table import Table

    rows = measure(map_spec, repeat)
    kernels = backend()  # the children choose as this process does: same files, same environment
    base = rows[0]["median_s"]
    for r in rows:
        r["vs_numpy"] = r["median_s"] / base if base else None
    if as_json:
        out = {"map": map_spec, "repeat": repeat, "kernels": kernels.name, "rows": rows}
        print(json.dumps(out))
        return 0
    table = Table(title=f"fresh-process wall times on {map_spec} ({repeat} runs each)")
    for col in ("command", "median s", "fastest s", "CPU s", "× import numpy"):
        table.add_column(col, justify="left" if col == "command" else "right")
    for r in rows:
        table.add_row(r["name"], f"{r['median_s']:.3f}", f"{r['min_s']:.3f}",
                      f"{r['cpu_s']:.3f}", f"{r['vs_numpy']:.1f}")  # fmt: skip
    console = Console(width=110)
    console.print(table)
    console.print(
        "open() and the two plans after it are timed inside one process; "
        f"baseline: python -c 'import numpy', {base:.3f} s median in this run"
    )
    console.print(f"planner kernels: {kernels.name}, {kernels.reason}")
    if "PYTHONDONTWRITEBYTECODE" in os.environ:
        console.print(
            "PYTHONDONTWRITEBYTECODE is set here; the timed processes ran without it, so they "
            "read compiled modules from __pycache__ as a default Python install does"
        )
    return 0
