"""``PlanOptions``: the knobs of one plan, checked once, shared by every face.

One frozen value replaces the keyword lists that the API, the planner and the
faces each used to repeat; a new option is added here once.

>>> opts = PlanOptions(planner="a-s", k=3)
>>> opts.planner, opts.accept_m
('a-s', 50.0)
>>> PlanOptions.of(opts, accept_m=80.0).accept_m
80.0
>>> PlanOptions(planner="fast")
Traceback (most recent call last):
...
navchat.errors.BadInputError: unknown planner 'fast'; choose one of exact, na-ns, na-s, a-s, a-ns
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from typing import Any

from navchat.errors import BadInputError, UnknownOptionError

__all__ = ["DEFAULT_CLEARANCE_M", "PLANNERS", "PlanOptions"]

#: Metres kept from forbidden places by default: a GPS error must not enter them.
DEFAULT_CLEARANCE_M = 25.0
#: ``exact`` (the product A*) and the paper's four configurations.
PLANNERS: tuple[str, ...] = ("exact", "na-ns", "na-s", "a-s", "a-ns")


@dataclass(frozen=True)
class PlanOptions:
    """How to plan one task.

    Attributes
    ----------
    start : str or (lat, lon), optional
        ``"LAT,LON"``, a place name or a pair; the map's centre by default.
    planner : str
        One of :data:`PLANNERS`.
    accept_m : float
        Radius around point features within which their proposition holds.
    thin : bool
        Keep only the waypoints needed for the same trace (default); False
        returns every landmark of the graph path.
    time_cap_s : float, optional
        Give up on a paper configuration after this many seconds.
    k : int
        Ground each referring expression to at most ``k`` features.
    threshold : float
        Minimum grounding similarity in [0, 1].
    clearance_m : float
        Metres the flight keeps from every place while the formula requires the
        robot to be outside it (0: none).
    strict : bool
        Refuse (``ApproximatePlaceError``) a grounding to a look-alike of the
        name said, instead of flying it with a warning.

    Raises
    ------
    BadInputError
        When an option is out of its range (checked on construction).
    """

    start: str | tuple[float, float] | None = None
    planner: str = "exact"
    accept_m: float = 50.0
    thin: bool = True
    time_cap_s: float | None = None
    k: int = 5
    threshold: float = 0.55
    clearance_m: float = DEFAULT_CLEARANCE_M
    strict: bool = False

    def __post_init__(self) -> None:
        if self.planner not in PLANNERS:
            msg = f"unknown planner {self.planner!r}; choose one of {', '.join(PLANNERS)}"
            raise BadInputError(msg)
        if not (isinstance(self.accept_m, int | float) and math.isfinite(self.accept_m)):
            msg = f"the accept radius must be a finite number of metres, not {self.accept_m!r}"
            raise BadInputError(msg)
        if self.accept_m <= 0:
            msg = f"the accept radius must be positive, not {self.accept_m}"
            raise BadInputError(msg)
        if isinstance(self.k, bool) or not isinstance(self.k, int) or self.k < 1:
            msg = f"k must be a whole number of candidates, at least 1, not {self.k!r}"
            raise BadInputError(msg)
        if not (isinstance(self.threshold, int | float) and 0.0 <= self.threshold <= 1.0):
            msg = f"the similarity threshold must lie in [0, 1], got {self.threshold!r}"
            raise BadInputError(msg)
        ok = isinstance(self.clearance_m, int | float) and not isinstance(self.clearance_m, bool)
        if not ok or not math.isfinite(self.clearance_m) or self.clearance_m < 0:
            msg = (
                f"the clearance must be a finite number of metres, zero or more, "
                f"not {self.clearance_m!r}"
            )
            raise BadInputError(msg)
        if self.time_cap_s is not None and not self.time_cap_s > 0:
            msg = f"the time cap must be a positive number of seconds, not {self.time_cap_s!r}"
            raise BadInputError(msg)

    @classmethod
    def of(
        cls, options: PlanOptions | Mapping[str, Any] | None = None, **overrides: Any
    ) -> PlanOptions:
        """``options`` (default: all defaults; a mapping: those fields) with some fields replaced.

        >>> PlanOptions.of({"k": 3}, planner="a-s").k
        3

        Raises
        ------
        UnknownOptionError
            For a keyword that is not an option (a ``TypeError`` too).
        BadInputError
            When a value is out of range, or ``options`` is neither options nor a mapping.
        """
        if isinstance(options, Mapping):
            overrides, options = {**options, **overrides}, None
        elif options is not None and not isinstance(options, PlanOptions):
            msg = f"options must be PlanOptions or a mapping of them, not {type(options).__name__}"
            raise BadInputError(msg)
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(overrides) - known)
        if unknown:
            close = difflib.get_close_matches(unknown[0], known, n=1)
            hint = f"; did you mean {close[0]}?" if close else ""
            msg = (
                f"unknown plan option(s) {', '.join(unknown)}{hint} "
                f"(known: {', '.join(sorted(known))})"
            )
            raise UnknownOptionError(msg)
        base = options if options is not None else cls()
        return replace(base, **overrides) if overrides else base
