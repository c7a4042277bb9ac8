"""AL-MDPs of one subtask and value iteration (paper section III-C, Definition 2).

For the subtask ``(q_k, q_k+1)`` of a DFA, a state is a location of one level,
an action an edge of that level's graph (maybe filtered), and the reward of
taking edge ``e`` from ``s`` to ``s'`` is the paper's:

* ``+100`` (and the episode ends) when every proposition-carrying state the
  edge crosses on the way keeps the DFA in ``q_k`` and ``L(s')`` moves it to
  ``q_k+1``;
* ``-1`` when the crossed states keep ``q_k`` and so does ``L(s')``;
* ``-100`` (the episode ends) otherwise -- the discontiguous-edge rule: an
  edge from city A to city B through an avoided city C is a violation even
  though A and B are neighbours in the graph.

One change, for long ranges: a violation is made prohibitive (``-inf``)
instead of ``-100``. With a finite penalty, a violation a few steps away
outvalues a goal more than 200 actions away (``100 - 200 < -100``), which is
routine at the landmark level of an 80 km map, and the greedy policy would
break the formula. With ``-inf`` no policy takes a violating action while a
satisfying one exists, which is what the paper asks of the solution (the
action-minimising path that satisfies the DFA).

The MDP is deterministic and episodic, so value iteration runs undiscounted
from a pessimistic start (every value ``-inf`` until a terminal reward reaches
it) and stops at the first sweep that changes nothing; the greedy policy is
then the action-minimising one. Sweeps are vectorised over all edges.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from navchat.errors import TimeCapError

__all__ = ["ALMDP", "rewards", "rollout", "value_iteration"]

GOAL_REWARD = 100.0
STEP_REWARD = -1.0
VIOLATION_REWARD = -np.inf  # the paper's -100, made prohibitive (see above)


@dataclass(frozen=True, eq=False)
class ALMDP:
    """A deterministic AL-MDP over a directed CSR graph.

    Attributes
    ----------
    indptr, indices : ndarray
        Directed CSR adjacency of the (filtered) graph, over all locations of
        the level; locations outside the filter simply have no actions.
    reward : ndarray of float64
        Reward of each directed entry.
    terminal : ndarray of bool
        Entries that end the episode (goal reached or violation).
    n_active : int
        Number of states that take part (the filtered state space).
    """

    indptr: NDArray[np.int64]
    indices: NDArray[np.int64]
    reward: NDArray[np.float64]
    terminal: NDArray[np.bool_]
    n_active: int


def rewards(
    cls_dst: NDArray[np.int8], crossed_ok: NDArray[np.bool_]
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Rewards and terminal flags of entries.

    Parameters
    ----------
    cls_dst : ndarray of int8
        Class of ``L(s')`` per entry: 0 stay, 1 goal, 2 violation.
    crossed_ok : ndarray of bool
        Whether every state crossed on the way keeps the DFA in ``q_k``.
    """
    goal = crossed_ok & (cls_dst == 1)
    stay = crossed_ok & (cls_dst == 0)
    reward = np.where(goal, GOAL_REWARD, np.where(stay, STEP_REWARD, VIOLATION_REWARD))
    return reward.astype(np.float64), ~stay


def value_iteration(
    mdp: ALMDP, *, deadline: float | None = None, max_sweeps: int = 100_000
) -> tuple[NDArray[np.float64], int, int]:
    """Undiscounted value iteration until nothing changes.

    Returns
    -------
    values : ndarray of float64
        ``-inf`` where no terminal reward is reachable.
    sweeps : int
    backups : int
        Bellman backups: states updated per sweep, summed.

    Raises
    ------
    TimeCapError
        When ``deadline`` (a ``time.perf_counter`` value) passes.
    """
    n = mdp.indptr.shape[0] - 1
    values = np.full(n, -np.inf)
    has = np.flatnonzero(np.diff(mdp.indptr) > 0)
    starts = mdp.indptr[has]
    term_r = mdp.reward
    backups = 0
    for sweep in range(1, max_sweeps + 1):
        q = np.where(mdp.terminal, term_r, mdp.reward + values[mdp.indices])
        new = np.full(n, -np.inf)
        if has.size:
            new[has] = np.maximum.reduceat(q, starts)
        backups += mdp.n_active
        if np.array_equal(new, values):
            return values, sweep, backups
        values = new
        if deadline is not None and time.perf_counter() > deadline:
            msg = "value iteration gave up at its time cap"
            raise TimeCapError(msg)
    return values, max_sweeps, backups


def rollout(mdp: ALMDP, values: NDArray[np.float64], start: int) -> list[int] | None:
    """Follow the greedy policy from ``start`` to the goal; None when it fails.

    Ties go to the lowest entry (deterministic). The returned path starts
    with ``start`` and ends at the state the goal reward was collected at.
    """
    path = [start]
    s = start
    seen = {s}
    while True:
        lo, hi = int(mdp.indptr[s]), int(mdp.indptr[s + 1])
        if lo == hi or not np.isfinite(values[s]):
            return None
        q = np.where(
            mdp.terminal[lo:hi], mdp.reward[lo:hi], mdp.reward[lo:hi] + values[mdp.indices[lo:hi]]
        )
        k = lo + int(np.argmax(q))
        nxt = int(mdp.indices[k])
        path.append(nxt)
        if mdp.terminal[k]:
            return path if mdp.reward[k] == GOAL_REWARD else None
        if nxt in seen:
            return None
        seen.add(nxt)
        s = nxt
