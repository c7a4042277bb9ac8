"""Plans that avoid many places at once ("avoid every school"), as a table of CPU times.

A proposition bound to every landmark whose name holds a word ("school":
some 8,600 on the 80 km twin) is labelled, searched and checked like any
other. Each row runs in a fresh process: the first plan pays for labelling
the places (their edges, insides and corners, then kept), the second is the
same command again, the third a new goal with the same places. The baseline,
in the same process, is the plan to that goal alone (``F(a)``).

Usage::

    python bench/many_places.py
    python bench/many_places.py --word hospital --counts 9,45,500,0
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

_CHILD = """
import json, sys, time
import numpy as np
from navchat.maps.store import open_map
from navchat.planner.core import plan_ltl
hmap = open_map(sys.argv[1], progress=False)
lm = hmap.landmarks
word, count = sys.argv[2], int(sys.argv[3])
feats = [lm.feature(i) for i, s in enumerate(lm.names) if s and word in s.lower()]
feats = feats[:count] if count else feats
def cpu(formula, binds):
    t = time.process_time()
    plan = plan_ltl(hmap, formula, binds)
    return time.process_time() - t, plan
base, _ = cpu("F(a)", {"a": "West Warwick"})
base, _ = cpu("F(a)", {"a": "West Warwick"})
first, plan = cpu("F(a) & G(!b)", {"a": "West Warwick", "b": feats})
again, _ = cpu("F(a) & G(!b)", {"a": "West Warwick", "b": feats})
other, _ = cpu("F(a) & G(!b)", {"a": "Cumberland", "b": feats})
print(json.dumps({"places": len(feats), "base": base, "first": first, "again": again,
                  "other": other, "closest": plan.min_clearance_m}))
"""


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--map", default="providence-80km")
    ap.add_argument("--word", default="school")
    ap.add_argument("--counts", default="9,45,500,0", help="places per row (0: all of them)")
    args = ap.parse_args()
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"plans avoiding many '{args.word}' places on {args.map} (CPU s)")
    for col in ("places", "F(a) alone", "first", "again", "new goal", "again ÷ alone", "closest m"):
        table.add_column(col, justify="right")
    for count in [int(c) for c in args.counts.split(",") if c.strip()]:
        start = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", _CHILD, args.map, args.word, str(count)],
                             capture_output=True, text=True, check=False)  # fmt: skip
        if out.returncode != 0:
            print(f"many_places: the row of {count} failed: {out.stderr.strip()[-300:]}")
            return 1
        r = json.loads(out.stdout.strip().splitlines()[-1])
        table.add_row(f"{r['places']:,}", f"{r['base']:.3f}", f"{r['first']:.2f}",
                      f"{r['again']:.2f}", f"{r['other']:.2f}", f"{r['again'] / r['base']:.0f}×",
                      f"{r['closest']:.0f}" if r["closest"] is not None else "-")  # fmt: skip
        print(f"  row of {r['places']:,} places: {time.perf_counter() - start:.0f} s", flush=True)
    Console().print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
