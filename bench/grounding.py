"""Benchmark: grounding latency with the bundle's stored embeddings vs embedding on demand.

Measured in one run on the built default map (``providence-80km``):

- a fresh ``nav-chat ground "Lincoln"`` process, wall time (target < 3 s);
- the first ``ground`` after ``Navigator.open()`` (target < 0.5 s);
- per query, median of 5 after a first call, with the stored embeddings, and
  the baseline: the same map with its stored embeddings removed (names
  embedded when recalled, as before embeddings were stored), first call and
  median; ``speed-up = baseline first call / stored first call`` (a query's
  own embedding is cached after its first use, so the later calls of both
  columns embed nothing).

Usage::

    python bench/grounding.py
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from dataclasses import replace

QUERIES = (
    "Lincoln",
    "Woonsockett",
    "W. Warwick",
    "the state forest",
    "a school",
    "Scituate Reservoir",
    "Douglas Forest",
    "the cafe near Hope Street",
)


def _fresh_cli_s() -> float:
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-c", "from navchat.cli import main; main(['ground', 'Lincoln'])"],
        check=True,
        capture_output=True,
    )
    return time.perf_counter() - t0


def _times(resolver: object, query: str) -> tuple[float, float]:
    ground = resolver.ground  # type: ignore[attr-defined]
    t0 = time.perf_counter()
    ground(query)
    first = time.perf_counter() - t0
    rest = []
    for _ in range(5):
        t0 = time.perf_counter()
        ground(query)
        rest.append(time.perf_counter() - t0)
    return first * 1000, statistics.median(rest) * 1000


def main() -> None:
    from navchat.api import Navigator
    from navchat.grounding.resolver import Resolver

    cli = _fresh_cli_s()
    t0 = time.perf_counter()
    nav = Navigator.open()
    opened = time.perf_counter() - t0
    t0 = time.perf_counter()
    nav.ground("Lincoln")
    first = time.perf_counter() - t0
    print(f"fresh `nav-chat ground Lincoln`: {cli:.2f} s (target < 3 s)")
    print(f"Navigator.open(): {opened:.2f} s; first ground after it: {first:.3f} s (< 0.5 s)")
    hmap = nav.map
    stored = Resolver(hmap)
    bare = Resolver(replace(hmap, extras={}))
    # Both build their lookups first (exact, typo, category, meaning paths), so
    # only embedding differs. The query's own embedding is shared (the
    # encoder's cache): the on-demand column pays only for the names.
    for r in (stored, bare):
        for warm in ("Pawtucket", "Cranstn", "the pond", "Rhodes Pond Reservoir"):
            r.ground(warm)
    print(
        f"{'query':28} {'stored 1st':>10} {'median':>8} {'on-demand 1st':>14} {'median':>8} ratio"
    )
    for q in QUERIES:
        s1, sm = _times(stored, q)
        b1, bm = _times(bare, q)
        print(f"{q:28} {s1:9.1f}ms {sm:6.1f}ms {b1:12.1f}ms {bm:6.1f}ms {b1 / max(s1, 1e-3):5.1f}x")


if __name__ == "__main__":
    main()
