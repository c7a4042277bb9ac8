"""Plain-English explanations of formulas, bindings and routes."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import shapely

from navchat.ltl.formula import (
    Always,
    And,
    Const,
    Eventually,
    Formula,
    Next,
    Not,
    Or,
    Prop,
    Until,
    to_str,
)
from navchat.maps.geo import contained_in
from navchat.maps.hmap import Feature, HierarchicalMap, Level, haversine_m
from navchat.planner.labels import Region, boxes_meeting_legs

__all__ = ["describe_bindings", "describe_formula", "describe_route", "describe_used"]

_NAMES_SHOWN = 4


def describe_formula(f: Formula) -> str:
    """Read a formula in English, following docs/contract.md, section 3.

    Examples
    --------
    >>> from navchat.ltl.formula import parse
    >>> describe_formula(parse("F(b & F(a)) & G(!c)"))
    'go through b, then reach a, and always avoid c'
    """
    return _say(f)


def _say(f: Formula) -> str:
    if isinstance(f, Prop):
        return f"be in {f.name}"
    if isinstance(f, Const):
        return "anything" if f.value else "nothing (impossible)"
    if isinstance(f, Not) and isinstance(f.arg, Prop):
        return f"be outside {f.arg.name}"
    if isinstance(f, Eventually):
        chain = _chain(f)
        if chain:
            return (
                ", then ".join([f"go through {p}" for p in chain[:-1]] + [f"reach {chain[-1]}"])
                if len(chain) > 1
                else f"reach {chain[0]}"
            )
        return f"eventually {_say(f.arg)}"
    if isinstance(f, Always):
        if isinstance(f.arg, Not) and isinstance(f.arg.arg, Prop):
            return f"always avoid {f.arg.arg.name}"
        return f"always {_say(f.arg)}"
    if isinstance(f, Until):
        if isinstance(f.left, Not) and isinstance(f.left.arg, Prop) and isinstance(f.right, Prop):
            return f"avoid {f.left.arg.name} until reaching {f.right.name}"
        return f"{_say(f.left)} until {_say(f.right)}"
    if isinstance(f, And):
        return ", and ".join(_say(a) for a in f.args)
    if isinstance(f, Or):
        return " or ".join(_say(a) for a in f.args)
    if isinstance(f, Next):
        return f"next {_say(f.arg)}"
    return f"satisfy {to_str(f)}"


def _chain(f: Formula) -> list[str] | None:
    """``F(b & F(a))`` → ``["b", "a"]``; None when not such a chain."""
    if not isinstance(f, Eventually):
        return None
    if isinstance(f.arg, Prop):
        return [f.arg.name]
    if isinstance(f.arg, And) and len(f.arg.args) == 2 and isinstance(f.arg.args[0], Prop):
        rest = _chain(f.arg.args[1])
        return [f.arg.args[0].name, *rest] if rest else None
    return None


def describe_bindings(bound: Mapping[str, Sequence[Feature]]) -> str:
    """``a = East Providence (city), b = Cumberland (city)``."""
    parts = []
    for prop, feats in bound.items():
        first = feats[0]
        rest = feats[1:]
        if not rest:
            more = ""
        elif all(ft.name == first.name for ft in rest):
            more = f" and {len(rest)} more of that name"
        else:
            names = list(dict.fromkeys(ft.name or "(unnamed)" for ft in rest))
            shown = ", ".join(names[:_NAMES_SHOWN])
            if len(names) > _NAMES_SHOWN:
                shown += f", ... {len(names) - _NAMES_SHOWN} more names"
            word = "candidate" if len(rest) == 1 else "candidates"
            more = f" and {len(rest)} more {word} ({shown})"
        approx = (
            ", its area approximated by the map (the record carries it)"
            if first.approximated_area is not None
            else ""
        )
        parts.append(f"{prop} = {first.name} ({first.level}, {first.ref}{approx}){more}")
    return "; ".join(parts)


def describe_route(
    hmap: HierarchicalMap,
    start: tuple[float, float],
    nodes: Sequence[int],
    bound: Mapping[str, Sequence[Feature]],
    step_m: float = 100.0,
) -> str:
    """The route through the hierarchy: the cities (else neighbourhoods) flown over, in order.

    The flight (straight segments start → waypoints) is sampled every
    ``step_m`` metres and each sample is placed in the smallest location of
    the level containing it, so towns crossed between two waypoints are named
    too; bound places are tagged with their propositions.
    """
    lm = hmap.landmarks
    lat = np.concatenate([[start[0]], lm.lat[np.asarray(nodes, dtype=np.int64)]])
    lon = np.concatenate([[start[1]], lm.lon[np.asarray(nodes, dtype=np.int64)]])
    pts_lat, pts_lon = [lat[:1]], [lon[:1]]
    for i in range(len(lat) - 1):
        d = float(haversine_m(lat[i], lon[i], lat[i + 1], lon[i + 1]))
        t = np.linspace(0, 1, max(2, int(d / step_m) + 1))[1:]
        pts_lat.append(lat[i] + t * (lat[i + 1] - lat[i]))
        pts_lon.append(lon[i] + t * (lon[i + 1] - lon[i]))
    plat, plon = np.concatenate(pts_lat), np.concatenate(pts_lon)
    tags: dict[tuple[str, int], list[str]] = {}
    for prop, feats in bound.items():
        for ft in feats:
            tags.setdefault((ft.level, ft.index), []).append(prop)
    for level in ("city", "neighbourhood"):
        lv = hmap.levels[level]
        if len(lv) == 0:
            continue
        where = contained_in(plon, plat, lv.geometry, lv.geometry_tree, _prepared_areas(lv))
        where = where[where >= 0]
        steps: list[str] = []
        # the places in the order flown over, each once a stay
        for last in where[np.r_[True, where[1:] != where[:-1]]].tolist() if where.size else []:
            props = tags.get((level, last), [])
            tag = f" ({level}; {', '.join(props)})" if props else f" ({level})"
            steps.append(lv.names[last] + tag)
        if not steps:
            continue
        if len(steps) > 12:
            steps = [*steps[:5], f"... {len(steps) - 10} more ...", *steps[-5:]]
        if len(steps) == 1:
            return f"From the start, within {steps[0]}"
        return "From the start, through " + ", ".join(steps[:-1]) + " to " + steps[-1]
    return f"From the start over {len(nodes)} landmarks"


def _prepared_areas(level: Level) -> np.ndarray:
    """The areas of the level's geometries, which are prepared once (kept on the level)."""

    def build() -> np.ndarray:
        shapely.prepare(level.geometry)  # every route's samples are tested against them
        return np.asarray(shapely.area(level.geometry), dtype=float)

    return level.derived.get("planner.prepared_areas", build)


def _near_route(
    regions: Sequence[Region], lat: np.ndarray, lon: np.ndarray
) -> np.ndarray:
    """Indices of the regions whose bounds meet the box of some leg of the flight (or the start).

    Only those can hold the start or meet a leg.
    """
    box = np.asarray([r.bounds() for r in regions], float).reshape(-1, 4)
    a, b = (slice(None, -1), slice(1, None)) if len(lat) > 1 else (slice(None), slice(None))
    return np.flatnonzero(boxes_meeting_legs(box, lat[a], lon[a], lat[b], lon[b]).any(axis=1))


def describe_used(
    bound: Mapping[str, Sequence[Feature]],
    regions: Sequence[Sequence[Region]],
    props: Sequence[str],
    points: tuple[np.ndarray, np.ndarray],
) -> str:
    """Which feature of each multi-feature proposition the flight meets first.

    ``regions[i]`` are the regions of ``bound[props[i]]`` in the same order;
    ``points`` is ``(lat, lon)`` of the start and the waypoints. The flight's
    straight segments are intersected exactly with each region, so the
    feature named is the one whose region the route enters first.

    Returns
    -------
    str
        ``", passing through F. Gilbert Hills State Forest for b"``, or ``""``
        when no proposition has more than one feature or none is met.
    """
    lat, lon = np.asarray(points[0], float), np.asarray(points[1], float)
    parts = []
    for i, p in enumerate(props):
        feats = bound.get(p, ())
        if len(feats) < 2 or i >= len(regions):
            continue
        first: tuple[int, float, int] | None = None
        for k in _near_route(regions[i], lat, lon):
            reg = regions[i][k]
            hit: tuple[int, float, int] | None = None
            if bool(reg.contains(lat[:1], lon[:1])[0]):
                hit = (-1, 0.0, k)
            elif len(lat) > 1:
                ivs = reg.intervals(lon[:-1], lat[:-1], lon[1:], lat[1:])
                for s, iv in enumerate(ivs):
                    if iv:
                        hit = (s, iv[0][0], k)
                        break
            if hit is not None and (first is None or hit < first):
                first = hit
        if first is not None:
            ft = feats[first[2]]
            verb = "through" if regions[i][first[2]].polygon is not None else "by"
            parts.append(f"{verb} {ft.name or ft.ref} ({ft.ref}) for {p}")
    return f", passing {'; '.join(parts)}" if parts else ""
