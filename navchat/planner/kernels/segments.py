"""Letters along straight segments, over regions packed as flat arrays.

A segment's letters: the parameters where it meets a region's boundary (ring
edges of polygons, the circle of disks) cut it into stretches, and the
midpoint of each stretch is labelled (even-odd rule over the rings, or
distance to the disk's centre). Ends take the letters the caller gives (the
shapely point labels), so the reading agrees with shapely's on the waypoints
themselves. :mod:`navchat.planner.seglabels` packs the regions and reads
segments with these; thinning, corner moves and the visibility search call
:func:`letters_one` for every segment they try.
"""

from __future__ import annotations

import numpy as np

from navchat.planner.kernels.compiled import kernel
from navchat.planner.kernels.greatcircle import arc_of_chord_m

__all__ = ["CAP", "PACKED", "enters", "letters_many", "letters_one", "shortest_shortcuts"]

CAP = 48  # letters kept per segment; longer sequences are marked (never in practice)
_EPS = 1e-12  # degrees: closer than this to a ring's edge is on it
# the packed regions' arrays (navchat.planner.seglabels.Packed.arrays), in numba's types
PACKED = (
    "f8[:, ::1], i8[::1], i8[::1], i8[::1], i8[::1], f8[::1], f8[::1], f8[::1], f8[::1], f8[::1]"
)


@kernel(inline=True)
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


@kernel()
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
    # a ring edge whose ends lie clearly on one side of the segment's line meets it nowhere:
    # one cross product a vertex rules out most edges before the two divisions (the margin,
    # far above rounding, keeps every edge the exact test below could accept)
    tol = 1e-11 * (abs(dx) + abs(dy))
    for k in range(ring_ptr[r], ring_ptr[r + 1]):
        s, e = ring_start[k], ring_start[k + 1]
        side = (x[s] - ax) * dy - (y[s] - ay) * dx
        for i in range(s, e - 1):
            side2 = (x[i + 1] - ax) * dy - (y[i + 1] - ay) * dx
            clear = (side > tol and side2 > tol) or (side < -tol and side2 < -tol)
            side = side2
            if clear:
                continue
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


@kernel(inline=True)
def _stretch(ax, ay, bx, by, cuts, n, k, prev):
    """The end ``t`` of stretch ``k`` (from ``prev``) among ``n`` sorted cuts, and its midpoint."""
    t = cuts[k] if k < n else 1.0
    mid = 0.5 * (prev + t)
    return t, ax + mid * (bx - ax), ay + mid * (by - ay)


@kernel(inline=True)
def _emit(letter, m, seq, want, lo, n_want):
    """Letter ``m`` read: kept in ``seq``, or, with ``n_want >= 0``, matched against
    ``want[lo + m]``. The next count, or -1 (``seq`` full, or not the letter wanted)."""
    if n_want < 0:
        if m >= seq.shape[0]:
            return -1
        seq[m] = letter
    elif m >= n_want or want[lo + m] != letter:
        return -1
    return m + 1


@kernel(inline=True)
def lon_span(box, lo_x, hi_x):
    """The run ``r0:r1`` of the packed regions whose longitudes can meet ``[lo_x, hi_x]``.

    The regions come in order of their least longitude (``box[:, 0]``) and
    ``box[:, 4]`` is the largest greatest longitude so far, so those before
    ``r0`` all end west of ``lo_x`` and those from ``r1`` on start east of ``hi_x``.
    """
    return np.searchsorted(box[:, 4], lo_x), np.searchsorted(box[:, 0], hi_x, side="right")


@kernel(inline=True)
def _read(ax, ay, bx, by, first, last, box, bit, kind, ring_ptr, ring_start, x, y, cx, cy, rad,
          seq, cuts, near, want, lo, n_want):  # fmt: skip
    """:func:`letters_one`, or (``n_want >= 0``) whether the letters are ``want[lo:lo + n_want]``:
    then the reading stops at the first letter that is not the one wanted, and before any
    stretch is labelled when the cuts are too few for that many letters."""
    lo_x, hi_x = min(ax, bx), max(ax, bx)
    lo_y, hi_y = min(ay, by), max(ay, by)
    n = 0
    any_near = False
    r0, r1 = lon_span(box, lo_x, hi_x)
    for r in range(r0, r1):
        near[r] = (
            box[r, 0] <= hi_x and box[r, 2] >= lo_x and box[r, 1] <= hi_y and box[r, 3] >= lo_y
        )
        if near[r]:
            any_near = True
            n = _cuts(ax, ay, bx, by, r, kind, ring_ptr, ring_start, x, y, cx, cy, rad, cuts, n)
    if n_want > n + 3 or n_want > seq.shape[0]:
        return -1  # n cuts make n + 1 stretches, between the two ends' letters
    m = _emit(first, 0, seq, want, lo, n_want)
    held = first
    if any_near and n > 1:
        cuts[:n].sort()
    prev = 0.0
    # no region near: the one stretch reads the empty letter
    for k in range(n + 1 if any_near else 1):
        t, px, py = _stretch(ax, ay, bx, by, cuts, n, k, prev)
        if t - prev > 1e-12 or not any_near:
            letter = 0
            for r in range(r0, r1):
                if (
                    near[r]
                    and (letter >> bit[r]) & 1 == 0
                    and _inside(px, py, r, kind, ring_ptr, ring_start, x, y, cx, cy, rad)
                ):
                    letter |= 1 << bit[r]
            if letter != held:
                m, held = _emit(letter, m, seq, want, lo, n_want), letter
                if m < 0:
                    return -1
        prev = t
    return _emit(last, m, seq, want, lo, n_want) if last != held else m


@kernel()
def letters_one(ax, ay, bx, by, first, last, box, bit, kind, ring_ptr, ring_start, x, y,
                 cx, cy, rad, seq, cuts, near):  # fmt: skip
    """Collapsed letters of one segment into ``seq``; returns the count (-1: too many).

    ``seq``, ``cuts`` and ``near`` (one flag per region) are scratch buffers:
    the search kernels call this for every edge they relax.
    """
    return _read(ax, ay, bx, by, first, last, box, bit, kind, ring_ptr, ring_start, x, y, cx, cy,
                 rad, seq, cuts, near, seq, 0, -1)  # fmt: skip


@kernel(f"b1(f8, f8, f8, f8, i8, {PACKED}, f8[::1])")
def enters(ax, ay, bx, by, bits, box, bit, kind, ring_ptr, ring_start, x, y, cx, cy, rad,
           cuts):  # fmt: skip
    """Whether the segment's inside (its ends aside) enters a region of one of ``bits``.

    The regions a letter of the trace never holds: a segment into one of them
    reads a letter the trace cannot match, and reading those regions alone
    costs a fraction of :func:`letters_one` over all of them (the stretches
    between one region's cuts are inside it or not throughout).
    """
    lo_x, hi_x = min(ax, bx), max(ax, bx)
    lo_y, hi_y = min(ay, by), max(ay, by)
    r0, r1 = lon_span(box, lo_x, hi_x)
    for r in range(r0, r1):
        if (bits >> bit[r]) & 1 == 0:
            continue
        if not (box[r, 0] <= hi_x and box[r, 2] >= lo_x and box[r, 1] <= hi_y
                and box[r, 3] >= lo_y):  # fmt: skip
            continue
        n = _cuts(ax, ay, bx, by, r, kind, ring_ptr, ring_start, x, y, cx, cy, rad, cuts, 0)
        if n > 1:
            cuts[:n].sort()
        prev = 0.0
        for k in range(n + 1):
            t, px, py = _stretch(ax, ay, bx, by, cuts, n, k, prev)
            if t - prev > 1e-12 and _inside(px, py, r, kind, ring_ptr, ring_start, x, y, cx, cy,
                                            rad):  # fmt: skip
                return True
            prev = t
    return False


@kernel(
    f"Tuple((i8[:, ::1], i8[::1]))(f8[::1], f8[::1], f8[::1], f8[::1], i8[::1], i8[::1], {PACKED})"
)
def letters_many(ax, ay, bx, by, first, last, box, bit, kind, ring_ptr, ring_start, x, y,
                  cx, cy, rad):  # fmt: skip
    n = ax.shape[0]
    out = np.zeros((n, CAP), np.int64)
    count = np.zeros(n, np.int64)
    cuts = np.empty(4096)
    seq = np.empty(CAP, np.int64)
    near = np.zeros(box.shape[0], np.bool_)
    for s in range(n):
        m = letters_one(ax[s], ay[s], bx[s], by[s], first[s], last[s], box, bit, kind, ring_ptr,
                         ring_start, x, y, cx, cy, rad, seq, cuts, near)  # fmt: skip
        count[s] = m
        for k in range(max(m, 0)):
            out[s, k] = seq[k]
    return out, count


@kernel()
def _valid(i, j, lon, lat, node, route, a, b, box, bit, kind, ring_ptr, ring_start, x, y,
           cx, cy, rad, seq, cuts, near):  # fmt: skip
    """Whether the straight segment ``i → j`` reads ``route[a[i] : b[j - 1] + 1]``."""
    lo, hi = a[i], b[j - 1]
    m = _read(lon[i], lat[i], lon[j], lat[j], node[i], node[j], box, bit, kind, ring_ptr,
              ring_start, x, y, cx, cy, rad, seq, cuts, near, route, lo, hi - lo + 1)  # fmt: skip
    return m == hi - lo + 1


@kernel(f"i8[::1](f8[::1], f8[::1], i8[::1], i8[::1], i8[::1], i8[::1], {PACKED})")
def shortest_shortcuts(lon, lat, node, route, a, b, box, bit, kind, ring_ptr, ring_start, x, y,
                       cx, cy, rad):  # fmt: skip
    """Shortest chain ``0 → n`` over the segments that read the same letters as the path.

    Dynamic programming over the points in order. For each end ``j`` the
    chains through the earlier points are taken shortest first (the earliest
    among equals) and their last segments read in that order: the first that
    reads the path's letters gives the shortest chain, and only those that tie
    with it are read after it (the fewest waypoints win). A segment is read
    only when its chain would be shorter than the one kept, as before, but
    the shortest come first, so a path winding round a place no longer reads
    every refused shortcut to its far corners.
    """
    n = lon.shape[0]
    rlat, rlon = np.radians(lat), np.radians(lon)
    best = np.full(n, np.inf)
    hops = np.zeros(n, np.int64)
    pred = np.full(n, -1, np.int64)
    best[0] = 0.0
    seq = np.empty(CAP, np.int64)
    cuts = np.empty(4096)
    near = np.zeros(box.shape[0], np.bool_)
    via = np.empty(n)
    cl = np.cos(rlat)
    ux, uy, uz = cl * np.cos(rlon), cl * np.sin(rlon), np.sin(rlat)
    for j in range(1, n):
        for i in range(j):
            c2 = (ux[i] - ux[j]) ** 2 + (uy[i] - uy[j]) ** 2 + (uz[i] - uz[j]) ** 2
            via[i] = best[i] + arc_of_chord_m(c2)
        while True:
            i = int(np.argmin(via[:j]))  # the shortest left, the earliest among equals
            d = via[i]
            if d > best[j] + 1e-9 or d == np.inf:
                break
            via[i] = np.inf
            better = d < best[j] - 1e-9 or hops[i] + 1 < hops[j]
            if not better:
                continue
            if i == j - 1 or _valid(i, j, lon, lat, node, route, a, b, box, bit, kind, ring_ptr,
                                    ring_start, x, y, cx, cy, rad, seq, cuts, near):  # fmt: skip
                best[j], hops[j], pred[j] = d, hops[i] + 1, i
    return pred
