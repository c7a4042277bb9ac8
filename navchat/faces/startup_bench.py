"""``nav-chat bench startup``: wall times of fresh processes, against importing numpy.

Each command runs in a new Python process (the same interpreter and
environment as this one) ``repeat`` times; the table gives the median and
the fastest wall time and the median over the median of ``python -c "import
numpy"`` measured in the same run, so a busy or slow machine shows as a
slower baseline rather than as a slower nav-chat. The first and second plan
after ``Navigator.open()`` are timed inside one process (the open itself not
included).
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import time
from typing import Any

__all__ = ["run_startup_bench"]

_UTTERANCE = "go to Boston and go through the state forest on the way"
_IN_PROCESS = """
import json, time
from navchat import Navigator
nav = Navigator.open({map!r})
t0 = time.perf_counter(); nav.plan({utt!r}); t1 = time.perf_counter()
nav.plan({utt!r}); t2 = time.perf_counter()
print(json.dumps([t1 - t0, t2 - t1]))
"""


_BINDS = ("--bind", "a=Boston", "--bind", "b=Douglas State Forest")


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
        ("nav-chat plan-ltl", _cli("plan-ltl", "F(b & F(a))", *_BINDS, *m)),
        ("nav-chat plan", _cli("plan", _UTTERANCE, *m)),
    ]


def _wall(cmd: list[str]) -> tuple[float, str]:
    t0 = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        msg = f"{cmd[-1][:60]!r} exited {done.returncode}: {done.stderr.strip()[-200:]}"
        raise RuntimeError(msg)
    return wall, done.stdout


def measure(map_spec: str, repeat: int) -> list[dict[str, Any]]:
    """One row per command: ``name``, ``median_s``, ``min_s``, ``runs``."""
    rows: list[dict[str, Any]] = []
    for name, cmd in _commands(map_spec):
        walls = [_wall(cmd)[0] for _ in range(repeat)]
        rows.append({"name": name, "median_s": statistics.median(walls), "min_s": min(walls),
                     "runs": walls})  # fmt: skip
    first: list[float] = []
    second: list[float] = []
    script = _IN_PROCESS.format(map=map_spec, utt=_UTTERANCE)
    for _ in range(repeat):
        a, b = json.loads(_wall([sys.executable, "-c", script])[1].strip().splitlines()[-1])
        first.append(a)
        second.append(b)
    for name, vals in (("first plan after open()", first), ("second plan after open()", second)):
        rows.append({"name": name, "median_s": statistics.median(vals), "min_s": min(vals),
                     "runs": vals})  # fmt: skip
    return rows


def run_startup_bench(*, map_spec: str, repeat: int = 3, as_json: bool = False) -> int:
    """The ``nav-chat bench startup`` command: print the table (or JSON)."""
    from rich.console import Console
    from rich.table import Table

    rows = measure(map_spec, repeat)
    base = rows[0]["median_s"]
    for r in rows:
        r["vs_numpy"] = r["median_s"] / base if base else None
    if as_json:
        print(json.dumps({"map": map_spec, "repeat": repeat, "rows": rows}))
        return 0
    table = Table(title=f"fresh-process wall times on {map_spec} ({repeat} runs each)")
    for col in ("command", "median s", "fastest s", "× import numpy"):
        table.add_column(col, justify="left" if col == "command" else "right")
    for r in rows:
        table.add_row(r["name"], f"{r['median_s']:.3f}", f"{r['min_s']:.3f}",
                      f"{r['vs_numpy']:.1f}")  # fmt: skip
    console = Console(width=100)
    console.print(table)
    console.print(
        "the two plans after open() are timed inside one process (open not included); "
        f"baseline: python -c 'import numpy', {base:.3f} s median in this run"
    )
    return 0
