"""Nearest landmarks without the Ball Tree agree with the Ball Tree."""

from __future__ import annotations

import numpy as np
from planner_toy import toy_map, unit

from navchat.planner.nearby import nearest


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
