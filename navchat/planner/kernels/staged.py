"""Where the letters of each crossing entry move a DFA state on to."""

from __future__ import annotations

import numpy as np

from navchat.planner.kernels.compiled import kernel

__all__ = ["next_states"]


@kernel("i8[::1](i8, i8[::1], i8[::1], i8[::1], i8[::1], i8[:, ::1], b1[::1])")
def next_states(q, entry, ptr, length, flat, delta, live):
    """For each crossing entry, the live state its letters move ``q`` on to (-1: none)."""
    out = np.full(entry.shape[0], -1, np.int64)
    for k in range(entry.shape[0]):
        q2 = q
        for i in range(length[k]):
            q2 = delta[q2, flat[ptr[k] + i]]
        if q2 != q and live[q2]:
            out[k] = q2
    return out
