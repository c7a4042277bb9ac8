"""Pictures of a plan on its map: a PNG (matplotlib) or a self-contained HTML page.

The picture shows what an operator checks before flying: water and city
boundaries from the map's own data, the goals (green) and the areas to avoid
(red, hatched) the propositions were grounded to, the route from the start
with numbered waypoints and direction arrows, a scale bar and a north arrow.
"""

from __future__ import annotations

import io
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from navchat.errors import BadInputError
from navchat.maps.hmap import HierarchicalMap
from navchat.output.plan_picture import (
    close_up_half_m,
    closest_approach,
    goal_geometries,
    grown,
    inset_slot,
    legend_label,
    metres_to_degrees,
    nice_length_m,
    roles_of,
    touches_route,
    view_box,
    water_geometries,
)
from navchat.output.records import route_points
from navchat.planner.areas import feature_geometry

__all__ = ["render_plan", "render_plan_html", "render_plan_png"]

_GOAL = ["#1a9641", "#66bd63", "#006837", "#a6d96a"]  # greens, one per goal letter
_AVOID = "#d7191c"
_WATER = "#a6cee3"
_ROUTE = "#1f4e9c"


def render_plan_png(
    record: Mapping[str, Any], hmap: HierarchicalMap, path: Path | io.BytesIO
) -> None:
    """Draw the plan over its map as a PNG an operator reads, into a file or buffer.

    Water from the map, city boundaries, goals green, avoided areas hatched
    red (with the record's ``clearance_m`` band when it has one), the route
    with numbered waypoints and direction arrows, a scale bar, a north arrow,
    and the legend below the map, so it never hides the start or the goal.

    Raises
    ------
    BadInputError
        When the record is not a successful plan.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    points = route_points(record)
    box = view_box(points, goal_geometries(record, hmap))
    view = shapely.box(*box)
    fig, ax = plt.subplots(figsize=(9, 10), dpi=110)
    ax.set_facecolor("#f7f5f0")
    for geom in water_geometries(hmap, view):
        _draw(ax, geom, edge=_WATER, face=_WATER, width=0.5, z=0.5)
    ax.fill([], [], color=_WATER, label="water (map data)")
    cities = hmap.level("city")
    for i in np.flatnonzero(shapely.intersects(cities.geometry, view)) if len(cities) else []:
        _draw(ax, cities.geometry[i], edge="#8a8a8a", face="none", width=0.6, z=1)
        if view.contains(shapely.Point(cities.lon[i], cities.lat[i])):
            ax.annotate(cities.names[i], (cities.lon[i], cities.lat[i]), fontsize=7,
                        color="#555555", ha="center", zorder=1.5)  # fmt: skip
    _draw_propositions(ax, record, hmap, view)
    _draw_route(ax, points)
    ax.set_xlim(box[0], box[2])
    ax.set_ylim(box[1], box[3])
    ax.set_aspect(1 / np.cos(np.radians((box[1] + box[3]) / 2)))
    _scale_and_north(ax, box, points)
    _closest_inset(ax, record, hmap, points)
    title = str(record.get("utterance") or record.get("lifted") or "plan")
    length = float(record.get("length_m") or 0.0)
    ax.set_title(f"{title}\n{record.get('lifted', '')} · {length / 1000:.1f} km", fontsize=10)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.01), fontsize=8, ncol=2, frameon=False)
    fig.text(0.99, 0.005, "Map data © OpenStreetMap contributors (ODbL)", ha="right", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


def _draw_propositions(
    ax: Any, record: Mapping[str, Any], hmap: HierarchicalMap, view: Any
) -> None:
    """Goals green, avoided areas hatched red (with a clearance band), labelled by letter.

    Only the features in ``view`` are drawn: "avoid the schools" binds 9,275, and
    drawing those off the picture took minutes.
    """
    roles = roles_of(str(record.get("lifted") or "true"))
    clearance = float(record.get("clearance_m") or 0.0)
    n_goal = 0
    for letter, prop in sorted(dict(record.get("propositions", {})).items()):
        role = roles.get(letter, "goal")
        colour = _AVOID if role == "avoid" else _GOAL[n_goal % len(_GOAL)]
        n_goal += role == "goal"
        hatch = "////" if role == "avoid" else None
        used: list[str] = []
        for feat in prop.get("features", []):
            geom = feature_geometry(hmap, feat) if isinstance(feat, Mapping) else None
            if geom is None or not geom.intersects(view):
                continue
            if touches_route(geom, record):
                used.append(str(feat.get("name")))
            if role == "avoid" and clearance > 0:
                _draw(ax, grown(geom, clearance), edge=colour, face="none", width=0.9, z=1.8,
                      style="--")  # fmt: skip
            _draw(ax, geom, edge=colour, face=colour, width=1.4, alpha=0.22, z=2, hatch=hatch)
            p = geom.representative_point()
            ax.annotate(letter, (p.x, p.y), fontsize=11, weight="bold", color=colour, zorder=6,
                        ha="center", va="center")  # fmt: skip
        ax.fill([], [], facecolor=colour, edgecolor=colour, alpha=0.4, hatch=hatch,
                label=legend_label(letter, role, prop, tuple(used)))  # fmt: skip
    if clearance > 0:
        ax.plot([], [], "--", color=_AVOID, lw=0.9, label=f"clearance band, {clearance:g} m")


def _closest_inset(
    ax: Any,
    record: Mapping[str, Any],
    hmap: HierarchicalMap,
    points: list[tuple[float, float, str]],
) -> None:
    """A close-up of the route's closest approach to an avoided area, with its clearance band.

    At a town's scale a 25 m band is thinner than the line that draws it; the
    close-up (about ten clearances across) shows the band, the route and the
    measured distance, on the side away from the approach, when it is a
    close-up (:func:`navchat.output.plan_picture.close_up_half_m`); an
    approach far outside the band, or a band as wide as the map, is marked on
    the map instead.
    """
    clearance = float(record.get("clearance_m") or 0.0)
    near = closest_approach(record, hmap)
    if clearance <= 0 or near is None:
        return
    letter, geom, on_route, on_area, metres = near
    name = next((str(f.get("name")) for f in record["propositions"][letter]["features"]), letter)
    said = f"closest approach: {metres:.0f} m to {name} ({letter})"
    dx, dy = metres_to_degrees(on_route[1])
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    half_m = close_up_half_m(clearance, metres, min((x1 - x0) / dx, (y1 - y0) / dy))
    if half_m is None:  # the map itself shows the band and the approach: mark it there
        ax.plot([on_route[0], on_area[0]], [on_route[1], on_area[1]], ":", color="black", lw=1.2,
                zorder=4)  # fmt: skip
        east = on_area[0] >= on_route[0]  # the words go beyond the area's end, off the route
        ax.annotate(said, on_area, xytext=(6 if east else -6, 0), textcoords="offset points",
                    fontsize=7, ha="left" if east else "right", va="center", zorder=6,
                    bbox={"facecolor": "white", "alpha": 0.85, "edgecolor": "none"})  # fmt: skip
        return
    cx, cy = (on_route[0] + on_area[0]) / 2, (on_route[1] + on_area[1]) / 2
    lim = (cx - half_m * dx, cy - half_m * dy, cx + half_m * dx, cy + half_m * dy)
    inset = ax.inset_axes(list(inset_slot((x0, y0, x1, y1), points, on_route)))
    inset.set_facecolor("#f7f5f0")
    window = shapely.box(*lim)
    roles = roles_of(str(record.get("lifted") or "true"))
    for other, prop in dict(record.get("propositions", {})).items():
        if roles.get(other, "goal") == "goal":  # where the route goes on to, for context
            for feat in prop.get("features", []):
                area = feature_geometry(hmap, feat) if isinstance(feat, Mapping) else None
                if area is not None and area.intersects(window):
                    _draw(inset, area.intersection(window), edge=_GOAL[0], face=_GOAL[0],
                          width=1.2, alpha=0.22, z=1.5)  # fmt: skip
    _draw(inset, grown(geom, clearance).intersection(window), edge=_AVOID, face="none",
          width=1.2, z=1.8, style="--")  # fmt: skip
    _draw(inset, geom.intersection(window), edge=_AVOID, face=_AVOID, width=1.4, alpha=0.22,
          z=2, hatch="////")  # fmt: skip
    inset.plot([p[1] for p in points], [p[0] for p in points], "-", color=_ROUTE, lw=2.2, zorder=3)
    inset.plot([on_route[0], on_area[0]], [on_route[1], on_area[1]], ":", color="black", lw=1,
               zorder=4)  # fmt: skip
    inset.set_xlabel(f"{said}\ndashed: the {clearance:g} m clearance band", fontsize=7,
                     bbox={"facecolor": "white", "alpha": 0.9, "edgecolor": "none"})  # fmt: skip
    inset.set_xlim(lim[0], lim[2])
    inset.set_ylim(lim[1], lim[3])
    inset.set_aspect(1 / np.cos(np.radians(cy)))
    inset.set_xticks([])
    inset.set_yticks([])
    ax.indicate_inset((*lim[:2], lim[2] - lim[0], lim[3] - lim[1]), inset, edgecolor="#333333")


def _draw_route(ax: Any, points: list[tuple[float, float, str]]) -> None:
    lons = [p[1] for p in points]
    lats = [p[0] for p in points]
    ax.plot(lons, lats, "-", color=_ROUTE, lw=2.2, zorder=3, label="route")
    arrow = {"arrowstyle": "-|>", "color": _ROUTE, "lw": 2, "mutation_scale": 18}
    for i in range(len(points) - 1):
        # An arrowhead at each leg's middle shows the direction of flight.
        mx, my = (lons[i] + lons[i + 1]) / 2, (lats[i] + lats[i + 1]) / 2
        tip = (mx + (lons[i + 1] - lons[i]) * 0.02, my + (lats[i + 1] - lats[i]) * 0.02)
        ax.annotate("", xy=tip, xytext=(mx, my), zorder=4, arrowprops=arrow)
    for n, (lat, lon, _) in enumerate(points[1:], start=1):
        ax.scatter([lon], [lat], s=170, c="white", edgecolors=_ROUTE, linewidths=1.5, zorder=5)
        ax.annotate(str(n), (lon, lat), fontsize=7, weight="bold", color=_ROUTE,
                    ha="center", va="center", zorder=6)  # fmt: skip
    ax.scatter(lons[:1], lats[:1], s=200, marker="*", c="black", zorder=6, label="start")
    ax.scatter([], [], s=60, c="white", edgecolors=_ROUTE, label="waypoint N, in flying order")


def _scale_and_north(
    ax: Any, box: tuple[float, float, float, float], points: list[tuple[float, float, str]]
) -> None:
    """A scale bar and a north arrow, in the lower and upper corners farthest from the route."""
    dx, _ = metres_to_degrees((box[1] + box[3]) / 2)
    w, h = box[2] - box[0], box[3] - box[1]
    bar_m = nice_length_m(w / dx / 4)
    bar_w = bar_m * dx / w  # in fractions of the frame

    def clear(fx: float, fy: float) -> float:
        # The distance, in frame fractions, from a corner spot to the nearest route point.
        return min(np.hypot((p[1] - box[0]) / w - fx, (p[0] - box[1]) / h - fy) for p in points)

    left = clear(0.04 + bar_w / 2, 0.04) >= clear(0.96 - bar_w / 2, 0.04)
    x0 = box[0] + (0.04 * w if left else 0.96 * w - bar_m * dx)
    y0 = box[1] + 0.03 * h
    ax.plot([x0, x0 + bar_m * dx], [y0, y0], color="black", lw=4, solid_capstyle="butt", zorder=7)
    text = f"{bar_m / 1000:g} km" if bar_m >= 1000 else f"{bar_m:g} m"
    ax.annotate(text, (x0 + bar_m * dx / 2, y0), xytext=(0, 5), textcoords="offset points",
                ha="center", fontsize=8, zorder=7)  # fmt: skip
    north_right = clear(0.95, 0.92) >= clear(0.05, 0.92)
    xn, yn = box[0] + (0.95 if north_right else 0.05) * w, box[3] - 0.11 * h
    ax.annotate("N", xy=(xn, yn + 0.07 * h), xytext=(xn, yn), ha="center", va="top",
                fontsize=11, weight="bold", zorder=7,
                arrowprops={"arrowstyle": "-|>", "color": "black", "lw": 1.5})  # fmt: skip


def _draw(
    ax: Any,
    geom: Any,
    *,
    edge: str,
    face: str,
    width: float,
    alpha: float = 1.0,
    z: float = 2,
    hatch: str | None = None,
    style: str = "-",
) -> None:
    if isinstance(geom, shapely.Point):
        ax.scatter([geom.x], [geom.y], s=40, c=edge, alpha=min(1.0, alpha * 3), zorder=z)
        return
    for part in getattr(geom, "geoms", [geom]):
        if isinstance(part, shapely.Polygon):
            x, y = part.exterior.xy
            if face != "none":
                ax.fill(x, y, facecolor=face, edgecolor="none", alpha=alpha, zorder=z)
            if hatch:
                ax.fill(x, y, facecolor="none", edgecolor=edge, hatch=hatch, lw=0, zorder=z)
            ax.plot(x, y, style, color=edge, lw=width, zorder=z)
        elif isinstance(part, shapely.LineString):
            x, y = part.xy
            ax.plot(x, y, style, color=edge, lw=width, zorder=z)


def render_plan_html(record: Mapping[str, Any], hmap: HierarchicalMap, path: Path) -> None:
    """Write a self-contained HTML page with a pan-and-zoom map (see :mod:`.plan_html`)."""
    from navchat.output.plan_html import plan_page

    path.write_text(plan_page(record, hmap), encoding="utf-8")


def render_plan(record: Mapping[str, Any], hmap: HierarchicalMap, path: str | Path) -> Path:
    """Render to ``.png`` or ``.html`` by the file's extension.

    Raises
    ------
    BadInputError
        For another extension, a folder that does not exist, or a record that is not a plan.
    """
    out = Path(path)
    if not out.parent.is_dir():
        msg = f"cannot write {str(out)!r}: its folder does not exist; create it first"
        raise BadInputError(msg)
    suffix = out.suffix.lower()
    if suffix == ".png":
        render_plan_png(record, hmap, out)
        return out
    if suffix in {".html", ".htm"}:
        render_plan_html(record, hmap, out)
        return out
    msg = f"cannot render to {out.name!r}: use a .png or .html file name"
    raise BadInputError(msg)
