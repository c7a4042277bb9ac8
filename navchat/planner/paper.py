"""The paper's four planner configurations (sections III-C, III-D; Figure 6).

* ``na-ns``: no abstraction, no semantic filter -- value iteration over the
  whole landmark-level AL-MDP of each subtask;
* ``na-s``: the landmark level after semantic filtering (Algorithm 1);
* ``a-s``: each subtask's AL-MDP at the highest level its propositions allow
  (cities when they are all towns), semantic filter, then an A* projection of
  the abstract path onto the landmark edges that meet its locations (found
  through the landmark edge R-tree), Figure 3;
* ``a-ns``: the same without the filter.

Subtasks are the DFA transitions ``(q_k, q_k+1)`` along the shortest chain of
DFA states from the start to acceptance that the map's letters allow (Fig. 4);
when a chain cannot be planned the next one is tried.
"""

from __future__ import annotations

import itertools
import time
from collections import deque
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely
from numpy.typing import NDArray

from navchat.errors import UnreachableError
from navchat.ltl.formula import to_str
from navchat.maps.hmap import LEVEL_NAMES, Level
from navchat.planner.labels import point_mask
from navchat.planner.mdp import ALMDP, rewards, rollout, value_iteration
from navchat.planner.search import Graph, entry_sequences, graph_of, product_search
from navchat.planner.semantic import filtered_entries

if TYPE_CHECKING:
    from navchat.planner.task import Task

__all__ = ["dfa_chains", "plan_paper"]

_MAX_CHAINS = 6


def dfa_chains(task: Task) -> list[list[int]]:
    """Chains of DFA states from the start state to acceptance, fewest subtasks first."""
    dfa = task.dfa
    letters = sorted(set(task.letters.letters) | {task.start_letter})
    q0 = int(task.cand_q[task.first_candidate()])
    succ = {
        q: sorted({int(dfa.table[q, a]) for a in letters} - {q})
        for q in range(dfa.n_states)
        if task.live[q]
    }
    chains: list[list[int]] = []
    todo = deque([[q0]])
    while todo and len(chains) < _MAX_CHAINS:
        chain = todo.popleft()
        if chain[-1] in dfa.accepting:
            chains.append(chain)
            continue
        for q in succ.get(chain[-1], []):
            if task.live[q] and q not in chain:
                todo.append([*chain, q])
    return chains


def _relevant_bits(task: Task, qk: int, qk1: int) -> list[int]:
    """Propositions whose truth changes the class (stay, goal, other) of some letter."""
    row = task.dfa.table[qk]
    cls = np.where(row == qk, 0, np.where(row == qk1, 1, 2))
    masks = np.arange(row.shape[0])
    return [b for b in range(len(task.dfa.props)) if np.any(cls != cls[masks ^ (1 << b)])]


def _classes(
    table: NDArray[np.int16], qk: int, qk1: int, seq_last: NDArray[np.integer[Any]]
) -> NDArray[np.int8]:
    nxt = table[qk, seq_last]
    return np.where(nxt == qk, 0, np.where(nxt == qk1, 1, 2)).astype(np.int8)


def _landmark_entries(
    task: Task, g: Graph, qk: int, qk1: int
) -> tuple[NDArray[np.int8], NDArray[np.bool_]]:
    """Class of ``L(s')`` and the crossed-states rule for every landmark edge entry."""
    el, table = task.letters, task.dfa.table
    lv, lw = el.node[g.src], el.node[g.indices]
    cls = _classes(table, qk, qk1, lw)
    cls[lv == lw] = 0  # an unchanged letter is not read again (collapsed trace)
    ok = np.ones(g.indices.shape[0], np.bool_)
    ptr, length, flat = entry_sequences(g, el)
    for e in np.flatnonzero(ptr >= 0):
        inner = flat[ptr[e] : ptr[e] + length[e] - 1]  # letters crossed before s'
        ok[e] = bool(np.all(table[qk, inner] == qk))
    return cls, ok


def _level_labels(task: Task, level: Level, bits: list[int]) -> NDArray[np.int64]:
    """Labels at ``level``: a location carries a proposition bound at its level or above."""
    out = np.zeros(len(level), np.int64)
    for b in bits:
        for ft in task.bound[task.dfa.props[b]]:
            if ft.level == level.name:
                out[ft.index] |= 1 << b
            elif ft.level in level.parents:
                out[level.parents[ft.level] == ft.index] |= 1 << b
    return out


def _abstract_entries(
    task: Task, level: Level, g: Graph, qk: int, qk1: int, bits: list[int], label: NDArray[np.int64]
) -> tuple[NDArray[np.int8], NDArray[np.bool_]]:
    table = task.dfa.table
    cls = _classes(table, qk, qk1, label[g.indices])
    cls[label[g.src] == label[g.indices]] = 0
    ok = np.ones(g.indices.shape[0], np.bool_)
    lines = level.edge_lines
    for b in bits:
        if table[qk, 1 << b] == qk:
            continue  # crossing this proposition alone keeps q_k: harmless
        for ft in task.bound[task.dfa.props[b]]:
            geom = task.hmap.levels[ft.level].geometry_at(ft.index)
            hit = np.asarray(shapely.intersects(lines, geom))[g.eid]
            # V - s': the crossed state is neither where the edge starts nor ends
            inside = ((label[g.src] >> b) & 1).astype(bool) | ((label[g.indices] >> b) & 1).astype(
                bool
            )
            ok &= ~(hit & ~inside)
    return cls, ok


def _mdp(
    g: Graph,
    cls: NDArray[np.int8],
    ok: NDArray[np.bool_],
    keep: NDArray[np.bool_] | None,
    n_active: int,
) -> ALMDP:
    reward, terminal = rewards(cls, ok)
    n = g.indptr.shape[0] - 1
    if keep is None:
        return ALMDP(g.indptr, g.indices, reward, terminal, n_active)
    counts = np.bincount(g.src[keep], minlength=n)
    indptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    return ALMDP(indptr, g.indices[keep], reward[keep], terminal[keep], n_active)


def _salient(task: Task, bits: list[int], level: Level) -> list[tuple[int, NDArray[np.bool_]]]:
    """Υ: for each relevant proposition, the locations of ``level`` each feature covers."""
    out = []
    for b in bits:
        for ft in task.bound[task.dfa.props[b]][:20]:
            if level.name == "landmark":
                reg = [[r for r in task.regions[b] if r.key[:2] == (ft.level, ft.index)]]
                mask = point_mask(reg, level.lat, level.lon) > 0
            else:
                mask = _level_labels_one(level, ft)
            if mask.any():
                out.append((b, mask))
    return out


def _level_labels_one(level: Level, ft: Any) -> NDArray[np.bool_]:
    if ft.level == level.name:
        m = np.zeros(len(level), np.bool_)
        m[ft.index] = True
        return m
    return np.asarray(level.parents[ft.level] == ft.index)


def _solve(
    task: Task,
    level: Level,
    s0: int,
    qk: int,
    qk1: int,
    bits: list[int],
    filtered: bool,
    deadline: float | None,
    stats: dict[str, int],
) -> list[int] | None:
    """One subtask's AL-MDP at ``level``: the greedy path of locations, or None."""
    g = graph_of(level)
    if level.name == "landmark":
        cls, ok = _landmark_entries(task, g, qk, qk1)
        label = None
    else:
        label = _level_labels(task, level, bits)
        cls, ok = _abstract_entries(task, level, g, qk, qk1, bits, label)
    keep = None
    n_active = len(level)
    if filtered:
        sal = _salient(task, bits, level)
        keep, nodes, x = filtered_entries(g.indptr, g.indices, g.weight, g.lat, g.lon, s0, sal, ok)
        stats["expanded"] += x
        n_active = int(nodes.sum())
    mdp = _mdp(g, cls, ok, keep, n_active)
    values, _, backups = value_iteration(mdp, deadline=deadline)
    stats["bellman_backups"] += backups
    stats["states"] += n_active
    return rollout(mdp, values, s0)


def _project(
    task: Task, level: Level, path: list[int], v: int, qk: int, qk1: int, stats: dict[str, int]
) -> list[int] | None:
    """A* on the landmark edges meeting the abstract path's locations (Fig. 3)."""
    lm = task.hmap.landmarks
    geoms = [level.geometry_at(s) for s in path]
    edges = np.unique(
        np.concatenate([lm.edge_tree.query(gm, predicate="intersects") for gm in geoms])
    )
    node_ok = np.zeros(len(lm), np.bool_)
    node_ok[lm.edges[edges].ravel()] = True
    node_ok[v] = True
    live = np.zeros(task.dfa.n_states, np.bool_)
    live[[qk, qk1]] = True
    one = (np.array([v]), np.array([qk]), np.array([0.0]))
    res = product_search(
        lm, task.dfa, task.letters, live, *one, accepting=frozenset({qk1}), node_ok=node_ok,
        end_inside=True,
    )  # fmt: skip
    stats["expanded"] += res.expanded
    return res.nodes or None


def plan_paper(
    task: Task, planner: str, time_cap_s: float | None = None
) -> tuple[list[int], dict[str, int]]:
    """Plan ``task`` with one of the paper's configurations.

    Returns
    -------
    nodes : list of int
        Landmark waypoints after the start.
    stats : dict
        ``states`` (MDP states over all subtasks), ``expanded`` (A* expansions),
        ``bellman_backups``.

    Raises
    ------
    UnreachableError
        When no chain of subtasks can be planned.
    TimeCapError
        When ``time_cap_s`` passes.
    """
    deadline = None if time_cap_s is None else time.perf_counter() + time_cap_s
    abstract, filtered = planner.startswith("a-"), planner.endswith("-s")
    lm = task.hmap.landmarks
    stats = {"states": 0, "expanded": 0, "bellman_backups": 0}
    chains = dfa_chains(task) if len(task.cand_node) else []
    for chain in chains:
        v = int(task.cand_node[task.first_candidate()])
        nodes = [v]
        for qk, qk1 in itertools.pairwise(chain):
            bits = _relevant_bits(task, qk, qk1)
            lowest = min(
                (LEVEL_NAMES.index(ft.level) for b in bits for ft in task.bound[task.dfa.props[b]]),
                default=0,
            )
            level = task.hmap.levels[LEVEL_NAMES[lowest]] if abstract else lm
            if level.name != "landmark" and len(level) > 1 and level.name in lm.parents:
                s0 = int(lm.parents[level.name][v])
                if s0 < 0:
                    s0 = int(level.nearest(float(lm.lat[v]), float(lm.lon[v]))[0][0])
                path = _solve(task, level, s0, qk, qk1, bits, filtered, deadline, stats)
                seg = _project(task, level, path, v, qk, qk1, stats) if path else None
                if seg is None:  # the abstract plan does not project: plan this subtask flat
                    seg = _solve(task, lm, v, qk, qk1, bits, filtered, deadline, stats)
            else:
                seg = _solve(task, lm, v, qk, qk1, bits, filtered, deadline, stats)
            if seg is None:
                break
            nodes += seg[1:]
            v = seg[-1]
        else:
            return nodes, stats
    msg = f"the {planner} planner found no route satisfying {to_str(task.formula)!r}"
    raise UnreachableError(msg)
