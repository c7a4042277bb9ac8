"""Random shapes for the twin's synthetic landmarks, in local metres (seeded by the caller)."""

from __future__ import annotations

import math

import numpy as np
import shapely

__all__ = ["points_in", "random_blob", "random_line", "random_rect"]


def random_blob(
    nrng: np.random.Generator, x: float, y: float, radius: float, n: int = 10
) -> np.ndarray:
    """An irregular ring (open, counter-clockwise) of about ``radius`` metres around a point."""
    ang = np.sort(nrng.uniform(0, 2 * np.pi, n))
    r = radius * nrng.uniform(0.7, 1.3, n)
    return np.column_stack([x + r * np.cos(ang), y + r * np.sin(ang)])


def random_rect(nrng: np.random.Generator, x: float, y: float, size: float) -> np.ndarray:
    a, b = size * nrng.uniform(0.4, 0.8), size * nrng.uniform(0.25, 0.6)
    t = nrng.uniform(0, np.pi)
    c, s = math.cos(t), math.sin(t)
    corners = np.array([[-a, -b], [a, -b], [a, b], [-a, b]])
    return np.column_stack(
        [x + corners[:, 0] * c - corners[:, 1] * s, y + corners[:, 0] * s + corners[:, 1] * c]
    )


def random_line(nrng: np.random.Generator, x: float, y: float, length: float) -> np.ndarray:
    k = int(nrng.integers(2, 5))
    t = np.linspace(-0.5, 0.5, k) * length * nrng.uniform(0.5, 1.5)
    ang = nrng.uniform(0, np.pi) + np.cumsum(nrng.normal(0, 0.15, k))
    return np.column_stack([x + t * np.cos(ang), y + t * np.sin(ang)])


def points_in(
    cell: shapely.Polygon, nrng: np.random.Generator, n: int, centres: np.ndarray
) -> np.ndarray:
    """``n`` points inside ``cell``: most around ``centres`` rows (x, y, sigma), some anywhere."""
    out: list[np.ndarray] = []
    shapely.prepare(cell)
    minx, miny, maxx, maxy = cell.bounds
    have = 0
    for _ in range(50):
        if have >= n:
            break
        m = 2 * (n - have) + 16
        near = nrng.random(m) < 0.75
        pick = centres[nrng.integers(0, len(centres), m)]
        sx = np.where(near, nrng.normal(pick[:, 0], pick[:, 2]), nrng.uniform(minx, maxx, m))
        sy = np.where(near, nrng.normal(pick[:, 1], pick[:, 2]), nrng.uniform(miny, maxy, m))
        ok = shapely.contains_xy(cell, sx, sy)
        got = np.column_stack([sx[ok], sy[ok]])
        out.append(got)
        have += len(got)
    pts = np.concatenate(out) if out else np.empty((0, 2))
    return pts[:n]
