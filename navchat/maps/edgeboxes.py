"""The edges of a level whose boxes meet a query box: every edge compared, or a kept index.

Labelling a region first keeps the edges whose box meets the region's box:
four comparisons over the 770k edges of the 80 km map, 11 ms a region and a
tenth of a second for a command bound to Boston and eleven state forests.
A navigator that stays open (``Navigator.open`` warms it up) keeps a
:class:`BoxIndex` of the landmark level (:func:`box_index`, a fifth of a
second to make): the edges sorted by their boxes' west side, so that a query
reads only those whose west side lies within the widest narrow edge's width
west of the box, plus the widest 1 % (checked one by one, so that a long
edge never widens the range for all); a query takes 4 ms. A one-shot command
never makes it. The answer is the same either way: every edge whose box
meets the box, in ascending order.

>>> import numpy as np
>>> boxes = np.array([[0.0, 0.0, 1.0, 1.0], [2.0, 0.0, 3.0, 1.0], [0.5, 0.5, 2.5, 0.6]])
>>> index = BoxIndex(boxes)
>>> index.meeting(0.9, 0.0, 1.1, 1.0).tolist(), index.meeting(5.0, 0.0, 6.0, 1.0).tolist()
([0, 2], [])
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from navchat.maps.hmap import Level
from navchat.maps.indexes import edge_boxes

__all__ = ["BoxIndex", "box_index", "edges_meeting_box"]

_KEY = "maps.edge_box_index"
_WIDE = 0.99  # edges wider than this quantile of widths are checked one by one


def _meets(
    boxes: NDArray[np.float64], x0: float, y0: float, x1: float, y1: float
) -> NDArray[np.bool_]:
    return np.asarray(
        (boxes[:, 0] <= x1) & (boxes[:, 2] >= x0) & (boxes[:, 1] <= y1) & (boxes[:, 3] >= y0)
    )


class BoxIndex:
    """Boxes sorted by their west side, the widest kept apart.

    Parameters
    ----------
    boxes : ndarray of float64, shape (E, 4)
        ``(minx, miny, maxx, maxy)`` of every edge.
    """

    def __init__(self, boxes: NDArray[np.float64]) -> None:
        self._boxes = boxes
        width = boxes[:, 2] - boxes[:, 0]
        cut = float(np.quantile(width, _WIDE)) if len(width) else 0.0
        narrow = np.flatnonzero(width <= cut)
        self._order = narrow[np.argsort(boxes[narrow, 0], kind="stable")]
        self._west = np.ascontiguousarray(boxes[self._order, 0])
        self._wide = np.flatnonzero(width > cut)
        # a narrow box meeting [x0, x1] has its west side at x0 - cut or east of it; the
        # margin is far above rounding (1e-9 degrees, a millimetre)
        self._reach = cut + 1e-9

    def meeting(self, x0: float, y0: float, x1: float, y1: float) -> NDArray[np.int64]:
        """Indices (ascending) of the boxes that meet ``[x0, x1] × [y0, y1]``."""
        lo = int(np.searchsorted(self._west, x0 - self._reach, side="left"))
        hi = int(np.searchsorted(self._west, x1, side="right"))
        cand = np.concatenate([self._order[lo:hi], self._wide])
        hit = cand[_meets(self._boxes[cand], x0, y0, x1, y1)]
        return np.sort(hit).astype(np.int64)


def box_index(level: Level) -> BoxIndex:
    """The level's :class:`BoxIndex` of its edges' boxes (made once, then kept on it)."""
    return level.derived.get(_KEY, lambda: BoxIndex(edge_boxes(level)))


def edges_meeting_box(
    level: Level, x0: float, y0: float, x1: float, y1: float
) -> NDArray[np.int64]:
    """Edges of ``level`` (ascending) whose boxes meet ``[x0, x1] × [y0, y1]`` (lon/lat).

    By the level's :class:`BoxIndex` when it has one (:func:`box_index`),
    else by comparing every edge.
    """
    if _KEY in level.derived:
        return box_index(level).meeting(x0, y0, x1, y1)
    return np.flatnonzero(_meets(edge_boxes(level), x0, y0, x1, y1)).astype(np.int64)
