"""The compiled segment reader's quick refusal agrees with reading every region."""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from navchat.planner.kernels.segments import enters
from navchat.planner.regions import Region
from navchat.planner.seglabels import pack, segment_letters

# bit 0: an L-shaped town (concave, so a segment can leave and re-enter it); bit 1: a
# point place's disk of 400 m; bit 2: a square with a hole (a segment can cross the hole)
_L = shapely.Polygon([(0.0, 0.0), (0.04, 0.0), (0.04, 0.015), (0.015, 0.015), (0.015, 0.04),
                      (0.0, 0.04)])  # fmt: skip
_RING = shapely.Polygon(
    [(0.05, 0.05), (0.09, 0.05), (0.09, 0.09), (0.05, 0.09)],
    [[(0.06, 0.06), (0.08, 0.06), (0.08, 0.08), (0.06, 0.08)]],
)
REGIONS = [
    [Region(_L, 0.02, 0.02, 50.0, ("t", 0, 50.0, 0.0))],
    [Region(None, 0.03, 0.07, 400.0, ("t", 1, 400.0, 0.0))],
    [Region(_RING, 0.07, 0.07, 50.0, ("t", 2, 50.0, 0.0))],
]
PACKED = pack(REGIONS)
_OUTSIDE = st.sampled_from([(-0.01, -0.01), (0.1, 0.1), (0.03, 0.03), (0.07, 0.07),
                            (-0.01, 0.05), (0.1, 0.0), (0.045, 0.02), (0.02, 0.1)])  # fmt: skip


@settings(max_examples=300, deadline=None, derandomize=True)
@given(a=_OUTSIDE, b=_OUTSIDE, jitter=st.floats(-0.004, 0.004), bits=st.integers(1, 7))
def test_a_segment_enters_a_place_exactly_when_its_letters_say_so(
    a: tuple[float, float], b: tuple[float, float], jitter: float, bits: int
) -> None:
    (ax, ay), (bx, by) = a, (b[0] + jitter, b[1] - jitter)
    assert not any(r.contains(np.array([y]), np.array([x]))[0]
                   for g in REGIONS for r in g for x, y in (a, (bx, by)))  # fmt: skip
    letters = segment_letters(PACKED, np.array([ay]), np.array([ax]), np.array([by]),
                              np.array([bx]), np.array([0]), np.array([0]))[0]  # fmt: skip
    expected = any(m & bits for m in letters)
    got = enters(ax, ay, bx, by, bits, *PACKED.arrays(), np.empty(4096))
    assert bool(got) == expected, (a, (bx, by), bits, letters)


def test_a_segment_into_the_hole_of_a_ring_crosses_the_ring() -> None:
    letters = segment_letters(PACKED, np.array([0.07]), np.array([0.04]), np.array([0.07]),
                              np.array([0.07]), np.array([0]), np.array([0]))[0]  # fmt: skip
    assert letters == [0, 4, 0]
    assert enters(0.04, 0.07, 0.07, 0.07, 4, *PACKED.arrays(), np.empty(4096))
    assert not enters(0.04, 0.07, 0.07, 0.07, 3, *PACKED.arrays(), np.empty(4096))


def test_a_segment_reads_every_one_of_many_small_places_it_crosses() -> None:
    # 'avoid every school': hundreds of disks, packed by longitude and read only where a
    # segment's longitudes can meet them; a wide town among them spans many of their runs
    rng = np.random.default_rng(3)
    lon, lat = rng.uniform(0.0, 0.3, 400), rng.uniform(0.0, 0.3, 400)
    small = [Region(None, float(y), float(x), 300.0, ("d", k, 300.0, 0.0))
             for k, (x, y) in enumerate(zip(lon, lat, strict=True))]  # fmt: skip
    town = Region(shapely.box(0.1, 0.05, 0.25, 0.08), 0.065, 0.175, 50.0, ("t", 0, 50.0, 0.0))
    regions = [small[:200], [*small[200:], town]]
    packed = pack(regions)
    for _ in range(60):
        (ax, bx), (ay, by) = rng.uniform(0.0, 0.3, 2), rng.uniform(0.0, 0.3, 2)
        letters = segment_letters(packed, np.array([ay]), np.array([ax]), np.array([by]),
                                  np.array([bx]), np.array([0]), np.array([0]))[0]  # fmt: skip
        read = 0
        for m in letters:
            read |= m
        t = np.linspace(0.0, 1.0, 4001)[1:-1]
        px, py = ax + t * (bx - ax), ay + t * (by - ay)
        seen = 0
        for b, group in enumerate(regions):
            if any(r.contains(py, px).any() for r in group):
                seen |= 1 << b
        assert seen & ~read == 0, ((ax, ay), (bx, by), letters)
