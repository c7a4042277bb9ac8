"""Planning LTLf tasks over hierarchical maps: DFA, product search, AP-MDP, checking.

* :func:`plan_ltl` -- a formula with bound places to a checked :class:`Plan`
  (``exact`` product A*, or the paper's ``na-ns``, ``na-s``, ``a-s``, ``a-ns``);
* :func:`to_dfa`, :func:`equivalent` -- LTLf automata (ltlf2dfa + MONA);
* :func:`check_route` -- the independent plan checker of DESIGN.md section 4.

Names are imported lazily so that importing one submodule stays light.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__all__ = ["PLANNERS", "Plan", "Waypoint", "check_route", "equivalent", "plan_ltl", "to_dfa"]

_WHERE = {
    "PLANNERS": "navchat.planner.core",
    "plan_ltl": "navchat.planner.core",
    "Plan": "navchat.planner.record",
    "Waypoint": "navchat.planner.record",
    "check_route": "navchat.planner.check",
    "equivalent": "navchat.planner.dfa",
    "to_dfa": "navchat.planner.dfa",
}

if TYPE_CHECKING:
    from navchat.planner.check import check_route
    from navchat.planner.core import PLANNERS, plan_ltl
    from navchat.planner.dfa import equivalent, to_dfa
    from navchat.planner.record import Plan, Waypoint


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        import importlib

        return getattr(importlib.import_module(_WHERE[name]), name)
    msg = f"module 'navchat.planner' has no attribute {name!r}"
    raise AttributeError(msg)
