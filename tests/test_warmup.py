"""A warmed navigator answers its first command without loading, compiling or building anything,
and with the plan an unwarmed one makes."""

from __future__ import annotations

import sys
from typing import Any

import numpy as np
import pytest

from navchat.api import Navigator
from navchat.maps.hmap import HierarchicalMap
from navchat.planner.kernels.compiled import Kernel

MAP = "liechtenstein"
# The warm-up's own template (a goal and a via) about other places than its own.
COMMAND = "go to Balzers and go through the castle on the way"
START = (47.1410, 9.5215)  # Vaduz


def _kernels() -> dict[str, bool]:
    """Every planner kernel: whether this process has loaded (or JIT-compiled) it yet."""
    return {repr(k): k._impl is not None for k in Kernel.registry}


def _built(hmap: HierarchicalMap) -> dict[str, Any]:
    """What the map holds beyond its data: derived state by name, geometries decoded."""
    out: dict[str, Any] = {"map": hmap.derived.names()}
    for name, lv in hmap.levels.items():
        # a place's own caches ("...vertex_landmarks.(region)") are the command's work
        keys = [k for k in lv.derived.names() if "(" not in k]
        out[name] = (keys, lv.geometry_decoded)
    return out


@pytest.fixture(scope="module")
def warmed() -> Navigator:
    return Navigator.open(MAP)


def test_warm_up_is_reported_and_does_each_step(warmed: Navigator) -> None:
    assert set(warmed.warm_s) == {"indexes", "plan", "ground", "plan_ltl"}
    assert Navigator.open(MAP, warm=False).warm_s == {}


def test_first_command_after_a_warm_open_loads_and_builds_nothing(warmed: Navigator) -> None:
    modules, kernels, built = set(sys.modules), _kernels(), _built(warmed.map)
    plan = warmed.plan(COMMAND, start=START)
    assert plan.length_m > 0
    assert sorted(set(sys.modules) - modules) == []  # no model, library or MONA run loaded now
    assert _kernels() == kernels  # no kernel loaded or compiled now
    assert _built(warmed.map) == built  # no graph, index, resolver or geometry array built


def test_warm_up_changes_no_plan(warmed: Navigator) -> None:
    cold = Navigator.open(MAP, warm=False)
    a = warmed.record(warmed.plan(COMMAND, start=START))
    b = cold.record(cold.plan(COMMAND, start=START))
    for r in (a, b):
        r.pop("timing_s")
    assert a == b


def test_a_bundle_decodes_one_geometry_or_all_alike(liechtenstein: HierarchicalMap) -> None:
    opened = Navigator.open(MAP, warm=False).map
    lv = opened.landmarks
    assert not lv.geometry_decoded  # a bundle's landmarks wait as WKB
    some = np.linspace(0, len(lv) - 1, 25).astype(int)
    one_by_one = [lv.geometry_at(i) for i in some]
    assert not lv.geometry_decoded
    assert all(g.equals_exact(lv.geometry[i], 0.0) for g, i in zip(one_by_one, some, strict=True))
    assert lv.geometry_decoded
    built = liechtenstein.landmarks
    assert all(lv.geometry[i].equals_exact(built.geometry_at(i), 0.0) for i in some)
