"""The paper's configurations: value iteration, the discontiguous-edge rule, Algorithm 1, bench."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from planner_toy import toy_map, unit

from navchat.cli import main
from navchat.errors import UnreachableError
from navchat.planner.core import plan_ltl
from navchat.planner.mdp import ALMDP, rewards, rollout, value_iteration
from navchat.planner.paper import _abstract_entries, _level_labels
from navchat.planner.search import graph_of
from navchat.planner.suite import load_tasks, summarise
from navchat.planner.task import prepare

PAPER = ["na-ns", "na-s", "a-s", "a-ns"]
# a thin Middleton between two towns whose centres are Delaunay neighbours across it
CITIES = (
    ("Westville", (0.0, 0.0, 0.45, 0.6)),
    ("Middleton", (0.45, 0.0, 0.55, 1.0)),
    ("Eastham", (0.55, 0.0, 1.0, 0.6)),
)


def test_value_iteration_on_a_chain() -> None:
    # 0 - 1 - 2 - 3, goal reward when entering 3; 4 is a violation next to 0
    indptr = np.array([0, 2, 4, 6, 7, 8])
    indices = np.array([1, 4, 0, 2, 1, 3, 2, 0])
    cls = np.array([0, 2, 0, 0, 0, 1, 0, 0], np.int8)
    reward, terminal = rewards(cls, np.ones(8, bool))
    mdp = ALMDP(indptr, indices, reward, terminal, 5)
    values, sweeps, backups = value_iteration(mdp)
    assert values[2] == 100 and values[1] == 99 and values[0] == 98
    assert backups == 5 * sweeps
    assert rollout(mdp, values, 0) == [0, 1, 2, 3]


def test_discontiguous_edge_is_a_violation() -> None:
    # Westville and Eastham are Delaunay neighbours over Middleton: under G(!b) with
    # b = Middleton the straight city edge must not count as a move
    m = toy_map(50, seed=2, cities=CITIES)
    task = prepare(m, "F(a) & G(!b)", {"a": "Eastham", "b": "Middleton"}, unit(0.1, 0.5))
    city = m.levels["city"]
    g = graph_of(city)
    label = _level_labels(task, city, [0, 1])
    qk = task.q_start
    qk1 = next(iter(task.dfa.accepting))
    _cls, ok = _abstract_entries(task, city, g, qk, qk1, [0, 1], label)
    west, east = city.names.index("Westville"), city.names.index("Eastham")
    direct = np.flatnonzero((g.src == west) & (g.indices == east))
    assert direct.size == 1 and not ok[direct[0]]
    with pytest.raises(UnreachableError):
        plan_ltl(m, "F(a) & G(!b)", {"a": "Eastham", "b": "Middleton"}, start=unit(0.1, 0.5),
                 planner="a-s")  # fmt: skip


@settings(max_examples=4, deadline=None, derandomize=True)
@given(seed=st.integers(0, 1000), sx=st.floats(0.02, 0.98), sy=st.floats(0.02, 0.98))
def test_paper_configurations_are_checked_and_never_shorter_than_exact(
    seed: int, sx: float, sy: float
) -> None:
    m = toy_map(80, seed=seed)
    binds = {"a": "Eastham", "b": "Middleton", "c": "Westville"}
    for formula in ("F(a)", "F(b & F(a))", "(!c U b) & F(b & F(a))"):
        try:
            exact = plan_ltl(m, formula, binds, start=unit(sx, sy))
        except UnreachableError:
            continue
        for p in PAPER:
            try:
                plan = plan_ltl(m, formula, binds, start=unit(sx, sy), planner=p)
            except UnreachableError:
                continue  # greedy configurations may miss; exact may not
            assert plan.planner == p
            assert plan.length_m >= exact.length_m - 1e-6
            if plan.waypoints:
                assert plan.stats["bellman_backups"] > 0


def test_paper_configurations_on_a_real_extract() -> None:
    binds = {"a": "Balzers", "b": "Ruggell", "c": "Eschen", "d": "Vaduz"}
    formula = "(!c U b) & F(b & F(a)) & G(!d)"
    from navchat.maps.store import open_map

    m = open_map("liechtenstein", progress=False)
    exact = plan_ltl(m, formula, binds, start="Schellenberg")
    for p in PAPER:
        plan = plan_ltl(m, formula, binds, start="Schellenberg", planner=p)
        assert plan.length_m >= exact.length_m - 1e-6
        assert plan.stats["bellman_backups"] > 0
        assert all("d" not in w.labels for w in plan.waypoints)


def test_pvd_tasks() -> None:
    tasks = load_tasks()
    assert len(tasks) == 112
    assert len({t.formula for t in tasks}) == 7
    assert {t.template_index for t in tasks} == set(range(1, 8))
    t7 = next(t for t in tasks if t.template_index == 7)
    assert t7.formula == "(!c U b) & F(b & F(a)) & G(!d)"
    assert t7.bindings == {"a": "east providence", "b": "cumberland", "c": "pawtucket",
                           "d": "north providence"}  # fmt: skip


def test_summary_counts_shortest_and_ratio() -> None:
    t = load_tasks()[0]
    results = [
        {"ok": True, "task": t, "planner": "exact", "length_m": 100.0, "time_s": 0.1,
         "bellman_backups": 0},
        {"ok": True, "task": t, "planner": "a-s", "length_m": 120.0, "time_s": 0.2,
         "bellman_backups": 10},
        {"ok": True, "task": t, "planner": "na-s", "length_m": 110.0, "time_s": 0.3,
         "bellman_backups": 30},
    ]  # fmt: skip
    s = summarise(results, ["exact", "a-s", "na-s"])
    row = s["templates"]["F(a)"]
    assert row["na-s"]["shortest"] == 1 and row["a-s"]["shortest"] == 0
    assert row["a-s"]["length_vs_exact"] == pytest.approx(1.2)
    assert s["exact_longer_than_a_paper_planner"] == 0


def test_generated_tasks_that_share_a_goal_are_compared_task_by_task() -> None:
    from navchat.planner.paper_tasks import generated_tasks

    # two tasks of one template to one goal: exact is longer than a-s on the first only
    t1, t2 = (t for t in generated_tasks(14, seed=3) if t.template_index == 2)
    t2.bindings["a"] = t1.bindings["a"]
    runs = [(t1, "exact", 120.0), (t1, "a-s", 110.0), (t2, "exact", 100.0), (t2, "a-s", 100.0)]
    results = [{"ok": True, "task": t, "planner": p, "length_m": m, "time_s": 0.1,
                "bellman_backups": 0} for t, p, m in runs]  # fmt: skip
    s = summarise(results, ["exact", "a-s"])
    assert s["exact_flown_longer_than_a_paper_planner"] == 1
    assert s["templates"][t1.formula]["exact"]["flown_longer"] == 1


def test_bench_rejects_a_negative_generated_count(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "paper", "--map", "liechtenstein", "--generated", "-3"]) == 2
    err = capsys.readouterr().err
    assert "--generated takes a number of tasks" in err and "Traceback" not in err


def test_bench_rejects_a_map_without_the_places(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "paper", "--map", "liechtenstein", "--planners", "exact"]) == 2
    assert "no task of pvd.csv fits" in capsys.readouterr().err
    assert main(["bench", "paper", "--map", "liechtenstein", "--planners", "zz"]) == 2


@pytest.mark.slow
def test_bench_on_the_30km_twin(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    assert main(["bench", "paper", "--map", "providence-30km", "--planners", "exact,a-s",
                 "--templates", "1,7", "--json"]) == 0  # fmt: skip
    summary = json.loads(capsys.readouterr().out)
    assert summary["tasks"] == 12
    for row in summary["templates"].values():
        assert row["exact"]["solved"] == 6 and row["a-s"]["solved"] == 6
    assert summary["exact_longer_than_a_paper_planner"] == 0


@pytest.mark.slow
def test_exact_on_all_112_tasks_of_the_80km_twin() -> None:
    import statistics

    from navchat.maps.store import open_map
    from navchat.planner.suite import run_tasks

    m = open_map("providence-80km", progress=False)
    tasks = load_tasks()
    plan_ltl(m, tasks[0].formula, tasks[0].bindings)  # warm-up: indexes, compiled search
    results = run_tasks(m, tasks, ["exact"])
    assert all(r["ok"] for r in results)
    times = [r["time_s"] for r in results]
    assert statistics.median(times) < 1.0
    assert max(times) < 5.0
