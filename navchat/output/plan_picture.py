"""What a plan picture needs beyond the route: roles, names, water, scale and north.

The drawing itself is :mod:`navchat.output.render`; this module decides what
each proposition means to an operator (a goal, green, or an area to avoid,
red and hatched), how the legend names it (the chosen features first, the
user's words in quotes), which map features are water, and the frame that
keeps the goal's whole area in view.

Examples
--------
>>> roles_of("F(a) & G(!b)"), roles_of("(!c U b) & F(b & F(a))")
({'a': 'goal', 'b': 'avoid'}, {'a': 'goal', 'b': 'goal', 'c': 'avoid'})
>>> nice_length_m(2600.0), nice_length_m(180.0)
(2000.0, 100.0)
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import shapely

from navchat.ltl.formula import parse, propositions
from navchat.ltl.rewrite import avoided_on_the_way
from navchat.maps.hmap import HierarchicalMap
from navchat.maps.water import is_water
from navchat.output.records import route_points
from navchat.planner.areas import feature_geometry, whole_task_letters
from navchat.planner.clearance import grown as grown_by_planner

__all__ = [
    "close_up_half_m",
    "closest_approach",
    "goal_geometries",
    "grown",
    "inset_slot",
    "legend_label",
    "metres_to_degrees",
    "nice_length_m",
    "roles_of",
    "touches_route",
    "view_box",
    "water_geometries",
]

_M_PER_DEG = 111_194.93


def roles_of(lifted: str) -> dict[str, str]:
    """``{letter: "goal" | "avoid"}``: avoided for the whole task or on the way, else a goal."""
    f = parse(lifted)
    avoid = set(whole_task_letters(f)[0]) | set(avoided_on_the_way(f))
    return {p: ("avoid" if p in avoid else "goal") for p in sorted(propositions(f))}


def legend_label(
    letter: str, role: str, prop: Mapping[str, Any], used: tuple[str, ...] = ()
) -> str:
    """``a  goal: Lincoln (city) — "Lincoln"``: the chosen features, then the user's words.

    ``used`` names the features the route reaches; they are named first.

    >>> prop = {"expression": "the state forest", "level": "landmark", "features": [
    ...     {"name": "Douglas"}, {"name": "Nipmuck"}, {"name": "Foxborough"}]}
    >>> legend_label("b", "goal", prop, used=("Foxborough",))
    'b  goal: Foxborough, Douglas +1 more (landmark) — "the state forest"'

    Namesakes say their state: ``c  avoid: Warren, RI; Warren, MA (city) — "Warren"``.
    """
    feats = [f for f in prop.get("features", []) if isinstance(f, Mapping)]
    bare = [str(f.get("name") or "?") for f in feats]
    # One name for two towns ("Warren" in RI and MA) reads as a slip unless the state is said.
    states: dict[str, set[str]] = {}
    for n, f in zip(bare, feats, strict=True):
        states.setdefault(n, set()).add(str(f.get("state") or ""))
    names = [f"{n}, {f['state']}" if len(states[n]) > 1 and f.get("state") else n
             for n, f in zip(bare, feats, strict=True)]  # fmt: skip
    reached = [n for n, b in zip(names, bare, strict=True) if b in used]
    names = reached + [n for n in names if n not in reached]
    sep = "; " if any(", " in n for n in names) else ", "
    shown = sep.join(names[:2]) + (f" +{len(names) - 2} more" if len(names) > 2 else "")
    level = prop.get("level") or (feats[0].get("level") if feats else "")
    words = str(prop.get("expression") or "").strip()
    said = f' — "{words}"' if words else ""
    verb = "goal" if role == "goal" else "avoid"
    return f"{letter}  {verb}: {shown or words} ({level}){said}"


def nice_length_m(span_m: float) -> float:
    """A round scale-bar length (1, 2 or 5 × 10^k metres) at most ``span_m``."""
    k = 10.0 ** np.floor(np.log10(max(span_m, 1.0)))
    for step in (5.0, 2.0, 1.0):
        if step * k <= span_m:
            return float(step * k)
    return float(k)


def view_box(
    points: list[tuple[float, float, str]], goal_geoms: list[Any]
) -> tuple[float, float, float, float]:
    """``(minlon, minlat, maxlon, maxlat)`` around the route and every goal area, padded."""
    lons = [p[1] for p in points]
    lats = [p[0] for p in points]
    for g in goal_geoms:
        b = g.bounds
        lons += [b[0], b[2]]
        lats += [b[1], b[3]]
    pad_lat = max(0.01, 0.08 * (max(lats) - min(lats)))
    pad_lon = max(0.01, 0.08 * (max(lons) - min(lons)))
    x0, y0, x1, y1 = (
        min(lons) - pad_lon,
        min(lats) - pad_lat,
        max(lons) + pad_lon,
        max(lats) + pad_lat,
    )
    # No sliver: widen (or heighten) to at least 3 : 4 on the ground, about the middle.
    k = float(np.cos(np.radians((y0 + y1) / 2)))
    w, h = (x1 - x0) * k, y1 - y0
    if w < 0.75 * h:
        grow = (0.75 * h - w) / k / 2
        x0, x1 = x0 - grow, x1 + grow
    elif h < 0.75 * w:
        grow = (0.75 * w - h) / 2
        y0, y1 = y0 - grow, y1 + grow
    return x0, y0, x1, y1


def water_geometries(hmap: HierarchicalMap, view: Any) -> list[Any]:
    """The map's own water areas (lakes, bays, the sea) that show in ``view``.

    A map built before water was kept (bundle format 1) falls back to its
    landmarks tagged as water (named lakes and ponds).
    """
    if hmap.water:
        geoms = np.asarray(hmap.water, dtype=object)
        return list(geoms[shapely.intersects(geoms, view)])
    out: list[Any] = []
    for level in hmap.levels.values():
        if not len(level):
            continue
        for i in np.sort(level.geometry_tree.query(view, predicate="intersects")):
            geom = level.geometry_at(int(i))
            if shapely.get_dimensions(geom) == 2 and is_water(level.tags[int(i)]):
                out.append(geom)
    return out


def metres_to_degrees(lat: float) -> tuple[float, float]:
    """Degrees of longitude and latitude per metre at ``lat``."""
    return 1.0 / (_M_PER_DEG * max(np.cos(np.radians(lat)), 1e-6)), 1.0 / _M_PER_DEG


def grown(geom: Any, metres: float) -> Any:
    """``geom`` (lon/lat) grown by ``metres``: the band the planner keeps out of, as it grows it."""
    return grown_by_planner(geom, float(geom.centroid.y), metres)


def goal_geometries(record: Mapping[str, Any], hmap: HierarchicalMap) -> list[Any]:
    """The areas of the goal features to keep in frame.

    An ambiguous goal ("the state forest", five forests) frames only the
    features the route actually reaches, so the picture does not zoom out to
    every candidate. An avoided area the route passes near is framed too
    when it is not much larger than the route's own extent (a town, not a state).
    """
    roles = roles_of(str(record.get("lifted") or "true"))
    pts = route_points(record)
    lats, lons = [p[0] for p in pts], [p[1] for p in pts]
    k = float(np.cos(np.radians(float(np.mean(lats)))))  # ground distances, in degrees of latitude
    span = max(max(lats) - min(lats), (max(lons) - min(lons)) * k, 0.01)
    line = shapely.LineString([(lon, lat) for lat, lon, _ in pts]) if len(pts) > 1 else None
    line = line if line is not None else shapely.Point(lons[0], lats[0])

    def small(geom: Any) -> bool:
        b = geom.bounds
        return max((b[2] - b[0]) * k, b[3] - b[1]) <= 1.5 * span

    out = []
    for letter, prop in dict(record.get("propositions", {})).items():
        feats = [f for f in prop.get("features", []) if isinstance(f, Mapping)]
        for feat in feats:
            geom = feature_geometry(hmap, feat)
            if geom is None:
                continue
            if roles.get(letter) == "goal":
                if len(feats) == 1 or touches_route(geom, record):
                    out.append(geom)
            elif small(geom) and geom.distance(line) <= span / 5:
                out.append(geom)
    return out


def touches_route(geom: Any, record: Mapping[str, Any]) -> bool:
    pts = route_points(record)
    line = shapely.LineString([(lon, lat) for lat, lon, _ in pts]) if len(pts) > 1 else None
    return line is not None and bool(geom.buffer(0.002).intersects(line))


def close_up_half_m(clearance_m: float, metres: float, view_m: float) -> float | None:
    """Half the width of the close-up of a closest approach, or None for no close-up.

    The window is about ten clearances across and holds the approach
    (``metres`` from the area); it is a close-up only when it is at most a
    third of the map's smaller side (``view_m``): a wider one would show less
    than the map beside it.

    >>> close_up_half_m(25.0, 144.0, 8000.0), close_up_half_m(25.0, 948.0, 8000.0)
    (576.0, None)
    """
    half_m = max(5 * clearance_m, 4 * metres, 100.0)
    return half_m if 2 * half_m <= view_m / 3 else None


def closest_approach(
    record: Mapping[str, Any], hmap: HierarchicalMap
) -> tuple[str, Any, tuple[float, float], tuple[float, float], float] | None:
    """Where the route passes nearest an area it avoids (and never enters).

    Returns the area's letter, its geometry, the two nearest points (lon/lat,
    on the route and on the area) and the distance in metres, or None when no
    avoided area is near or the route enters it (an avoid-until constraint
    that ends). Distances are taken in the local metric plane of the route,
    to a point feature's accept disc (``accept_radius_m``), as the checker does.
    """
    pts = route_points(record)
    if len(pts) < 2:
        return None
    lat0 = float(np.mean([p[0] for p in pts]))
    dx, dy = metres_to_degrees(lat0)
    to_m = np.array([1 / dx, 1 / dy])
    line = shapely.LineString([(lon / dx, lat / dy) for lat, lon, _ in pts])
    roles = roles_of(str(record.get("lifted") or "true"))
    accept = float(record.get("accept_radius_m") or 50.0)
    best: tuple[str, Any, tuple[float, float], tuple[float, float], float] | None = None
    for letter, prop in sorted(dict(record.get("propositions", {})).items()):
        if roles.get(letter) != "avoid":
            continue
        for feat in prop.get("features", []):
            geom = feature_geometry(hmap, feat) if isinstance(feat, Mapping) else None
            if geom is None:
                continue
            local = shapely.transform(geom, lambda c: c * to_m)
            if isinstance(local, shapely.Point):  # a place without an area is its accept disc,
                local = local.buffer(accept, 32)  # as the checker measures it
            d = float(shapely.distance(line, local))
            if d <= 0 or (best is not None and d >= best[4]):
                continue
            a, b = shapely.get_coordinates(shapely.shortest_line(line, local))
            best = (letter, geom, (a[0] * dx, a[1] * dy), (b[0] * dx, b[1] * dy), d)
    return best


#: Where a close-up may stand, in axes fractions: the upper corners (below the north
#: arrow), then the lower ones (above the scale bar); and its width and height.
INSET_SLOTS = ((0.02, 0.5), (0.6, 0.5), (0.02, 0.12), (0.6, 0.12))
INSET_SIZE = (0.38, 0.36)


def inset_slot(
    box: tuple[float, float, float, float],
    route: list[tuple[float, float, str]],
    approach: tuple[float, float],
) -> tuple[float, float, float, float]:
    """The close-up's place (x, y, width, height in axes fractions) that hides least.

    A close-up drawn over the route hides its waypoints and legs, the very
    thing it explains: the slot covering the fewest waypoints, then the least
    of the route, is taken, never one over the approach itself; on a tie the
    side away from the approach, upper first.

    >>> route = [(41.05, -71.95, "start"), (41.75, -71.2, "1")]  # ends up right
    >>> inset_slot((-72.0, 41.0, -71.0, 42.0), route, (-71.6, 41.3))
    (0.6, 0.12, 0.38, 0.36)
    """
    x0, y0, x1, y1 = box
    w, h = INSET_SIZE
    line = shapely.LineString([(lon, lat) for lat, lon, _ in route]) if len(route) > 1 else None
    marks = shapely.MultiPoint([(lon, lat) for lat, lon, _ in route])
    away = 0.02 if abs(approach[0] - x0) > abs(approach[0] - x1) else 0.6
    best: tuple[tuple[int, float, int], tuple[float, float, float, float]] | None = None
    for k, (sx, sy) in enumerate(sorted(INSET_SLOTS, key=lambda s: (s[0] != away, -s[1]))):
        cell = shapely.box(x0 + sx * (x1 - x0), y0 + sy * (y1 - y0),
                           x0 + (sx + w) * (x1 - x0), y0 + (sy + h) * (y1 - y0))  # fmt: skip
        if cell.intersects(shapely.Point(approach)):
            continue
        hidden = float(line.intersection(cell).length) if line is not None else 0.0
        cost = (len(shapely.get_coordinates(marks.intersection(cell))), hidden, k)
        if best is None or cost < best[0]:
            best = (cost, (sx, sy, w, h))
    return best[1] if best is not None else (away, 0.5, w, h)
