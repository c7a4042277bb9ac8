"""Small hand-made maps for the planner tests (built with the real build_map)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import shapely
from hypothesis import strategies as st

from navchat.maps.build import build_map
from navchat.maps.hmap import HierarchicalMap, MapFeature

LAT0, LON0 = 41.80, -71.40
SPAN = 0.10  # degrees, about 8-11 km


def box(x0: float, y0: float, x1: float, y1: float) -> shapely.Polygon:
    """A box in unit coordinates (0..1 over the toy map's span)."""
    return shapely.box(LON0 + x0 * SPAN, LAT0 + y0 * SPAN, LON0 + x1 * SPAN, LAT0 + y1 * SPAN)


def toy_map(
    n_landmarks: int = 60,
    seed: int = 0,
    cities: Sequence[tuple[str, tuple[float, float, float, float]]] = (
        ("Westville", (0.0, 0.0, 0.45, 1.0)),
        ("Middleton", (0.45, 0.3, 0.6, 0.7)),
        ("Eastham", (0.6, 0.0, 1.0, 1.0)),
    ),
    points: Sequence[tuple[str, float, float]] = (),
) -> HierarchicalMap:
    """Random landmarks in the unit square, rectangular cities, and named point landmarks."""
    rng = np.random.default_rng(seed)
    feats: list[MapFeature] = []
    xy = rng.random((n_landmarks, 2))
    for i, (x, y) in enumerate(xy):
        lat, lon = LAT0 + y * SPAN, LON0 + x * SPAN
        feats.append(
            MapFeature(
                "landmark",
                "node",
                1000 + i,
                f"Spot {i}",
                {"amenity": "bench"},
                shapely.Point(lon, lat),
                lat,
                lon,
            )
        )
    for j, (name, x, y) in enumerate(points):
        lat, lon = LAT0 + y * SPAN, LON0 + x * SPAN
        feats.append(
            MapFeature(
                "landmark",
                "node",
                5000 + j,
                name,
                {"tourism": "viewpoint"},
                shapely.Point(lon, lat),
                lat,
                lon,
            )
        )
    for k, (name, b) in enumerate(cities):
        poly = box(*b)
        c = poly.centroid
        feats.append(
            MapFeature(
                "city",
                "relation",
                9000 + k,
                name,
                {"boundary": "administrative"},
                poly,
                float(c.y),
                float(c.x),
            )
        )
    return build_map(feats, center=(LAT0 + SPAN / 2, LON0 + SPAN / 2), source={"path": "toy"})


def unit(x: float, y: float) -> tuple[float, float]:
    """(lat, lon) of a point in unit coordinates."""
    return (LAT0 + y * SPAN, LON0 + x * SPAN)


#: Town names of the random toy maps; the last one is a point feature.
TOWNS = ["Westville", "Middleton", "Eastham", "Northby", "Lookout"]
POINTS = (("Lookout", 0.5, 0.15),)


def town_boxes() -> st.SearchStrategy[tuple[tuple[str, tuple[float, float, float, float]], ...]]:
    """Hypothesis strategy: four rectangular towns placed at random in the unit square."""
    corner = st.tuples(
        st.floats(0.0, 0.7), st.floats(0.0, 0.7), st.floats(0.1, 0.6), st.floats(0.1, 0.6)
    )
    return st.tuples(corner, corner, corner, corner).map(
        lambda cs: tuple(
            (name, (x, y, min(x + w, 1.0), min(y + h, 1.0)))
            for name, (x, y, w, h) in zip(TOWNS[:4], cs, strict=True)
        )
    )
