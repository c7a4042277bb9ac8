"""The paper's Figure 7: planning time against the number of candidates for "the state forest".

"go to Boston and go through the state forest on the way" is translated
once; "Boston" is grounded to its one city, "the state forest" to its ``k``
nearest-first best candidates for ``k = 1 … 10``; every planner plans each
(and the plan is checked, as always). The paper plots planning time against
``k``: more candidates, a larger filtered environment, more time; the route
can only get shorter, since every added forest is one more way to satisfy
the formula.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from navchat.maps.hmap import Feature, haversine_m

if TYPE_CHECKING:
    from navchat.api import Navigator

__all__ = ["COMMAND", "Figure7Row", "draw_figure7", "run_figure7"]

COMMAND = "go to Boston and go through the state forest on the way"


@dataclass(frozen=True)
class Figure7Row:
    """One planner with ``k`` state-forest candidates."""

    planner: str
    k: int
    seconds: float
    length_m: float
    forest: str


def run_figure7(
    nav: Navigator,
    planners: Sequence[str],
    ks: Sequence[int] = tuple(range(1, 11)),
    advance: Callable[[int], None] | None = None,
    command: str = COMMAND,
) -> tuple[str, list[Figure7Row]]:
    """Plan ``command`` (:data:`COMMAND`) for every planner and ``k``; return formula and rows.

    The proposition whose expression mentions a forest gets ``k`` candidates,
    every other one its best.

    Raises
    ------
    NavChatError
        When the command cannot be translated or grounded on ``nav``'s map.
    """
    translation = nav.translate(command)
    forest = next(p for p, e in translation.propositions.items() if "forest" in e.lower())
    rows = []
    for k in ks:
        groundings = {
            p: nav.ground(e, k=k if p == forest else 1) for p, e in translation.propositions.items()
        }
        for planner in planners:
            t0 = time.perf_counter()
            plan = nav.plan_grounded(translation, groundings, planner=planner)
            seconds = time.perf_counter() - t0
            through = _through(plan.waypoints, groundings[forest].features, forest)
            rows.append(Figure7Row(planner, k, seconds, plan.length_m, through))
            if advance:
                advance(1)
    return translation.lifted, rows


def _through(waypoints: Sequence[Any], forests: Sequence[Feature], letter: str) -> str:
    """The candidate forest nearest the first waypoint where ``letter`` holds."""
    for w in waypoints:
        if letter in w.labels:
            d = [float(haversine_m(w.lat, w.lon, f.lat, f.lon)) for f in forests]
            return forests[d.index(min(d))].name
    return ""


def draw_figure7(rows: Sequence[Figure7Row], out: str | Path, title: str = COMMAND) -> Path:
    """Planning time and flown length against ``k``, one line per planner, as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_t, ax_l) = plt.subplots(1, 2, figsize=(10, 4), dpi=110)
    for planner in dict.fromkeys(r.planner for r in rows):
        mine = sorted((r for r in rows if r.planner == planner), key=lambda r: r.k)
        ks = [r.k for r in mine]
        ax_t.plot(ks, [r.seconds for r in mine], marker="o", label=planner)
        ax_l.plot(ks, [r.length_m / 1000 for r in mine], marker="o", label=planner)
    ax_t.set(xlabel="candidates for 'the state forest' (k)", ylabel="planning time (s)")
    ax_l.set(xlabel="candidates for 'the state forest' (k)", ylabel="flown length (km)")
    for ax in (ax_t, ax_l):
        ax.grid(alpha=0.3)
        ax.set_xticks(sorted({r.k for r in rows}))
        ax.legend()
    fig.suptitle(f'"{title}" (providence-80km)', fontsize=10)
    fig.tight_layout()
    path = Path(out)
    fig.savefig(path)
    plt.close(fig)
    return path
