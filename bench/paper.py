"""The paper's 112-task benchmark (pvd.csv) as a script; same as ``nav-chat bench paper``.

Prints, per template and planner, tasks solved and verified, median and largest
time, Bellman backups, median length, the median length ratio against the
``exact`` planner measured in the same run, and how often each planner found the
shortest path among the paper's configurations (the paper's Figure 6).

Usage::

    python bench/paper.py --map providence-80km --planners exact,a-s,na-s,a-ns
    python bench/paper.py --map providence-30km --planners exact,na-ns --time-cap 60
"""

from __future__ import annotations

import argparse
from pathlib import Path

from navchat.planner.suite import run_paper_bench


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--map", default="providence-80km")
    ap.add_argument("--planners", default="exact,a-s,na-s,a-ns")
    ap.add_argument("--templates", default=None, help="e.g. 1,7")
    ap.add_argument("--records", type=Path, default=None)
    ap.add_argument("--time-cap", type=float, default=60.0)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    return run_paper_bench(
        map_spec=args.map,
        planners=[p for p in args.planners.split(",") if p],
        templates=args.templates,
        records=args.records,
        time_cap_s=args.time_cap,
        as_json=args.json,
    )


if __name__ == "__main__":
    raise SystemExit(main())
