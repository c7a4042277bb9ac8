"""The first candidate corner whose route reads the same letters as the current one."""

from __future__ import annotations

import numpy as np

from navchat.planner.kernels.compiled import kernel
from navchat.planner.kernels.segments import CAP, PACKED, letters_one

__all__ = ["first_same"]


@kernel()
def _corner_letters(lon, lat, letter, k, e_lon, e_lat, e_mask, last, box, bit, kind, ring_ptr,
                    ring_start, x, y, cx, cy, rad, out, seq, cuts, near):  # fmt: skip
    """The collapsed letters from the previous corner through candidate ``k`` (to the next)."""
    m = letters_one(e_lon[0], e_lat[0], lon[k], lat[k], e_mask[0], letter[k], box, bit, kind,
                     ring_ptr, ring_start, x, y, cx, cy, rad, seq, cuts, near)  # fmt: skip
    if m < 0:
        return -1
    out[:m] = seq[:m]
    if last:
        return m
    m2 = letters_one(lon[k], lat[k], e_lon[1], e_lat[1], letter[k], e_mask[1], box, bit, kind,
                      ring_ptr, ring_start, x, y, cx, cy, rad, seq, cuts, near)  # fmt: skip
    if m2 < 0:
        return -1
    for i in range(1, m2):  # its first letter is the candidate's, the last one read above
        out[m] = seq[i]
        m += 1
    return m


@kernel(f"i8(f8[::1], f8[::1], i8[::1], f8[::1], f8[::1], i8[::1], b1, {PACKED})")
def first_same(lon, lat, letter, e_lon, e_lat, e_mask, last, box, bit, kind, ring_ptr,
                ring_start, x, y, cx, cy, rad):  # fmt: skip
    """The first candidate after the 0th whose route reads the 0th's letters (0 when none)."""
    seq = np.empty(CAP, np.int64)
    cuts = np.empty(4096)
    near = np.zeros(box.shape[0], np.bool_)
    want = np.empty(2 * CAP, np.int64)
    got = np.empty(2 * CAP, np.int64)
    n_want = _corner_letters(lon, lat, letter, 0, e_lon, e_lat, e_mask, last, box, bit, kind,
                             ring_ptr, ring_start, x, y, cx, cy, rad, want, seq, cuts,
                             near)  # fmt: skip
    if n_want < 0:
        return 0
    for k in range(1, lon.shape[0]):
        m = _corner_letters(lon, lat, letter, k, e_lon, e_lat, e_mask, last, box, bit, kind,
                            ring_ptr, ring_start, x, y, cx, cy, rad, got, seq, cuts,
                            near)  # fmt: skip
        if m != n_want:
            continue
        same = True
        for i in range(m):
            if got[i] != want[i]:
                same = False
                break
        if same:
            return k
    return 0
