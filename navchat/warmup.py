"""Warming a :class:`~navchat.api.Navigator` up: what its first plan pays once, paid at open.

The first plan of a process loads the translation model, the grounding
encoder and the map's grounding index, loads the planner's compiled kernels
(:mod:`navchat.planner.kernels`; numba's JIT where they are stale), reads the automata from their
disk cache and builds the map's planning graph. ``Navigator.open`` (unless
``warm=False``) does all of that here, by real work on the real objects: it
translates, grounds and plans a command of its own about places of the map
itself (chosen near the map's centre, not the ones a user will ask about), so
that a robot front-end that opens once answers its first command at once. It
also makes the index of the landmark edges' boxes, which a one-shot command
does without (:mod:`navchat.maps.edgeboxes`).

Nothing here is an answer kept for later: the warm-up's own places and
expressions differ from any command's, and every later plan is computed in
full. A step that fails on some map (no city near the centre, a command the
model reads otherwise) is skipped; the others still warm what they touch.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from typing import Any, Protocol

import numpy as np
import shapely

from navchat.errors import NavChatError
from navchat.maps.edgeboxes import box_index
from navchat.maps.hmap import Feature, HierarchicalMap, Level, haversine_m

__all__ = ["warm_places", "warm_up"]


class Navigator(Protocol):
    """What the warm-up uses of :class:`navchat.api.Navigator` (which imports this module)."""

    @property
    def map(self) -> HierarchicalMap: ...

    def plan(self, utterance: str) -> Any: ...

    def ground(self, expression: str) -> Any: ...

    def plan_ltl(self, formula: str, bindings: Mapping[str, Sequence[Feature]]) -> Any: ...


#: A category expression, so that grounding's kind vectors are read too.
_CATEGORY = "a park"
#: The formula the planner is warmed with: a via, a goal and a place to avoid.
_FORMULA = "F(b & F(a)) & G(!c)"


def _named_nearest(level: Level, lat: float, lon: float, k: int, min_m: float = 0.0) -> list[int]:
    """The ``k`` named locations of ``level`` nearest ``(lat, lon)`` but ``min_m`` or more
    from it and not around it (a route to them is a real one), nearest first."""
    if len(level) == 0:
        return []
    d = haversine_m(lat, lon, np.asarray(level.lat), np.asarray(level.lon))
    out: list[int] = []
    for i in np.argsort(d, kind="stable").tolist():
        if d[i] < min_m or not (level.names[i] and level.names[i].isascii()):
            continue
        if not shapely.intersects_xy(level.geometry_at(i), lon, lat):
            out.append(int(i))
            if len(out) == k:
                break
    return out


def warm_places(hmap: HierarchicalMap) -> list[dict[str, list[Feature]]]:
    """Places of the map to warm the planner with: ``a`` a goal, ``b`` a via, ``c`` to avoid.

    From the map's centre (the default start) the goal is the second named
    town (or neighbourhood) nearest it that does not hold it, and the via any
    of the three nearest named landmark areas a kilometre or more away. The
    place to avoid is the first such town, else the third or the fourth (one
    that touches the goal leaves no route clear of it): one binding each, in
    that order, none when the map has too few places.
    """
    lat, lon = hmap.center
    towns: list[Feature] = []
    for name in ("city", "neighbourhood"):
        lv = hmap.levels[name]
        towns += [lv.feature(i) for i in _named_nearest(lv, lat, lon, 4 - len(towns))]
    marks = hmap.landmarks
    areas = [marks.feature(i) for i in _named_nearest(marks, lat, lon, 3, min_m=1000.0)]
    if len(towns) < 2 or len(areas) < 3:
        return []
    return [{"a": [towns[1]], "b": areas, "c": [c]} for c in (towns[0], *towns[2:])]


def _step(times: dict[str, float], name: str, work: Any, *args: Any) -> Any:
    """Run ``work(*args)``, timing it; a step this map cannot do is skipped (None)."""
    t0 = time.perf_counter()
    try:
        return work(*args)
    except NavChatError:
        return None
    finally:
        times[name] = round(times.get(name, 0.0) + time.perf_counter() - t0, 4)


def warm_up(nav: Navigator) -> dict[str, float]:
    """Translate, ground and plan once on ``nav``'s map; return the seconds of each step.

    Plans a command about the map's own places (loading and running the
    translation model, the grounding encoder and the map's grounding index),
    grounds a category, and plans a via, a goal and a place to avoid (the
    automaton, the labels, the exact planner's kernels, the checker, the
    flight path).
    """
    times: dict[str, float] = {}
    _step(times, "indexes", box_index, nav.map.landmarks)  # kept for a long-lived navigator
    choices = warm_places(nav.map)
    if choices:
        a, b = (choices[0][p][0].name for p in "ab")
        utterance = f"go to {a} and go through {b} on the way"
    else:
        utterance = "go to the park"
    # The whole pipeline once, as a command goes through it (a model that reads the command
    # otherwise, or a place it cannot find, still leaves the model and the encoder loaded).
    _step(times, "plan", nav.plan, utterance)
    _step(times, "ground", nav.ground, _CATEGORY)
    for places in choices:  # and the planner with an area to avoid, whatever the model read
        if _step(times, "plan_ltl", nav.plan_ltl, _FORMULA, places) is not None:
            break
    return times
