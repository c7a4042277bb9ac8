"""A fresh process loads only what its command needs, and reuses what earlier ones cached."""

from __future__ import annotations

import json
import subprocess
import sys

from navchat.maps.hmap import HierarchicalMap

# Run one CLI command in this process, then report the heavy modules it imported and the
# compiled kernels numba had to compile instead of reading from its disk cache.
_PROBE = """
import json, sys
from navchat.cli import main
code = main({args!r})
heavy = ("torch", "ltlf2dfa", "sklearn", "scipy.spatial", "osmium", "transformers",
         "sentence_transformers", "numba")
loaded = [m for m in heavy if m in sys.modules]
misses = []
if "numba" in loaded:
    from numba.core.registry import CPUDispatcher
    misses = sorted(
        f"{{name}}.{{k}}" for name, mod in list(sys.modules.items()) if name.startswith("navchat")
        for k, v in vars(mod).items()
        if isinstance(v, CPUDispatcher) and sum(v.stats.cache_misses.values())
    )
print(json.dumps({{"code": code, "loaded": loaded, "misses": misses}}))
"""


def _probe(*args: str) -> dict[str, object]:
    done = subprocess.run(
        [sys.executable, "-c", _PROBE.format(args=list(args))],
        capture_output=True,
        text=True,
        check=True,
        timeout=600,
    )
    result: dict[str, object] = json.loads(done.stdout.strip().splitlines()[-1])
    return result


def test_plan_ltl_needs_no_torch_no_mona_and_no_numba(liechtenstein: HierarchicalMap) -> None:
    args = ("plan-ltl", "F(a) & G(!b)", "--bind", "a=Vaduz", "--bind", "b=Schaan",
            "--map", "liechtenstein", "--json")  # fmt: skip
    first = _probe(*args)
    assert first["code"] == 0
    assert not {"torch", "transformers", "sentence_transformers"} & set(first["loaded"])  # type: ignore[arg-type]
    # The second process finds the automaton on disk, and the kernels were compiled at
    # install: no ltlf2dfa, no numba (its start-up alone cost a fresh process ~1.2 s).
    second = _probe(*args)
    assert second == {"code": 0, "loaded": [], "misses": []}


def test_ground_loads_no_planner_and_no_torch(liechtenstein: HierarchicalMap) -> None:
    # Grounding embeds with numpy and needs no compiled planner kernels.
    probe = _probe("ground", "the castle", "--map", "liechtenstein", "--json")
    assert probe == {"code": 0, "loaded": [], "misses": []}


def test_plan_from_english_imports_no_torch(liechtenstein: HierarchicalMap) -> None:
    # The translator runs in numpy: reading the command costs no torch import (issue 13).
    out = _probe("plan", "go to Vaduz but never enter Schaan", "--map", "liechtenstein", "--json")
    assert out["code"] == 0
    assert "torch" not in out["loaded"]  # type: ignore[operator]
