"""Which boxes may meet a polygon's boundary: a grid of the cells the boundary passes through.

Finding the edges of a 250k-landmark graph that cross a city's boundary
tests every edge in the city's bounding box against the boundary with
shapely, one segment object each: 0.4 s for Boston, where few of the 100k
candidate edges come near the boundary. :func:`near_boundary` marks the cells
of a grid over the polygon's box that the boundary's segments' boxes touch,
and keeps only the boxes that cover a marked cell. It is conservative (a
segment that meets the boundary meets it at a point inside its own box and
inside some boundary segment's box, so in a marked cell; ranges are widened
by a cell against rounding), so the exact test that follows sees every edge
that can cross and decides alone.

>>> import shapely
>>> square = shapely.box(0.0, 0.0, 1.0, 1.0)
>>> boxes = np.array([[0.4, 0.4, 0.6, 0.6], [0.9, 0.4, 1.1, 0.6], [-0.1, -0.1, 1.1, 1.1]])
>>> near_boundary(square, boxes, at_least=0).tolist()
[False, True, True]
"""

from __future__ import annotations

from typing import Any

import numpy as np
import shapely
from numpy.typing import NDArray

__all__ = ["AT_LEAST", "near_boundary"]

_CELLS = 512  # per side: 40 m cells over a 20 km city, a few MB of counts
#: Fewer boxes than this are all kept: testing them exactly costs less than the grid's 10 ms.
AT_LEAST = 8192


def _cell_ranges(
    lo: NDArray[np.float64], hi: NDArray[np.float64], origin: float, size: float, n: int
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """The cells ``lo .. hi`` covers along one axis, widened by one, clipped to the grid."""
    first = np.floor((lo - origin) / size).astype(np.int64) - 1
    last = np.floor((hi - origin) / size).astype(np.int64) + 1
    return np.clip(first, 0, n - 1), np.clip(last, 0, n - 1)


def near_boundary(
    polygon: Any, boxes: NDArray[np.float64], at_least: int = AT_LEAST
) -> NDArray[np.bool_]:
    """For each ``(minx, miny, maxx, maxy)`` box, whether it may meet the polygon's boundary.

    Parameters
    ----------
    polygon : shapely geometry
        A polygon or multipolygon (lon/lat).
    boxes : ndarray of float64, shape (N, 4)
        Boxes of the segments to test (an edge's box holds the whole edge).
    at_least : int
        With fewer boxes than this, every box is kept (no grid is made).

    Returns
    -------
    ndarray of bool
        False only where the box cannot meet the boundary.
    """
    boxes = np.asarray(boxes, np.float64).reshape(-1, 4)
    if boxes.shape[0] < max(at_least, 1):
        return np.ones(boxes.shape[0], dtype=bool)
    xy = shapely.get_coordinates(shapely.boundary(polygon))
    x0, y0, x1, y1 = polygon.bounds
    if xy.shape[0] < 2 or not (x1 > x0 and y1 > y0):
        return np.ones(boxes.shape[0], dtype=bool)
    n = _CELLS
    sx, sy = (x1 - x0) / n, (y1 - y0) / n
    # Consecutive points of the rings are its segments (the pairs across two rings add
    # segments that do not exist: they mark more cells, never fewer).
    a, b = xy[:-1], xy[1:]
    i0, i1 = _cell_ranges(np.minimum(a[:, 0], b[:, 0]), np.maximum(a[:, 0], b[:, 0]), x0, sx, n)
    j0, j1 = _cell_ranges(np.minimum(a[:, 1], b[:, 1]), np.maximum(a[:, 1], b[:, 1]), y0, sy, n)
    # Each segment's cell rectangle, painted by a 2-D difference array and summed up.
    paint = np.zeros((n + 1, n + 1), np.int64)
    np.add.at(paint, (j0, i0), 1)
    np.add.at(paint, (j0, i1 + 1), -1)
    np.add.at(paint, (j1 + 1, i0), -1)
    np.add.at(paint, (j1 + 1, i1 + 1), 1)
    marked = (paint.cumsum(0).cumsum(1)[:n, :n] > 0).astype(np.int64)
    # A summed-area table of the marked cells counts them in any cell rectangle at once.
    table = np.zeros((n + 1, n + 1), np.int64)
    table[1:, 1:] = marked.cumsum(0).cumsum(1)
    bi0, bi1 = _cell_ranges(boxes[:, 0], boxes[:, 2], x0, sx, n)
    bj0, bj1 = _cell_ranges(boxes[:, 1], boxes[:, 3], y0, sy, n)
    count = table[bj1 + 1, bi1 + 1] - table[bj0, bi1 + 1] - table[bj1 + 1, bi0] + table[bj0, bi0]
    return np.asarray(count > 0)
