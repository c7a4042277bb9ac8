"""Benchmark: build time, bundle load time and peak memory per map.

Each map is built in one fresh subprocess and loaded in another, so peak
memory (``ru_maxrss``, which includes the ~100 MB of Python + numpy + shapely
+ osmium imports) belongs to that step alone. The baseline of the ratio
column is the build measured in the same run: ``speed-up = build / load``
(the bundle must load at least 20x faster than the map builds).

Usage::

    python bench/map_build.py              # the shipped extracts, and the twins
    python bench/map_build.py --no-twins   # extracts only
    python bench/map_build.py --only porto,monaco
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

LOAD_REPEATS = 5


def _maxrss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _child_build(spec: str, out: str) -> dict[str, float | int | str]:
    """Generate (twins) + read + build + save one map; report times and peak memory."""
    from navchat.maps import FORMAT_VERSION  # noqa: F401  (warm imports before timing)
    from navchat.maps.bundle import save_bundle
    from navchat.maps.store import TWIN_CENTER, TWIN_MAPS, build_osm, builtin_path

    gen_s = 0.0
    if spec in TWIN_MAPS:
        from navchat.maps.twin.generate import write_twin_pbf

        t0 = time.perf_counter()
        path = write_twin_pbf(
            Path(out).with_suffix(".osm.pbf"), radius_km=TWIN_MAPS[spec], progress=False
        )
        gen_s = time.perf_counter() - t0
        center: tuple[float, float] | None = TWIN_CENTER
        radius: float | None = TWIN_MAPS[spec]
    else:
        found = builtin_path(spec)
        path = found if found is not None else Path(spec)
        center, radius = None, None
    t0 = time.perf_counter()
    hmap = build_osm(path, center=center, radius_km=radius, progress=False)
    build_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    save_bundle(hmap, out)
    save_s = time.perf_counter() - t0
    info = hmap.info()["levels"]
    return {
        "map": spec,
        "landmarks": info["landmark"]["count"],
        "neighbourhoods": info["neighbourhood"]["count"],
        "cities": info["city"]["count"],
        "generate_s": gen_s,
        "build_s": build_s,
        "save_s": save_s,
        "build_peak_mb": _maxrss_mb(),
        "bundle_mb": sum(p.stat().st_size for p in Path(out).iterdir()) / 1e6,
    }


def _child_load(out: str) -> dict[str, float]:
    """Load the bundle ``LOAD_REPEATS`` times (checksums verified each time)."""
    from navchat.maps.bundle import load_bundle

    times = []
    for _ in range(LOAD_REPEATS):
        t0 = time.perf_counter()
        hmap = load_bundle(out)
        times.append(time.perf_counter() - t0)
        del hmap
    return {"load_s": min(times), "load_first_s": times[0], "load_peak_mb": _maxrss_mb()}


def _run_child(*args: str) -> dict[str, float | int | str]:
    cmd = [sys.executable, __file__, *args]
    res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(args)} failed:\n{res.stderr.strip()}")
    return json.loads(res.stdout.strip().splitlines()[-1])


def _table(rows: list[dict[str, float | int | str]]) -> None:
    from rich.console import Console
    from rich.table import Table

    t = Table(title="map build vs bundle load (speed-up = build / load; must be >= 20)")
    cols = [
        ("map", "map", "{}"),
        ("landmarks", "landmarks", "{:,}"),
        ("nbhd", "neighbourhoods", "{:,}"),
        ("cities", "cities", "{:,}"),
        ("generate s", "generate_s", "{:.2f}"),
        ("build s", "build_s", "{:.3f}"),
        ("load s", "load_s", "{:.4f}"),
        ("speed-up", "speedup", "{:.0f}x"),
        ("build peak MB", "build_peak_mb", "{:.0f}"),
        ("load peak MB", "load_peak_mb", "{:.0f}"),
        ("bundle MB", "bundle_mb", "{:.1f}"),
    ]
    for head, _, _ in cols:
        t.add_column(head, justify="left" if head == "map" else "right")
    for r in rows:
        t.add_row(*[fmt.format(r[key]) for _, key, fmt in cols])
    Console(width=max(140, Console().width)).print(t)


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--twins",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="also the Providence twins (default: when navchat.maps.twin.generate exists)",
    )
    parser.add_argument("--only", default="", help="comma-separated map names")
    parser.add_argument("--json", action="store_true", help="print one JSON record per map")
    parser.add_argument("--child-build", nargs=2, metavar=("SPEC", "OUT"), help=argparse.SUPPRESS)
    parser.add_argument("--child-load", metavar="OUT", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child_build:
        print(json.dumps(_child_build(*args.child_build)))
        return 0
    if args.child_load:
        print(json.dumps(_child_load(args.child_load)))
        return 0

    from navchat.maps.store import BUILTIN_MAPS, TWIN_MAPS

    specs = sorted(BUILTIN_MAPS)
    twins = (
        args.twins
        if args.twins is not None
        else importlib.util.find_spec("navchat.maps.twin.generate") is not None
    )
    if twins:
        specs += sorted(TWIN_MAPS)
    if args.only:
        specs = [s.strip() for s in args.only.split(",") if s.strip()]
    rows = []
    with tempfile.TemporaryDirectory(prefix="navchat-bench-") as tmp:
        os.environ["NAVCHAT_CACHE_DIR"] = tmp
        for spec in specs:
            out = str(Path(tmp) / spec)
            row = _run_child("--child-build", spec, out)
            row.update(_run_child("--child-load", out))
            row["speedup"] = float(row["build_s"]) / float(row["load_s"])
            rows.append(row)
            if args.json:
                print(json.dumps(row), flush=True)
            else:
                print(
                    f"{spec}: build {row['build_s']:.3f} s, load {row['load_s']:.4f} s",
                    file=sys.stderr,
                )
    if not args.json:
        _table(rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
