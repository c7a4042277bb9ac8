"""Pictures of a plan on its map: a PNG (matplotlib) or a self-contained HTML page.

The picture shows what an operator checks before flying: the city
boundaries around the route, the features each proposition was grounded to
(coloured by proposition), the route from the start through the waypoints,
and the numbered waypoints.
"""

from __future__ import annotations

import html
import io
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from navchat.errors import BadInputError
from navchat.exports import route_points
from navchat.maps.hmap import OSM_TYPES, HierarchicalMap

__all__ = ["render_plan", "render_plan_html", "render_plan_png"]

_COLOURS = ["#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b"]


def _feature_geometry(hmap: HierarchicalMap, feature: Mapping[str, Any]) -> Any | None:
    level = hmap.levels.get(str(feature.get("level")))
    if level is None or feature.get("osm_type") not in OSM_TYPES:
        return None
    code = OSM_TYPES.index(str(feature["osm_type"]))
    hits = np.flatnonzero((level.osm_id == int(feature["osm_id"])) & (level.osm_type == code))
    return level.geometry[int(hits[0])] if hits.size else None


def _view_box(points: list[tuple[float, float, str]]) -> tuple[float, float, float, float]:
    lats = [p[0] for p in points]
    lons = [p[1] for p in points]
    pad_lat = max(0.01, 0.12 * (max(lats) - min(lats)))
    pad_lon = max(0.01, 0.12 * (max(lons) - min(lons)))
    return min(lons) - pad_lon, min(lats) - pad_lat, max(lons) + pad_lon, max(lats) + pad_lat


def render_plan_png(
    record: Mapping[str, Any], hmap: HierarchicalMap, path: Path | io.BytesIO
) -> None:
    """Draw the plan over its map as a PNG into a file or buffer.

    Raises
    ------
    BadInputError
        When the record is not a successful plan.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    points = route_points(record)
    box = _view_box(points)
    view = shapely.box(*box)
    fig, ax = plt.subplots(figsize=(9, 9), dpi=110)
    cities = hmap.level("city")
    for i in np.flatnonzero(shapely.intersects(cities.geometry, view)) if len(cities) else []:
        _draw(ax, cities.geometry[i], edge="#888888", face="none", width=0.6)
        ax.annotate(cities.names[i], (cities.lon[i], cities.lat[i]), fontsize=7, color="#555555")
    lm = hmap.landmarks
    inside = shapely.contains_xy(view, lm.lon, lm.lat) if len(lm) else np.zeros(0, bool)
    ax.scatter(lm.lon[inside], lm.lat[inside], s=0.3, c="#bbbbbb", zorder=1)
    for n, (letter, prop) in enumerate(sorted(dict(record.get("propositions", {})).items())):
        colour = _COLOURS[n % len(_COLOURS)]
        for feat in prop.get("features", []):
            geom = _feature_geometry(hmap, feat) if isinstance(feat, Mapping) else None
            if geom is not None:
                _draw(ax, geom, edge=colour, face=colour, width=1.5, alpha=0.25)
        ax.plot(
            [], [], color=colour, lw=6, alpha=0.5, label=f"{letter}: {prop.get('expression', '')}"
        )
    _draw_clearance(ax, record, hmap)
    lons = [p[1] for p in points]
    lats = [p[0] for p in points]
    ax.plot(lons, lats, "-", color="#1f77b4", lw=2, zorder=3, label="route")
    ax.scatter(lons[1:], lats[1:], s=14, c="#1f77b4", zorder=4)
    ax.scatter(lons[:1], lats[:1], s=90, marker="*", c="black", zorder=5, label="start")
    ax.set_xlim(box[0], box[2])
    ax.set_ylim(box[1], box[3])
    ax.set_aspect(1 / np.cos(np.radians((box[1] + box[3]) / 2)))
    title = str(record.get("utterance") or record.get("lifted") or "plan")
    length = float(record.get("length_m") or 0.0)
    ax.set_title(f"{title}\n{record.get('lifted', '')} · {length / 1000:.1f} km", fontsize=10)
    ax.legend(loc="lower left", fontsize=8)
    ax.set_xlabel("longitude")
    ax.set_ylabel("latitude")
    # A tall route leaves a narrow plot: fewer longitude ticks keep them legible.
    ax.xaxis.set_major_locator(MaxNLocator(5))
    fig.text(0.99, 0.005, "© OpenStreetMap contributors", ha="right", fontsize=6)
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


def _draw_clearance(ax: Any, record: Mapping[str, Any], hmap: HierarchicalMap) -> None:
    """Dashed outlines of the places the formula avoids, grown by the plan's clearance."""
    clear = float(record.get("clearance_m") or 0.0)
    if clear <= 0 or not record.get("lifted"):
        return
    from navchat.nl.ltl import parse
    from navchat.planner.clearance import grown, polarities

    signs = polarities(parse(str(record["lifted"])))
    for letter, prop in dict(record.get("propositions", {})).items():
        if -1 not in signs.get(letter, set()):
            continue
        for feat in prop.get("features", []):
            geom = _feature_geometry(hmap, feat) if isinstance(feat, Mapping) else None
            if geom is not None and shapely.get_dimensions(geom) == 2:
                for part in shapely.get_parts(grown(geom, float(feat["lat"]), clear)):
                    x, y = part.exterior.xy
                    ax.plot(x, y, "--", color="black", lw=0.8, zorder=2)
    ax.plot([], [], "--", color="black", lw=0.8, label=f"{clear:g} m clearance")


def _draw(ax: Any, geom: Any, *, edge: str, face: str, width: float, alpha: float = 1.0) -> None:
    if isinstance(geom, shapely.Point):
        ax.scatter([geom.x], [geom.y], s=40, c=edge, alpha=min(1.0, alpha * 3), zorder=2)
        return
    for part in getattr(geom, "geoms", [geom]):
        if isinstance(part, shapely.Polygon):
            x, y = part.exterior.xy
            ax.fill(
                x, y, facecolor=face, edgecolor=edge, lw=width, alpha=alpha if face != "none" else 1
            )
        elif isinstance(part, shapely.LineString):
            x, y = part.xy
            ax.plot(x, y, color=edge, lw=width)


def render_plan_html(record: Mapping[str, Any], hmap: HierarchicalMap, path: Path) -> None:
    """Write a self-contained HTML page: the picture inline, the explanation, the waypoints."""
    import base64

    buf = io.BytesIO()
    render_plan_png(record, hmap, buf)
    img = base64.b64encode(buf.getvalue()).decode("ascii")
    rows = "\n".join(
        f"<tr><td>{i}</td><td>{html.escape(name)}</td><td>{lat:.6f}</td><td>{lon:.6f}</td></tr>"
        for i, (lat, lon, name) in enumerate(route_points(record))
    )
    title = html.escape(str(record.get("utterance") or record.get("lifted") or "plan"))
    explanation = html.escape(str(record.get("explanation", "")))
    page = (
        f"<!doctype html><html><head><meta charset='utf-8'><title>{title}</title></head><body>"
        f"<h1>{title}</h1><p><code>{html.escape(str(record.get('lifted', '')))}</code></p>"
        f"<p>{explanation}</p><img alt='plan' src='data:image/png;base64,{img}'>"
        f"<table border='1'><tr><th>#</th><th>name</th><th>lat</th><th>lon</th></tr>{rows}</table>"
        "<p><small>Map data © OpenStreetMap contributors (ODbL).</small></p></body></html>"
    )
    path.write_text(page, encoding="utf-8")


def render_plan(record: Mapping[str, Any], hmap: HierarchicalMap, path: str | Path) -> Path:
    """Render to ``.png`` or ``.html`` by the file's extension.

    Raises
    ------
    BadInputError
        For another extension or a record that is not a plan.
    """
    out = Path(path)
    suffix = out.suffix.lower()
    if suffix == ".png":
        render_plan_png(record, hmap, out)
        return out
    if suffix in {".html", ".htm"}:
        render_plan_html(record, hmap, out)
        return out
    msg = f"cannot render to {out.name!r}: use a .png or .html file name"
    raise BadInputError(msg)
