"""Geofences from a plan record's whole-task areas, within an autopilot's vertex budget.

An avoided area becomes an exclusion fence, a stay-within area an inclusion
fence (a feature without an area: a circle of the accept radius). Autopilots
store few fence vertices (PX4 keeps 64 fence items in its dataman; ArduPilot's
fence storage is small on many boards), so polygons are simplified, and the
simplification is made safe in both directions:

- an exclusion polygon is grown by the tolerance before it is simplified, so
  the fence still covers the whole area;
- an inclusion polygon is shrunk first, so the fence lies inside the area;
- and neither may cut the planned route: a fence that the route (start to
  last waypoint) would breach is an error, never a file.

Work is done in metres on a local equirectangular projection of each area,
an affine map of lon/lat, so the route's straight lon/lat segments stay
straight.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
import shapely.affinity
import shapely.geometry

from navchat.errors import BadInputError

__all__ = ["FENCE_VERTEX_LIMITS", "Fence", "plan_fences"]

# Fence items (polygon vertices + circles) each firmware is given at most.
# PX4's dataman stores 64 fence items; ArduPilot's limit depends on the
# board's fence storage, 70 is a budget common boards hold.
FENCE_VERTEX_LIMITS = {"px4": 64, "ardupilot": 70, "generic": 64}
# Simplification tolerances tried, 1 m to 800 m in steps of a fifth.
_TOLERANCES_M = tuple(float(t) for t in np.geomspace(1.0, 800.0, 38).round(1))
_M_PER_DEG = 111_194.93  # on the sphere of radius 6,371,008.8 m


@dataclass(frozen=True)
class Fence:
    """One geofence shape, in the autopilot's terms.

    Attributes
    ----------
    inclusion : bool
        True: stay inside; False: stay outside.
    name : str
        The map feature it comes from.
    polygon : tuple of (lat, lon)
        The vertices (not closed), empty for a circle.
    center : (lat, lon) or None
        A circle's centre.
    radius_m : float
    """

    inclusion: bool
    name: str
    polygon: tuple[tuple[float, float], ...] = ()
    center: tuple[float, float] | None = None
    radius_m: float = 0.0

    @property
    def items(self) -> int:
        """How many fence items it takes (one per vertex, one for a circle)."""
        return len(self.polygon) if self.polygon else 1


def _projection(geom: Any) -> tuple[float, float]:
    c = geom.centroid
    return float(c.x), float(c.y)


def _to_m(geom: Any, lon0: float, lat0: float) -> Any:
    kx = _M_PER_DEG * np.cos(np.radians(lat0))
    return shapely.affinity.affine_transform(
        geom, [kx, 0, 0, _M_PER_DEG, -kx * lon0, -_M_PER_DEG * lat0]
    )


def _to_deg(geom: Any, lon0: float, lat0: float) -> Any:
    kx = _M_PER_DEG * np.cos(np.radians(lat0))
    return shapely.affinity.affine_transform(geom, [1 / kx, 0, 0, 1 / _M_PER_DEG, lon0, lat0])


def _candidate(part: Any, tol: float, inclusion: bool) -> Any | None:
    """``part`` (metres) simplified by ``tol``, grown (exclusion) or shrunk (inclusion) first."""
    moved = part.buffer(-tol if inclusion else tol, join_style="mitre", mitre_limit=2.0)
    simple = shapely.simplify(moved, tol, preserve_topology=True)
    if simple.is_empty or simple.geom_type != "Polygon":
        return None
    simple = shapely.Polygon(simple.exterior)
    ok = part.covers(simple) if inclusion else simple.covers(part)
    return simple if ok else None


def _ladder(part: Any, inclusion: bool, route: Any) -> list[Any]:
    """Safe fences of ``part`` (metres), finest first, each with fewer vertices than the last."""
    out: list[Any] = []
    for tol in _TOLERANCES_M:
        simple = _candidate(part, tol, inclusion)
        if simple is None:
            continue
        if not simple.covers(route) if inclusion else simple.intersects(route):
            continue  # this one would be breached; a coarser one may still fit
        if not out or len(simple.exterior.coords) < len(out[-1].exterior.coords):
            out.append(simple)
    return out


def _allocate(
    ladders: list[list[Any]], budget: int, names: list[str], circles: int = 0
) -> list[Any]:
    """One rung per ladder, the finest that fit ``budget`` vertices in all.

    Greedy: each step coarsens the shape whose next rung adds the least area
    per vertex saved, so a town far from the route gives up detail cheaply
    and no fence grows much more than it must. ``circles`` fence items are
    taken already (places without an area): the message counts them too.
    """
    for ladder, name in zip(ladders, names, strict=True):
        if not ladder:
            msg = (
                f"the geofence of {name} cannot be drawn without the planned route breaching "
                "it; export with --no-fence"
            )
            raise BadInputError(msg)
    rung = [0] * len(ladders)

    def size(i: int, r: int) -> int:
        return len(ladders[i][r].exterior.coords) - 1

    def cost(i: int) -> float:
        now, nxt = ladders[i][rung[i]], ladders[i][rung[i] + 1]
        saved = size(i, rung[i]) - size(i, rung[i] + 1)
        return float(nxt.area - now.area) / max(saved, 1)

    while sum(size(i, rung[i]) for i in range(len(ladders))) > budget:
        movable = [i for i in range(len(ladders)) if rung[i] + 1 < len(ladders[i])]
        if not movable:
            least = sum(size(i, len(ladders[i]) - 1) for i in range(len(ladders))) + circles
            also = f" and {circles} circles" if circles else ""
            msg = (
                f"the geofence of {_named(names)}{also} needs {least} items, more than "
                f"{budget + circles}, "
                "to cover it without the planned route breaching it; raise "
                f"--fence-vertices to {least} if the firmware takes that many, or export with "
                "--no-fence"
            )
            raise BadInputError(msg)
        rung[min(movable, key=cost)] += 1
    return [ladders[i][rung[i]] for i in range(len(ladders))]


def _parts(area: Mapping[str, Any]) -> list[Any]:
    geom = shapely.geometry.shape(area["geometry"])
    return [
        shapely.Polygon(p.exterior) for p in shapely.get_parts(geom) if p.geom_type == "Polygon"
    ]


def _route_line(route: Sequence[tuple[float, float]]) -> Any:
    xy = [(lon, lat) for lat, lon in route]
    return shapely.LineString(xy) if len(xy) > 1 else shapely.Point(xy[0])


def plan_fences(
    areas: Sequence[Mapping[str, Any]],
    route: Sequence[tuple[float, float]],
    max_items: int,
) -> list[Fence]:
    """Fences of a record's ``areas`` that the ``route`` ((lat, lon) points) does not breach.

    Parameters
    ----------
    areas : sequence of mapping
        The record's ``areas`` (:mod:`navchat.planner.areas`).
    route : sequence of (lat, lon)
        The start and every waypoint, in flying order.
    max_items : int
        Fence items (vertices and circles) allowed in all.

    Raises
    ------
    BadInputError
        When the areas need more items than allowed, or a fence would be
        breached by the route.
    """
    shapes: list[tuple[bool, str, Any]] = []
    for area in areas:
        inclusion = area.get("role") == "stay_within"
        name = str(area.get("name") or area.get("letter") or "an area")
        if area.get("geometry", {}).get("type") == "Point":
            shapes.append((inclusion, name, area))
            continue
        parts = _parts(area)
        if inclusion:
            # The route stays inside one connected part: the one the start is in.
            start = shapely.Point(route[0][1], route[0][0])
            parts = [p for p in parts if p.covers(start)][:1] or parts[:1]
        shapes.extend((inclusion, name, p) for p in parts)
    if not shapes:
        return []
    circles = [_circle(inc, name, s) for inc, name, s in shapes if isinstance(s, Mapping)]
    if len(circles) > max_items:  # places without an area: one circle item each
        msg = (
            f"the geofence of {len(circles)} places without an area (one circle each: "
            f"{_named([c.name for c in circles])}) needs {len(circles)} items, more than "
            f"{max_items}; raise --fence-vertices to {len(circles)} if the "
            "firmware takes that many, or export with --no-fence"
        )
        raise BadInputError(msg)
    polys = [(inc, name, s) for inc, name, s in shapes if not isinstance(s, Mapping)]
    line = _route_line(route)
    frames = [_projection(s) for _, _, s in polys]
    ladders = [
        _ladder(_to_m(s, *f), inc, _to_m(line, *f))
        for (inc, _, s), f in zip(polys, frames, strict=True)
    ]
    chosen = _allocate(ladders, max_items - len(circles), [n for _, n, _ in polys], len(circles))
    out = []
    for (inc, name, _), f, simple in zip(polys, frames, chosen, strict=True):
        ring = shapely.geometry.polygon.orient(_to_deg(simple, *f), sign=1.0).exterior.coords[:-1]
        out.append(Fence(inc, name, polygon=tuple((round(y, 7), round(x, 7)) for x, y in ring)))
    return out + circles


def _circle(inclusion: bool, name: str, area: Mapping[str, Any]) -> Fence:
    lon, lat = (float(v) for v in area["geometry"]["coordinates"])
    return Fence(inclusion, name, center=(lat, lon), radius_m=float(area.get("radius_m", 50)))


def _named(names: list[str], shown: int = 3) -> str:
    """``Pawtucket, Warren`` or, for many areas, ``45 areas (A, B, C and 42 more)``.

    >>> _named(["Warren", "Pawtucket", "Warren"]), _named(list("abcde"))
    ('Pawtucket, Warren', '5 areas (a, b, c and 2 more)')
    """
    unique = sorted(set(names))
    if len(unique) <= shown:
        return ", ".join(unique)
    return f"{len(unique)} areas ({', '.join(unique[:shown])} and {len(unique) - shown} more)"
