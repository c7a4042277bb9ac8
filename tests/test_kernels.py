"""The planner's kernels run compiled ahead of time, and plan as numba's JIT would."""

from __future__ import annotations

import ast
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from navchat.maps.hmap import EARTH_RADIUS_M, HierarchicalMap
from navchat.planner.kernels import compiled, greatcircle

KERNELS = Path(compiled.__file__).parent
_WHICH = (
    "from navchat.planner.kernels.compiled import backend; "
    "b = backend(); print(b.reason); print(b.name)"
)


def _run(code: str, **env: str) -> str:
    done = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        timeout=900,
        env={**os.environ, **env},
    )
    return done.stdout.strip().splitlines()[-1]


def test_the_install_compiled_the_kernels_from_these_sources() -> None:
    # pip install -e . builds them (setup.py); a stale or missing build falls back to the JIT,
    # which costs every fresh process numba's start-up.
    env = {k: v for k, v in os.environ.items() if k != compiled.ENV}
    done = subprocess.run([sys.executable, "-c", _WHICH], capture_output=True, text=True,
                          check=True, env=env)  # fmt: skip
    reason, name = done.stdout.strip().splitlines()
    assert name == "compiled", reason


def test_jit_is_chosen_when_asked() -> None:
    assert _run(_WHICH, **{compiled.ENV: "jit"}) == "jit"


def test_kernels_import_only_numpy_and_each_other() -> None:
    # setup.py imports them to compile them, where only numba and numpy are installed
    allowed = {"__future__", "heapq", "numpy", "hashlib", "importlib", "os", "sys", "collections",
               "dataclasses", "pathlib", "types", "typing", "numba"}  # fmt: skip
    for path in KERNELS.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            for name in names:
                ok = name.split(".")[0] in allowed or name.startswith("navchat.planner.kernels")
                assert ok, f"{path.name} imports {name}"


def test_kernels_use_the_maps_earth_radius() -> None:
    assert greatcircle.EARTH_RADIUS_M == EARTH_RADIUS_M


_PLANS = """
import json
from navchat.api import Navigator
nav = Navigator.open("liechtenstein", warm=False)
out = []
for formula, binding in [
    ("F(a) & G(!b)", {"a": "Vaduz", "b": "Schaan"}),
    ("F(b & F(a))", {"a": "Balzers", "b": "Triesenberg"}),
    ("(!c U b) & F(b & F(a)) & G(!d)", {"a": "Ruggell", "b": "Eschen", "c": "Triesen",
                                         "d": "Balzers"}),
]:
    for planner in ("exact", "a-s"):
        r = nav.record(nav.plan_ltl(formula, binding, planner=planner))
        r.pop("timing_s")
        out.append(r)
print(json.dumps(out, sort_keys=True))
"""


@pytest.mark.slow
def test_compiled_kernels_plan_as_the_jit_does(liechtenstein: HierarchicalMap) -> None:
    compiled_plans = json.loads(_run(_PLANS))
    jit_plans = json.loads(_run(_PLANS, **{compiled.ENV: "jit"}))
    assert [p["length_m"] for p in compiled_plans] == [p["length_m"] for p in jit_plans]
    assert compiled_plans == jit_plans
