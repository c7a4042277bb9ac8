"""State derived from one map (graphs, name indexes, resolvers), kept on the map itself.

Parts that build something from a map (the planner's CSR graph, the grounding
resolver, a name index) store it in the map's :class:`DerivedState` instead of
a module-level cache, so that it lives and dies with the map and two maps
never share it.

>>> state = DerivedState()
>>> state.get("answer", lambda: 42)
42
>>> state.get("answer", lambda: 0)   # built once
42
>>> kept = KeptValues(2)
>>> [kept.get(k, lambda: k * k) for k in (3, 3, 4)], len(kept)
([9, 9, 16], 2)
>>> kept.get(5, lambda: 25), len(kept)   # full: the old values go
(25, 1)
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any, Generic, TypeVar

__all__ = ["DerivedState", "KeptValues"]

T = TypeVar("T")
K = TypeVar("K")
V = TypeVar("V")


class DerivedState:
    """A per-map store of derived values, each built once on first use (thread safe)."""

    def __init__(self) -> None:
        self._values: dict[str, Any] = {}
        self._lock = threading.RLock()

    def get(self, key: str, make: Callable[[], T]) -> T:
        """The value under ``key``, built by ``make()`` the first time it is asked for."""
        try:
            value: T = self._values[key]
            return value
        except KeyError:
            pass
        with self._lock:
            if key not in self._values:
                self._values[key] = make()
            value = self._values[key]
            return value

    def put(self, key: str, value: Any) -> None:
        """Keep ``value`` under ``key`` (what a bundle stored, so it is never built here)."""
        with self._lock:
            self._values[key] = value

    def names(self) -> list[str]:
        """The keys of what was built or kept so far, sorted."""
        return sorted(self._values)

    def __contains__(self, key: str) -> bool:
        return key in self._values

    def __repr__(self) -> str:
        return f"DerivedState({sorted(self._values)})"


class KeptValues(Generic[K, V]):
    """Values built once per key and kept, at most ``limit`` of them.

    When full, all are let go and the next asks refill it: what a long session
    asked for long ago goes, without the bookkeeping of an LRU order.

    Parameters
    ----------
    limit : int
        The most values kept.
    """

    def __init__(self, limit: int) -> None:
        self.limit = limit
        self._values: dict[K, V] = {}

    def get(self, key: K, make: Callable[[], V]) -> V:
        """The value under ``key``, built by ``make()`` unless it is kept."""
        try:
            return self._values[key]
        except KeyError:
            pass
        if len(self._values) >= self.limit:
            self._values.clear()
        value = self._values[key] = make()
        return value

    def __len__(self) -> int:
        return len(self._values)
