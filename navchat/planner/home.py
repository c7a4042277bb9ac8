"""The start point as a place, and staying inside a place from the start.

"Go to Warren and come back" ends with a visit of the start point: its
proposition is bound to the landmark nearest the start (the route's graph is
made of landmarks), and once the planner reaches it the flight closes with a
last straight leg onto the start point itself, checked with the whole route
again (:func:`close_the_loop`). "Stay inside Cranston" (``G(x)``) can only
hold when the flight begins inside Cranston: :func:`outside_at_start` says
which held places the start is outside of, so the user hears that instead of
"no route".
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace

import shapely

from navchat.errors import UnreachableError
from navchat.ltl.formula import Formula
from navchat.ltl.occurrences import occurrences
from navchat.maps.hmap import Feature, HierarchicalMap, haversine_m
from navchat.planner.bind import resolve_bindings
from navchat.planner.check import Area, check_route
from navchat.planner.core import areas_of, parse_start
from navchat.planner.record import Plan, Waypoint

__all__ = ["close_the_loop", "outside_at_start", "raise_outside", "start_feature"]


def start_feature(
    hmap: HierarchicalMap, start: str | tuple[float, float] | None
) -> tuple[Feature, float]:
    """The landmark nearest the start point and its distance from it in metres.

    Raises
    ------
    BadInputError, UnknownPlaceError
        When the start cannot be read (see :func:`navchat.planner.core.parse_start`).
    """
    lat, lon = parse_start(hmap, start)
    idx, dist = hmap.landmarks.nearest(lat, lon, k=1)
    return hmap.landmarks.feature(int(idx[0])), float(dist[0])


def outside_at_start(
    hmap: HierarchicalMap,
    formula: Formula,
    bindings: Mapping[str, str | Feature | Sequence[Feature]],
    start: str | tuple[float, float] | None,
) -> list[str]:
    """The propositions the formula holds throughout (``G(x)``) whose places exclude the start.

    Raises
    ------
    BadInputError, UnknownPlaceError
        When the start or a binding cannot be read.
    """
    lat, lon = parse_start(hmap, start)
    point = shapely.Point(lon, lat)
    held = [p for p, (_, _, always, _) in occurrences(formula).items() if always]
    bound = resolve_bindings(hmap, {p: bindings[p] for p in held if p in bindings})
    out = []
    for p, feats in bound.items():
        inside = False
        for ft in feats:
            geom = hmap.levels[ft.level].geometry_at(ft.index)
            if geom is not None and shapely.get_dimensions(geom) == 2:
                inside = inside or bool(shapely.covers(geom, point))
        if not inside:
            out.append(p)
    return out


def close_the_loop(
    hmap: HierarchicalMap,
    plan: Plan,
    formula: Formula,
    bindings: Mapping[str, Feature | Sequence[Feature]],
) -> Plan:
    """``plan`` with a last leg onto its start point, if that leg keeps the route valid.

    The whole route is checked again with the leg; when the leg would break
    the formula (it crosses a place to avoid), the plan is returned as it was,
    ending at the landmark nearest the start.
    """
    lat, lon = plan.start
    last = (plan.waypoints[-1].lat, plan.waypoints[-1].lon) if plan.waypoints else plan.start
    gap = haversine_m(last[0], last[1], lat, lon)
    if gap < 1.0:
        return plan
    bound = resolve_bindings(hmap, bindings)
    areas: dict[str, list[Area]] = areas_of(bound, hmap)
    pts = [(w.lat, w.lon) for w in plan.waypoints] + [(lat, lon)]
    verdict = check_route(formula, areas, plan.start, pts, accept_m=plan.accept_radius_m)
    if not verdict.ok:
        return plan  # the nearest landmark is as close as the route can safely come
    home = Waypoint(lat, lon, "the start point", "", 0, "start", plan.waypoints[-1].labels)
    note = f" The flight ends on the start point ({gap:.0f} m past the last landmark)."
    return replace(
        plan,
        waypoints=(*plan.waypoints, home),
        length_m=verdict.length_m,
        trace=tuple(tuple(sorted(s)) for s in verdict.trace),
        explanation=plan.explanation + note,
    )


def raise_outside(names: Sequence[str]) -> None:
    """Raise the error for a start outside the places to stay inside.

    Raises
    ------
    UnreachableError
        Always.
    """
    where = ", ".join(names)
    msg = (
        f"the start is outside {where}, and the command says to stay inside it: no route "
        "can do that; start inside it or drop the 'stay inside'"
    )
    raise UnreachableError(msg)
