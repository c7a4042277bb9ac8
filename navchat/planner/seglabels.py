"""Letters along straight segments, compiled: regions packed as arrays for numba.

:func:`navchat.planner.labels.segment_sequences` reads a segment's letters
with shapely, one call per region and a Python loop per segment; thinning
asks this for every pair of waypoints of a route (tens of thousands of
segments), so this module does the same reading in numba: the parameters
where a segment meets a region's boundary (ring edges of polygons, the circle
of disks) cut it into stretches, and the midpoint of each stretch is
labelled (even-odd rule over the rings, or distance to the disk's centre).
Ends take the letters the caller gives (the shapely point labels), so both
readings agree on the waypoints themselves.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np
from numpy.typing import NDArray

from navchat.planner.greatcircle import distance_m
from navchat.planner.regions import Region

__all__ = ["Packed", "pack", "segment_letters", "shortest_shortcuts"]

_DEG_M = np.pi / 180.0 * 6_371_008.8
_CAP = 48  # letters kept per segment; longer sequences are marked (never in practice)
_EPS = 1e-12  # degrees: closer than this to a ring's edge is on it


@dataclass(frozen=True, eq=False)
class Packed:
    """Regions as flat arrays.

    ``box[r]`` is ``(minlon, minlat, maxlon, maxlat)``, ``bit[r]`` the letter
    bit, ``kind[r]`` 0 for a polygon (rings ``ring_ptr[r]:ring_ptr[r+1]``
    into ``ring_start``, coordinates ``x, y``) or 1 for a disk (centre
    ``cx, cy`` in degrees, radius ``rad`` in metres).
    """

    box: NDArray[np.float64]
    bit: NDArray[np.int64]
    kind: NDArray[np.int64]
    ring_ptr: NDArray[np.int64]
    ring_start: NDArray[np.int64]
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    cx: NDArray[np.float64]
    cy: NDArray[np.float64]
    rad: NDArray[np.float64]

    def arrays(self) -> tuple[NDArray[np.float64] | NDArray[np.int64], ...]:
        """The arrays in the kernels' argument order."""
        return (self.box, self.bit, self.kind, self.ring_ptr, self.ring_start, self.x, self.y,
                self.cx, self.cy, self.rad)  # fmt: skip


def pack(regions: Sequence[Sequence[Region]]) -> Packed:
    """Pack ``regions[i]`` (bit ``i``) into flat arrays."""
    box, bit, kind, ring_ptr, ring_start = [], [], [], [0], [0]
    xs: list[NDArray[np.float64]] = []
    ys: list[NDArray[np.float64]] = []
    cx, cy, rad = [], [], []
    n_xy = 0
    for b, group in enumerate(regions):
        for reg in group:
            box.append(reg.bounds())
            bit.append(b)
            cx.append(reg.lon)
            cy.append(reg.lat)
            rad.append(reg.radius_m)
            if reg.polygon is None:
                kind.append(1)
            else:
                kind.append(0)
                for xy in reg.rings:
                    xs.append(xy[:, 0])
                    ys.append(xy[:, 1])
                    n_xy += xy.shape[0]
                    ring_start.append(n_xy)
            ring_ptr.append(len(ring_start) - 1)
    return Packed(
        box=np.asarray(box, np.float64).reshape(-1, 4),
        bit=np.asarray(bit, np.int64),
        kind=np.asarray(kind, np.int64),
        ring_ptr=np.asarray(ring_ptr, np.int64),
        ring_start=np.asarray(ring_start, np.int64),
        x=np.concatenate(xs) if xs else np.zeros(0),
        y=np.concatenate(ys) if ys else np.zeros(0),
        cx=np.asarray(cx, np.float64),
        cy=np.asarray(cy, np.float64),
        rad=np.asarray(rad, np.float64),
    )


@numba.njit(cache=True, inline="always")
def _inside(px, py, r, kind, ring_ptr, ring_start, x, y, cx, cy, rad):
    if kind[r] == 1:
        c = np.cos(np.radians(cy[r])) * 111_195.0
        dx, dy = (px - cx[r]) * c, (py - cy[r]) * 111_195.0
        return dx * dx + dy * dy <= rad[r] * rad[r]
    odd = False
    for k in range(ring_ptr[r], ring_ptr[r + 1]):
        s, e = ring_start[k], ring_start[k + 1]
        for i in range(s, e - 1):
            x1, y1, x2, y2 = x[i], y[i], x[i + 1], y[i + 1]
            # on the boundary counts as inside, as shapely's intersects reads it
            ex, ey = x2 - x1, y2 - y1
            cross = (px - x1) * ey - (py - y1) * ex
            if abs(cross) <= _EPS * (abs(ex) + abs(ey)):
                dot = (px - x1) * ex + (py - y1) * ey
                if -_EPS <= dot <= ex * ex + ey * ey + _EPS:
                    return True
            if (y1 > py) != (y2 > py):
                xc = x1 + (py - y1) * (x2 - x1) / (y2 - y1)
                if px < xc:
                    odd = not odd
    return odd


@numba.njit(cache=True)
def _cuts(ax, ay, bx, by, r, kind, ring_ptr, ring_start, x, y, cx, cy, rad, out, n):
    dx, dy = bx - ax, by - ay
    if kind[r] == 1:
        c = np.cos(np.radians(cy[r])) * 111_195.0
        px, py = (ax - cx[r]) * c, (ay - cy[r]) * 111_195.0
        qx, qy = dx * c, dy * 111_195.0
        qa = qx * qx + qy * qy
        if qa == 0.0:
            return n
        qb = 2 * (px * qx + py * qy)
        qc = px * px + py * py - rad[r] * rad[r]
        disc = qb * qb - 4 * qa * qc
        if disc > 0:
            s = np.sqrt(disc)
            for t in ((-qb - s) / (2 * qa), (-qb + s) / (2 * qa)):
                if 0.0 < t < 1.0 and n < out.shape[0]:
                    out[n] = t
                    n += 1
        return n
    if dx == 0.0 and dy == 0.0:
        return n  # a point: its one stretch is labelled at the point
    for k in range(ring_ptr[r], ring_ptr[r + 1]):
        s, e = ring_start[k], ring_start[k + 1]
        for i in range(s, e - 1):
            ex, ey = x[i + 1] - x[i], y[i + 1] - y[i]
            den = dx * ey - dy * ex
            wx, wy = x[i] - ax, y[i] - ay
            if den == 0.0:
                # parallel; along the boundary, its ends start and stop the stretch on it
                if abs(wx * dy - wy * dx) <= _EPS * (abs(dx) + abs(dy)):
                    nn = dx * dx + dy * dy
                    for t in (
                        (wx * dx + wy * dy) / nn,
                        ((x[i + 1] - ax) * dx + (y[i + 1] - ay) * dy) / nn,
                    ):
                        if 0.0 < t < 1.0 and n < out.shape[0]:
                            out[n] = t
                            n += 1
                continue
            t = (wx * ey - wy * ex) / den
            u = (wx * dy - wy * dx) / den
            if 0.0 < t < 1.0 and 0.0 <= u <= 1.0 and n < out.shape[0]:
                out[n] = t
                n += 1
    return n


@numba.njit(cache=True)
def _letters_one(ax, ay, bx, by, first, last, box, bit, kind, ring_ptr, ring_start, x, y,
                 cx, cy, rad, seq, cuts, near):  # fmt: skip
    """Collapsed letters of one segment into ``seq``; returns the count (-1: too many).

    ``seq``, ``cuts`` and ``near`` (one flag per region) are scratch buffers:
    the search kernels call this for every edge they relax.
    """
    lo_x, hi_x = min(ax, bx), max(ax, bx)
    lo_y, hi_y = min(ay, by), max(ay, by)
    n = 0
    any_near = False
    for r in range(box.shape[0]):
        near[r] = (
            box[r, 0] <= hi_x and box[r, 2] >= lo_x and box[r, 1] <= hi_y and box[r, 3] >= lo_y
        )
        if near[r]:
            any_near = True
            n = _cuts(ax, ay, bx, by, r, kind, ring_ptr, ring_start, x, y, cx, cy, rad, cuts, n)
    seq[0] = first
    m = 1
    if not any_near:  # no region near: the one stretch reads the empty letter
        for letter in (0, last):
            if letter != seq[m - 1]:
                seq[m] = letter
                m += 1
        return m
    if n > 1:
        cuts[:n].sort()
    prev = 0.0
    for k in range(n + 1):
        t = cuts[k] if k < n else 1.0
        if t - prev > 1e-12:
            mid = 0.5 * (prev + t)
            px, py = ax + mid * (bx - ax), ay + mid * (by - ay)
            letter = 0
            for r in range(box.shape[0]):
                if (
                    near[r]
                    and (letter >> bit[r]) & 1 == 0
                    and _inside(px, py, r, kind, ring_ptr, ring_start, x, y, cx, cy, rad)
                ):
                    letter |= 1 << bit[r]
            if letter != seq[m - 1]:
                if m >= seq.shape[0]:
                    return -1
                seq[m] = letter
                m += 1
        prev = t
    if last != seq[m - 1]:
        if m >= seq.shape[0]:
            return -1
        seq[m] = last
        m += 1
    return m


@numba.njit(cache=True)
def _letters_many(ax, ay, bx, by, first, last, box, bit, kind, ring_ptr, ring_start, x, y,
                  cx, cy, rad):  # fmt: skip
    n = ax.shape[0]
    out = np.zeros((n, _CAP), np.int64)
    count = np.zeros(n, np.int64)
    cuts = np.empty(4096)
    seq = np.empty(_CAP, np.int64)
    near = np.zeros(box.shape[0], np.bool_)
    for s in range(n):
        m = _letters_one(ax[s], ay[s], bx[s], by[s], first[s], last[s], box, bit, kind, ring_ptr,
                         ring_start, x, y, cx, cy, rad, seq, cuts, near)  # fmt: skip
        count[s] = m
        for k in range(max(m, 0)):
            out[s, k] = seq[k]
    return out, count


def segment_letters(
    packed: Packed,
    a_lat: NDArray[np.float64],
    a_lon: NDArray[np.float64],
    b_lat: NDArray[np.float64],
    b_lon: NDArray[np.float64],
    first: NDArray[np.integer],
    last: NDArray[np.integer],
) -> list[list[int]]:
    """The collapsed letter sequence along each segment, ends given by ``first``/``last``.

    Raises
    ------
    ValueError
        When a segment changes letters more than the kernel keeps (48 times).
    """
    out, count = _letters_many(
        np.asarray(a_lon, np.float64), np.asarray(a_lat, np.float64),
        np.asarray(b_lon, np.float64), np.asarray(b_lat, np.float64),
        np.asarray(first, np.int64), np.asarray(last, np.int64), *packed.arrays(),
    )  # fmt: skip
    if (count < 0).any():
        msg = "a segment changes letters more often than the kernel keeps"
        raise ValueError(msg)
    return [out[k, : count[k]].tolist() for k in range(len(count))]


@numba.njit(cache=True)
def _valid(i, j, lon, lat, node, route, a, b, box, bit, kind, ring_ptr, ring_start, x, y,
           cx, cy, rad, seq, cuts, near):  # fmt: skip
    """Whether the straight segment ``i → j`` reads ``route[a[i] : b[j - 1] + 1]``."""
    m = _letters_one(lon[i], lat[i], lon[j], lat[j], node[i], node[j], box, bit, kind, ring_ptr,
                     ring_start, x, y, cx, cy, rad, seq, cuts, near)  # fmt: skip
    lo, hi = a[i], b[j - 1]
    if m != hi - lo + 1:
        return False
    for k in range(m):  # noqa: SIM110 (numba compiles loops, not generators)
        if seq[k] != route[lo + k]:
            return False
    return True


@numba.njit(cache=True)
def shortest_shortcuts(lon, lat, node, route, a, b, box, bit, kind, ring_ptr, ring_start, x, y,
                       cx, cy, rad):  # fmt: skip
    """Shortest chain ``0 → n`` over the segments that read the same letters as the path.

    Dynamic programming over the points in order; a segment is labelled only
    when it would improve the best length found so far for its end.
    """
    n = lon.shape[0]
    rlat, rlon = np.radians(lat), np.radians(lon)
    best = np.full(n, np.inf)
    hops = np.zeros(n, np.int64)
    pred = np.full(n, -1, np.int64)
    best[0] = 0.0
    seq = np.empty(_CAP, np.int64)
    cuts = np.empty(4096)
    near = np.zeros(box.shape[0], np.bool_)
    for j in range(1, n):
        for i in range(j):
            d = best[i] + distance_m(rlat[i], rlon[i], rlat[j], rlon[j])
            better = d < best[j] - 1e-9 or (abs(d - best[j]) <= 1e-9 and hops[i] + 1 < hops[j])
            if not better:
                continue
            if i == j - 1 or _valid(i, j, lon, lat, node, route, a, b, box, bit, kind, ring_ptr,
                                    ring_start, x, y, cx, cy, rad, seq, cuts, near):  # fmt: skip
                best[j], hops[j], pred[j] = d, hops[i] + 1, i
    return pred
