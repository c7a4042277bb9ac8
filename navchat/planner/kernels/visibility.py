"""The visibility search's lazy A* over (candidate corner, trace position), and nearest goals.

:mod:`navchat.planner.visibility` chooses the candidates and the bounds; its
docstring says why the search is exact.
"""

from __future__ import annotations

import heapq

import numpy as np

from navchat.planner.kernels.compiled import kernel
from navchat.planner.kernels.greatcircle import arc_of_chord_m
from navchat.planner.kernels.segments import CAP, PACKED, enters, letters_one

__all__ = ["nearest_of", "visibility_search"]


@kernel(inline=True)
def _first_open(done, want, letter_j, base, t, nt):
    """The first position from ``t`` on where candidate ``j`` is still to settle (``nt``: none)."""
    for t2 in range(t, nt):
        if want[t2] == letter_j and not done[base + t2]:
            return t2
    return nt


@kernel(inline=True)
def _refused(ax, ay, bx, by, avoid, want, t, t_end, box, bit, kind, ring_ptr, ring_start, x, y,
             cx, cy, rad, cuts):  # fmt: skip
    """Whether a segment from position ``t`` is of no use, known without reading all its letters.

    It is when it enters a place of ``avoid`` (which the trace never enters:
    one the task forbids). And a segment of use ends at a position from
    ``t_end`` (:func:`_first_open`) on, so the letters ``want[t + 1:t_end]``
    lie inside it: it must enter a place of each bit one of them adds to the
    letter before; one it enters none of is refused. Each test reads those
    places alone, a fraction of :func:`letters_one`.
    """
    if avoid != 0 and enters(ax, ay, bx, by, avoid, box, bit, kind, ring_ptr, ring_start, x, y,
                             cx, cy, rad, cuts):  # fmt: skip
        return True
    for k in range(t, t_end - 1):
        new = want[k + 1] & ~want[k]
        if new != 0 and not enters(ax, ay, bx, by, new, box, bit, kind, ring_ptr, ring_start, x,
                                   y, cx, cy, rad, cuts):  # fmt: skip
            return True
    return False


@kernel(inline=True)
def _arc(u, i, j):
    """Metres between unit vectors ``u[i]`` and ``u[j]`` (every segment the search keys)."""
    dx, dy, dz = u[i, 0] - u[j, 0], u[i, 1] - u[j, 1], u[i, 2] - u[j, 2]
    return arc_of_chord_m(dx * dx + dy * dy + dz * dz)


@kernel()
def _push_segments(heap, s, g_s, u, px, py, letter, want, done, bound, h_stay, h_pass,
                   d_pass):  # fmt: skip
    """Push the segments from state ``s`` whose key is below the bound.

    A segment from position ``t`` is keyed by the bound of the positions it can
    reach: before the next place the trace enters (``h_stay``), or, only when it
    can pass through that place (its ends' distances to it, ``d_pass``, fit in
    its length), from there on (``h_pass``).
    """
    n, nt = u.shape[0], want.shape[0]
    i, t = s // nt, s % nt
    for j in range(1, n):  # the start is never entered again
        if j != i and _first_open(done, want, letter[j], j * nt, t, nt) < nt:
            hl = h_stay[j, t]
            if h_pass[j, t] < hl and d_pass[i, t] + d_pass[j, t] <= np.hypot(
                px[j] - px[i], py[j] - py[i]
            ):
                hl = h_pass[j, t]
            d = g_s + _arc(u, i, j)
            if d + hl < bound:
                heapq.heappush(heap, (d + hl, s, np.int64(j)))


@kernel(inline=True)
def _unit(rlat, rlon):
    u = np.empty((rlat.shape[0], 3))
    u[:, 0] = np.cos(rlat) * np.cos(rlon)
    u[:, 1] = np.cos(rlat) * np.sin(rlon)
    u[:, 2] = np.sin(rlat)
    return u


@kernel(inline=True)
def _never_held(want, bit):
    """The letter of every region bit that no letter of the trace ``want`` holds."""
    held = 0
    for t in range(want.shape[0]):
        held |= want[t]
    avoid = 0
    for r in range(bit.shape[0]):
        if (held >> bit[r]) & 1 == 0:
            avoid |= 1 << bit[r]
    return avoid


@kernel(inline=True)
def _reads(seq, m, want, t):
    """Whether ``seq[:m]`` are the trace's letters from position ``t`` on."""
    for k in range(m):  # noqa: SIM110 (numba compiles loops, not generators)
        if seq[k] != want[t + k]:
            return False
    return True


@kernel(inline=True)
def _chain(pred, s, nt):
    """The candidates from the start to state ``s``, the start left out."""
    out = []
    while s > 0:
        out.append(s // nt)
        s = pred[s]
    return np.asarray(out[::-1], np.int64)


@kernel(
    "i8[::1](f8[::1], f8[::1], f8[::1], f8[::1], i8[::1], i8[::1], f8, f8[:, ::1], f8[:, ::1], "
    f"f8[:, ::1], f8[:, ::1], i8, {PACKED})"
)
def visibility_search(lat, lon, px, py, letter, want, bound, h_stay, h_pass, d_pass, h_state,
                      budget, box, bit, kind, ring_ptr, ring_start, x, y, cx, cy, rad):  # fmt: skip
    """Lazy A* over (candidate, trace position); candidate 0 is the start. Returns the chain.

    The heap holds segments, not states: a segment is read only when it is the
    cheapest way left to reach a state, so most pairs of candidates are never read
    (:func:`_push_segments` keys them). A segment read is keyed again by the bound
    of the state it reached (``h_state``) before that state is settled. After
    ``budget`` readings the search gives up (an empty chain: keep the route).
    """
    n, nt = lat.shape[0], want.shape[0]
    rlat, rlon = np.radians(lat), np.radians(lon)
    u = _unit(rlat, rlon)
    g = np.full(n * nt, np.inf)
    pred = np.full(n * nt, -1, np.int64)
    done = np.zeros(n * nt, np.bool_)
    seq = np.empty(CAP, np.int64)
    cuts = np.empty(4096)
    near = np.zeros(box.shape[0], np.bool_)
    g[0] = 0.0
    done[0] = True
    # a segment into a place the trace never enters (one the task forbids) is refused
    # after reading those places alone (:func:`_refused`)
    avoid = _never_held(want, bit)
    heap = [(0.0, np.int64(0), np.int64(0))]
    heap.pop()
    s = np.int64(0)
    while True:
        if s % nt == nt - 1:
            break
        _push_segments(heap, s, g[s], u, px, py, letter, want, done, bound, h_stay, h_pass,
                       d_pass)  # fmt: skip
        s = np.int64(-1)
        while len(heap) > 0:
            key, a, jj = heapq.heappop(heap)
            if key >= bound:
                heap.clear()
                break
            ia, ta = a // nt, a % nt
            if jj < 0:  # a segment already read, keyed by the state it reaches
                s2 = -jj - 1
                if not done[s2]:
                    j = s2 // nt
                    done[s2] = True
                    g[s2] = g[a] + _arc(u, ia, j)
                    pred[s2] = a
                    s = s2
                    break
                continue
            j = int(jj)
            t_end = _first_open(done, want, letter[j], j * nt, ta, nt)
            if t_end == nt:
                continue  # every state this segment could reach is settled: no need to read it
            budget -= 1
            if budget < 0:
                return np.zeros(0, np.int64)
            if _refused(lon[ia], lat[ia], lon[j], lat[j], avoid, want, ta, t_end, box, bit, kind,
                        ring_ptr, ring_start, x, y, cx, cy, rad, cuts):  # fmt: skip
                continue
            m = letters_one(lon[ia], lat[ia], lon[j], lat[j], letter[ia], letter[j], box, bit,
                             kind, ring_ptr, ring_start, x, y, cx, cy, rad, seq, cuts,
                             near)  # fmt: skip
            if m <= 0 or ta + m > nt:
                continue
            s2 = j * nt + ta + m - 1
            if _reads(seq, m, want, ta) and not done[s2]:
                g2 = g[a] + _arc(u, ia, j)
                if g2 + h_state[j, ta + m - 1] > key + 1e-9:
                    if g2 + h_state[j, ta + m - 1] < bound:
                        heapq.heappush(heap, (g2 + h_state[j, ta + m - 1], a, -s2 - 1))
                    continue
                done[s2] = True
                g[s2] = g2
                pred[s2] = a
                s = s2
                break
        if s < 0:
            return np.zeros(0, np.int64)
    return _chain(pred, s, nt)


@kernel("f8[::1](f8[::1], f8[::1], i8[::1])")
def nearest_of(rlat, rlon, goal):
    out = np.zeros(rlat.shape[0])
    if goal.shape[0] == 0:
        return out
    # the nearest by chord through the sphere is the nearest by great circle: three
    # products a pair, then one arcsine a point (the haversine's, 2R asin(chord / 2))
    cl = np.cos(rlat)
    ux, uy, uz = cl * np.cos(rlon), cl * np.sin(rlon), np.sin(rlat)
    for k in range(rlat.shape[0]):
        best = np.inf
        for j in goal:
            c2 = (ux[k] - ux[j]) ** 2 + (uy[k] - uy[j]) ** 2 + (uz[k] - uz[j]) ** 2
            if c2 < best:
                best = c2
        out[k] = arc_of_chord_m(best)
    return out
