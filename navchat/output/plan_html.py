"""A plan as one HTML page with a pan-and-zoom map that works offline.

The map is inline SVG drawn from the map's own data (water, city
boundaries, the grounded features, the route); a few lines of inline
JavaScript zoom on the wheel (or +/- buttons) and pan by dragging. Nothing
is fetched: no tiles, no script or style from the network, so the page opens
the same on a laptop in the field.
"""

from __future__ import annotations

import html
import itertools
from collections.abc import Mapping
from typing import Any

import numpy as np
import shapely

from navchat.maps.hmap import HierarchicalMap
from navchat.output.plan_picture import (
    goal_geometries,
    grown,
    legend_label,
    nice_length_m,
    roles_of,
    view_box,
    water_geometries,
)
from navchat.output.records import route_points
from navchat.planner.areas import feature_geometry

__all__ = ["plan_page"]

_GOAL, _AVOID, _WATER, _ROUTE = "#1a9641", "#d7191c", "#a6cee3", "#1f4e9c"

_SCRIPT = """
(function () {
  var svg = document.getElementById('map'), vb = svg.viewBox.baseVal, drag = null;
  function zoom(f, cx, cy) {
    vb.x = cx - (cx - vb.x) * f; vb.y = cy - (cy - vb.y) * f; vb.width *= f; vb.height *= f;
  }
  function at(e) {
    var r = svg.getBoundingClientRect();
    return [vb.x + (e.clientX - r.left) / r.width * vb.width,
            vb.y + (e.clientY - r.top) / r.height * vb.height];
  }
  svg.addEventListener('wheel', function (e) {
    e.preventDefault(); var p = at(e); zoom(e.deltaY > 0 ? 1.2 : 1 / 1.2, p[0], p[1]);
  }, {passive: false});
  svg.addEventListener('pointerdown', function (e) {
    drag = at(e); svg.setPointerCapture(e.pointerId);
  });
  svg.addEventListener('pointermove', function (e) {
    if (!drag) return; var p = at(e); vb.x += drag[0] - p[0]; vb.y += drag[1] - p[1];
  });
  svg.addEventListener('pointerup', function () { drag = null; });
  var home = [vb.x, vb.y, vb.width, vb.height];
  function centre(f) { zoom(f, vb.x + vb.width / 2, vb.y + vb.height / 2); }
  document.getElementById('zin').onclick = function () { centre(1 / 1.5); };
  document.getElementById('zout').onclick = function () { centre(1.5); };
  document.getElementById('zhome').onclick = function () {
    vb.x = home[0]; vb.y = home[1]; vb.width = home[2]; vb.height = home[3];
  };
})();
"""


class _Canvas:
    """Lon/lat to SVG user units: x east, y south, equal metres both ways."""

    def __init__(self, box: tuple[float, float, float, float]) -> None:
        self.box = box
        self.k = float(np.cos(np.radians((box[1] + box[3]) / 2)))
        self.parts: list[str] = []

    def xy(self, lon: float, lat: float) -> str:
        return f"{(lon - self.box[0]) * self.k * 1000:.2f},{(self.box[3] - lat) * 1000:.2f}"

    @property
    def u(self) -> float:
        """The drawing unit: line widths and text scale with the map's extent."""
        return max(self.size) / 180

    @property
    def size(self) -> tuple[float, float]:
        return (self.box[2] - self.box[0]) * self.k * 1000, (self.box[3] - self.box[1]) * 1000

    def shape(self, geom: Any, style: str, title: str = "") -> None:
        tip = f"<title>{html.escape(title)}</title>" if title else ""
        for part in shapely.get_parts(geom):
            if part.geom_type == "Polygon":
                rings = [part.exterior, *part.interiors]
                d = " ".join(
                    "M" + " L".join(self.xy(x, y) for x, y in r.coords) + "Z" for r in rings
                )
                self.parts.append(f'<path d="{d}" fill-rule="evenodd" {style}>{tip}</path>')
            elif part.geom_type == "LineString":
                pts = " ".join(self.xy(x, y) for x, y in part.coords)
                self.parts.append(f'<polyline points="{pts}" fill="none" {style}>{tip}</polyline>')
            elif part.geom_type == "Point":
                x, y = self.xy(part.x, part.y).split(",")
                r = 1.5 * self.u
                self.parts.append(f'<circle cx="{x}" cy="{y}" r="{r:.2f}" {style}>{tip}</circle>')


def _features(canvas: _Canvas, record: Mapping[str, Any], hmap: HierarchicalMap) -> list[str]:
    """Draw each proposition's features; return the legend rows."""
    roles = roles_of(str(record.get("lifted") or "true"))
    clearance = float(record.get("clearance_m") or 0.0)
    band = (
        f'fill="none" stroke="{_AVOID}" stroke-width="{0.4 * canvas.u:.2f}" '
        f'stroke-dasharray="{2 * canvas.u:.2f} {1.2 * canvas.u:.2f}"'
    )
    rows = []
    for letter, prop in sorted(dict(record.get("propositions", {})).items()):
        role = roles.get(letter, "goal")
        colour = _AVOID if role == "avoid" else _GOAL
        fill = "url(#hatch)" if role == "avoid" else colour
        for feat in prop.get("features", []):
            geom = feature_geometry(hmap, feat) if isinstance(feat, Mapping) else None
            if geom is not None and role == "avoid" and clearance > 0:
                # The band the route keeps out of, as the PNG draws it (zoom in to see 25 m).
                canvas.shape(grown(geom, clearance), band, f"{letter}: {clearance:g} m clearance")
            if geom is not None:
                style = (
                    f'fill="{fill}" fill-opacity="0.35" stroke="{colour}" '
                    f'stroke-width="{0.6 * canvas.u:.2f}"'
                )
                canvas.shape(geom, style, f"{letter}: {feat.get('name')}")
        swatch = f'<span style="background:{colour};opacity:.5">&nbsp;&nbsp;&nbsp;&nbsp;</span>'
        rows.append(f"<li>{swatch} {html.escape(legend_label(letter, role, prop))}</li>")
    if clearance > 0:
        dashes = f"<span style='color:{_AVOID}'>- - -</span>"
        rows.append(f"<li>{dashes} clearance band, {clearance:g} m</li>")
    return rows


def plan_page(record: Mapping[str, Any], hmap: HierarchicalMap) -> str:
    """The HTML page of a plan: map, legend, explanation, waypoint table, attribution.

    Raises
    ------
    BadInputError
        When the record is not a successful plan.
    """
    points = route_points(record)
    box = view_box(points, goal_geometries(record, hmap))
    view = shapely.box(*box).buffer(0.05)
    canvas = _Canvas(box)
    for geom in water_geometries(hmap, view):
        canvas.shape(geom, f'fill="{_WATER}" stroke="none"')
    cities = hmap.level("city")
    for i in np.flatnonzero(shapely.intersects(cities.geometry, view)) if len(cities) else []:
        canvas.shape(
            cities.geometry[i],
            f'fill="none" stroke="#8a8a8a" stroke-width="{0.3 * canvas.u:.2f}"',
            cities.names[i],
        )
        x, y = canvas.xy(float(cities.lon[i]), float(cities.lat[i])).split(",")
        canvas.parts.append(
            f'<text x="{x}" y="{y}" font-size="{2.4 * canvas.u:.2f}" fill="#555" '
            'text-anchor="middle">'
            f"{html.escape(cities.names[i])}</text>"
        )
    legend = _features(canvas, record, hmap)
    # Midpoints as extra vertices: marker-mid then draws an arrow half-way along each leg.
    via = [points[0][:2]]
    for (a_lat, a_lon, _), (b_lat, b_lon, _) in itertools.pairwise(points):
        via += [((a_lat + b_lat) / 2, (a_lon + b_lon) / 2), (b_lat, b_lon)]
    route = " ".join(canvas.xy(lon, lat) for lat, lon in via)
    style = (
        f'fill="none" stroke="{_ROUTE}" stroke-width="{1.2 * canvas.u:.2f}" '
        'marker-mid="url(#arrow)"'
    )
    canvas.parts.append(f'<polyline points="{route}" {style}/>')
    u = canvas.u
    for n, (lat, lon, name) in enumerate(points):
        x, y = canvas.xy(lon, lat).split(",")
        label = "start" if n == 0 else f"{n}. {name}"
        mark = "★" if n == 0 else str(n)
        canvas.parts.append(
            f'<g><title>{html.escape(label)}</title><circle cx="{x}" cy="{y}" r="{3.2 * u:.2f}" '
            f'fill="white" stroke="{_ROUTE}" stroke-width="{0.7 * u:.2f}"/><text x="{x}" y="{y}" '
            f'font-size="{3 * u:.2f}" font-weight="bold" fill="{_ROUTE}" text-anchor="middle" '
            f'dominant-baseline="central">{mark}</text></g>'
        )
    _scale_bar(canvas)
    return _page(record, canvas, legend, points)


def _scale_bar(canvas: _Canvas) -> None:
    """A scale bar in map units (it zooms with the map) and a north arrow, lower left."""
    w, h = canvas.size
    metres_per_unit = 111_194.93 / 1000  # a unit is a thousandth of a degree of latitude
    bar_m = nice_length_m(w * metres_per_unit / 4)
    bar = bar_m / metres_per_unit
    x, y = 0.04 * w, 0.96 * h
    text = f"{bar_m / 1000:g} km" if bar_m >= 1000 else f"{bar_m:g} m"
    canvas.parts.append(
        f'<g><rect x="{x:.2f}" y="{y:.2f}" width="{bar:.2f}" height="{0.006 * h:.2f}" '
        f'fill="black"/><text x="{x + bar / 2:.2f}" y="{y - 0.01 * h:.2f}" '
        f'font-size="{0.025 * h:.2f}" text-anchor="middle">{text}</text>'
        f'<path d="M{0.95 * w:.2f},{0.04 * h:.2f} l{-0.015 * h:.2f},{0.05 * h:.2f} '
        f'h{0.03 * h:.2f}z" fill="black"/><text x="{0.95 * w:.2f}" y="{0.12 * h:.2f}" '
        f'font-size="{0.035 * h:.2f}" font-weight="bold" text-anchor="middle">N</text></g>'
    )


def _page(record: Mapping[str, Any], canvas: _Canvas, legend: list[str], points: list[Any]) -> str:
    w, h = canvas.size
    title = html.escape(str(record.get("utterance") or record.get("lifted") or "plan"))
    rows = "\n".join(
        f"<tr><td>{i or 'start'}</td><td>{html.escape(name)}</td><td>{lat:.6f}</td>"
        f"<td>{lon:.6f}</td></tr>"
        for i, (lat, lon, name) in enumerate(points)
    )
    hw = 4 * canvas.u
    defs = (
        f'<defs><pattern id="hatch" width="{hw:.2f}" height="{hw:.2f}" '
        'patternUnits="userSpaceOnUse" patternTransform="rotate(45)">'
        f'<rect width="{hw:.2f}" height="{hw:.2f}" fill="{_AVOID}" fill-opacity="0.15"/>'
        f'<line x1="0" y1="0" x2="0" y2="{hw:.2f}" stroke="{_AVOID}" '
        f'stroke-width="{0.3 * hw:.2f}"/></pattern><marker id="arrow" viewBox="0 0 10 10" refX="5" '
        'refY="5" markerWidth="5" markerHeight="5" orient="auto"><path d="M0,0 L10,5 L0,10z" '
        f'fill="{_ROUTE}"/></marker></defs>'
    )
    css = (
        "body{font-family:sans-serif;margin:1em}#map{width:100%;height:70vh;border:1px solid #999;"
        "background:#f7f5f0;touch-action:none;cursor:grab}.town{font-size:3px;fill:#555;"
        "text-anchor:middle}.wp{font-size:3px;font-weight:bold;fill:#1f4e9c;text-anchor:middle;"
        "dominant-baseline:central}li{list-style:none}"
    )
    length = float(record.get("length_m") or 0.0) / 1000
    return (
        f"<!doctype html><html><head><meta charset='utf-8'><title>{title}</title>"
        f"<style>{css}</style></head><body><h1>{title}</h1>"
        f"<p><code>{html.escape(str(record.get('lifted', '')))}</code> · {length:.1f} km · "
        "north is up · wheel or +/− to zoom, drag to pan "
        "<button id='zin'>+</button><button id='zout'>−</button>"
        "<button id='zhome'>reset</button></p>"
        f"<svg id='map' xmlns='http://www.w3.org/2000/svg' viewBox='0 0 {w:.2f} {h:.2f}'>"
        f"{defs}{''.join(canvas.parts)}</svg>"
        f"<ul><li><span style='background:{_WATER}'>&nbsp;&nbsp;&nbsp;&nbsp;</span> water "
        "(map data)</li>"
        f"{''.join(legend)}<li>━ route, numbered waypoints in flying order, ★ start</li></ul>"
        f"<p>{html.escape(str(record.get('explanation', '')))}</p>"
        f"<table border='1'><tr><th>#</th><th>name</th><th>lat</th><th>lon</th></tr>{rows}</table>"
        "<p><small>Map data © OpenStreetMap contributors (ODbL).</small></p>"
        f"<script>{_SCRIPT}</script></body></html>"
    )
