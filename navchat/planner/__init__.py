"""Planning LTLf tasks over hierarchical maps: DFA, product search, AP-MDP, checking.

* :func:`plan_ltl` -- a formula with bound places to a checked :class:`Plan`
  (``exact`` product A*, or the paper's ``na-ns``, ``na-s``, ``a-s``, ``a-ns``);
* :class:`PlanOptions` -- start, planner, accept radius, thinning, time cap;
* :func:`check_route` -- the independent plan checker (docs/contract.md).

Automata (:func:`navchat.ltl.to_dfa`) are the LTL kernel's.

Names are imported lazily so that importing one submodule stays light.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__all__ = ["PLANNERS", "Plan", "PlanOptions", "Waypoint", "check_route", "plan_ltl"]

_WHERE = {
    "PLANNERS": "navchat.planner.options",
    "PlanOptions": "navchat.planner.options",
    "plan_ltl": "navchat.planner.core",
    "Plan": "navchat.planner.record",
    "Waypoint": "navchat.planner.record",
    "check_route": "navchat.planner.check",
}

if TYPE_CHECKING:
    from navchat.planner.check import check_route
    from navchat.planner.core import plan_ltl
    from navchat.planner.options import PLANNERS, PlanOptions
    from navchat.planner.record import Plan, Waypoint


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        import importlib

        return getattr(importlib.import_module(_WHERE[name]), name)
    msg = f"module 'navchat.planner' has no attribute {name!r}"
    raise AttributeError(msg)
