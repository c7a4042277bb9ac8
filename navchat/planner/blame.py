"""A clearer error when a task has a route only with a smaller clearance.

A goal (or the start) within the clearance of a place the task forbids
leaves no route: the planner says so, and how near a route comes without a
clearance, and the largest clearance that does plan, found by trying.
"""

from __future__ import annotations

from collections.abc import Callable

from navchat.errors import NavChatError, UnreachableError
from navchat.planner.record import Plan

__all__ = ["blame_clearance", "largest_clearance"]


def blame_clearance(
    err: UnreachableError, clearance_m: float, plan_with: Callable[[float], Plan]
) -> None:
    """Raise a clearer error when the task has a route only without the clearance.

    Parameters
    ----------
    err : UnreachableError
        The planner's error at ``clearance_m``.
    clearance_m : float
        The clearance asked for.
    plan_with : callable
        Plans the same task with another clearance (raising as the planner does).

    Raises
    ------
    UnreachableError
        Naming the clearance, the closest approach without one and a
        clearance that plans, when a route without clearance exists; nothing
        is raised otherwise.
    """
    try:
        plain = plan_with(0.0)
    except NavChatError:
        return
    near = plain.min_clearance_m or 0.0
    most = largest_clearance(clearance_m, plan_with)
    hint = (
        f"a clearance of {most:g} m plans (--clearance-m {most:g})"
        if most >= 1
        else "the task needs the route to touch a place it must avoid; change the task"
    )
    msg = (
        f"no route keeps {clearance_m:g} m from the places {plain.lifted!r} forbids: a goal "
        f"or the start lies within {clearance_m:g} m of one of them (without a clearance "
        f"the route comes within {near:.1f} m); {hint}"
    )
    raise UnreachableError(msg) from err


def largest_clearance(clearance_m: float, plan_with: Callable[[float], Plan]) -> float:
    """About the largest clearance in whole metres below ``clearance_m`` that plans (0: none).

    Bisection, to within 5 % (at least a metre), between no clearance (which
    plans) and ``clearance_m`` (which does not). The closest approach of the
    route planned without a clearance is no answer: a route planned with one
    bends further out.
    """
    lo, hi = 0.0, float(clearance_m)
    while hi - lo > max(1.0, 0.05 * hi):
        mid = float(int((lo + hi) / 2))
        if mid <= lo:
            break
        try:
            plan_with(mid)
        except NavChatError:
            hi = mid
        else:
            lo = mid
    return lo
