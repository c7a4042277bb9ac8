"""Regions packed as flat arrays, and the letters along many segments at once.

:func:`navchat.planner.labels.segment_sequences` reads a segment's letters
with shapely, one call per region and a Python loop per segment; thinning
asks for every pair of waypoints of a route (tens of thousands of segments),
so the regions are packed here for the compiled reader
(:mod:`navchat.planner.kernels.segments`), which agrees with shapely on the
waypoints themselves.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navchat.planner.kernels.segments import letters_many
from navchat.planner.regions import Region

__all__ = ["Packed", "letter_arrays", "pack", "segment_letters"]


@dataclass(frozen=True, eq=False)
class Packed:
    """Regions as flat arrays.

    ``box[r]`` is ``(minlon, minlat, maxlon, maxlat, reach)``, the regions
    in order of ``minlon`` and ``reach`` the largest ``maxlon`` so far, so
    that a segment reads only the run of regions whose longitudes can meet
    its own (:func:`~navchat.planner.kernels.segments.lon_span`: "avoid every
    school" binds thousands of small places), ``bit[r]`` the letter bit,
    ``kind[r]`` 0 for a polygon (rings ``ring_ptr[r]:ring_ptr[r+1]``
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
    """Pack ``regions[i]`` (bit ``i``) into flat arrays (kept on the first region: a task's
    labelling, thinning, corner moves and searches each ask for them)."""
    lead = next((r for group in regions for r in group), None)
    if lead is None:
        return _pack(regions)
    key = tuple(tuple(r.key for r in group) for group in regions)
    packed: Packed = lead.packs.get(key, lambda: _pack(regions))
    return packed


def _finite(bounds: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
    """The bounds, or the whole plane when they are not numbers (always read, never skipped)."""
    if all(np.isfinite(bounds)):
        return bounds
    return (-np.inf, -np.inf, np.inf, np.inf)


def _pack(regions: Sequence[Sequence[Region]]) -> Packed:
    box, bit, kind, ring_ptr, ring_start = [], [], [], [0], [0]
    xs: list[NDArray[np.float64]] = []
    ys: list[NDArray[np.float64]] = []
    cx, cy, rad = [], [], []
    n_xy = 0
    members = [(b, reg, _finite(reg.bounds())) for b, group in enumerate(regions) for reg in group]
    members.sort(key=lambda m: m[2][0])  # stable: ties keep the regions' order
    for b, reg, reg_box in members:
        box.append(reg_box)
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
    bounds = np.asarray(box, np.float64).reshape(-1, 4)
    reach = np.maximum.accumulate(bounds[:, 2]) if len(bounds) else np.zeros(0)
    return Packed(
        box=np.ascontiguousarray(np.column_stack([bounds, reach])),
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


def letter_arrays(
    packed: Packed,
    a_lat: NDArray[np.float64],
    a_lon: NDArray[np.float64],
    b_lat: NDArray[np.float64],
    b_lon: NDArray[np.float64],
    first: NDArray[np.integer],
    last: NDArray[np.integer],
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """:func:`segment_letters` as arrays: row ``k`` holds segment ``k``'s ``count[k]`` letters.

    Raises
    ------
    ValueError
        When a segment changes letters more than the kernel keeps (48 times).
    """
    out, count = letters_many(
        np.ascontiguousarray(a_lon, np.float64), np.ascontiguousarray(a_lat, np.float64),
        np.ascontiguousarray(b_lon, np.float64), np.ascontiguousarray(b_lat, np.float64),
        np.ascontiguousarray(first, np.int64), np.ascontiguousarray(last, np.int64),
        *packed.arrays(),
    )  # fmt: skip
    if (count < 0).any():
        msg = "a segment changes letters more often than the kernel keeps"
        raise ValueError(msg)
    return out, count


def segment_letters(packed: Packed, *ends: NDArray[Any]) -> list[list[int]]:
    """The collapsed letter sequence along each segment, ends given by ``first``/``last``.

    ``ends`` are :func:`letter_arrays`'s ``a_lat, a_lon, b_lat, b_lon, first, last``.

    Raises
    ------
    ValueError
        When a segment changes letters more than the kernel keeps (48 times).
    """
    out, count = letter_arrays(packed, *ends)
    return [out[k, : count[k]].tolist() for k in range(len(count))]
