"""Nearest landmarks without the Ball Tree agree with the Ball Tree."""

from __future__ import annotations

import numpy as np
from planner_toy import toy_map, unit

from navchat.planner.nearby import nearest, nearest_many


def test_window_nearest_matches_the_ball_tree() -> None:
    m = toy_map(400, seed=7)
    lm = m.landmarks
    rng = np.random.default_rng(0)
    for x, y in rng.random((25, 2)) * 1.4 - 0.2:  # inside the map and beyond its edges
        lat, lon = unit(float(x), float(y))
        for k in (1, 16, 96):
            want, want_d = lm.nearest(lat, lon, k=k)
            got, got_d = nearest(lm, lat, lon, k)
            assert np.allclose(got_d, want_d, rtol=1e-6, atol=1e-3)
            assert set(got.tolist()) == set(want.tolist()) or np.isclose(got_d[-1], want_d[-1])


def test_the_corners_of_a_small_place_get_the_same_neighbours_from_one_window() -> None:
    # a school's outline: its corners huddle together and share one window
    m = toy_map(400, seed=7)
    lm = m.landmarks
    rng = np.random.default_rng(1)
    for x, y in rng.random((12, 2)) * 1.4 - 0.2:
        lat, lon = unit(float(x), float(y))
        lats = lat + rng.uniform(-0.004, 0.004, 9)
        lons = lon + rng.uniform(-0.004, 0.004, 9)
        for k in (1, 16, 500):
            got = nearest_many(lm, lats, lons, k)
            want = [nearest(lm, float(a), float(b), k)[0] for a, b in zip(lats, lons, strict=True)]
            assert [g.tolist() for g in got] == [w.tolist() for w in want]
