"""``nav-chat eval ground``: how often grounding picks what was meant.

Three tables:

- **typed names**: the towns (and villages) of a map as people type them
  (:func:`navchat.grounding.evalsets.perturbed_names`), top-1 accuracy per
  rule;
- **own names**: every built-in real extract's own neighbourhood and city
  names, top-1 accuracy per map;
- **categories**: category references ("the state forest", "a school"),
  judged by the OSM tags of what comes back (precision) and how many of the
  map's features of that kind are among the first ``k`` (recall).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from navchat.errors import NavChatError
from navchat.grounding.evalsets import NameCase, own_names, perturbed_names
from navchat.grounding.resolver import Resolver
from navchat.maps.hmap import HierarchicalMap

__all__ = ["CATEGORY_CASES", "AccuracyRow", "CategoryRow", "eval_categories", "eval_names"]

Tags = Mapping[str, str]


def _state_forest(t: Tags) -> bool:
    title = f"{t.get('protection_title', '')} {t.get('name', '')}".casefold()
    reserve = t.get("boundary") == "protected_area" or t.get("leisure") == "nature_reserve"
    return reserve and "state forest" in title


def _tag(key: str, *values: str) -> Callable[[Tags], bool]:
    return lambda t: t.get(key) in values


# (map, expression, k, the OSM tags of what it means)
CATEGORY_CASES: tuple[tuple[str, str, int, Callable[[Tags], bool]], ...] = (
    ("providence-80km", "the state forest", 20, _state_forest),
    ("providence-80km", "a school", 10, _tag("amenity", "school")),
    ("providence-80km", "the hospital", 10, _tag("amenity", "hospital")),
    ("providence-80km", "a college", 10, _tag("amenity", "college", "university")),
    ("providence-80km", "the university", 10, _tag("amenity", "university")),
    ("providence-80km", "the airport", 10, _tag("aeroway", "aerodrome")),
    ("providence-80km", "the train station", 10, _tag("railway", "station")),
    ("providence-80km", "the park", 10, _tag("leisure", "park")),
    ("providence-80km", "the fire station", 10, _tag("amenity", "fire_station")),
    ("providence-80km", "the library", 10, _tag("amenity", "library")),
    ("providence-80km", "the pond", 10, _tag("natural", "water")),
    ("providence-30km", "the state forest", 10, _state_forest),
    ("liechtenstein", "the castle", 10, _tag("historic", "castle")),
    ("liechtenstein", "the hospital", 5, _tag("amenity", "hospital")),
    ("liechtenstein", "a school", 10, _tag("amenity", "school")),
    ("monaco", "the museum", 5, _tag("tourism", "museum")),
    ("porto", "the hospital", 10, _tag("amenity", "hospital")),
)


@dataclass
class AccuracyRow:
    """Top-1 accuracy of one group of name cases."""

    dataset: str
    group: str
    n: int = 0
    right: int = 0
    ms: list[float] = field(default_factory=list)
    misses: list[tuple[str, str, str]] = field(default_factory=list)

    @property
    def accuracy(self) -> float:
        """Share of cases grounded first to the feature meant."""
        return self.right / self.n if self.n else float("nan")

    @property
    def mean_ms(self) -> float:
        """Mean grounding time per case."""
        return float(np.mean(self.ms)) if self.ms else float("nan")


@dataclass(frozen=True)
class CategoryRow:
    """One category reference: what came back, judged by its OSM tags."""

    map: str
    expression: str
    k: int
    returned: int
    of_kind: int
    on_map: int
    top5_of_kind: int
    approximate: bool

    @property
    def precision(self) -> float:
        """Share of the returned features tagged as the kind named."""
        return self.of_kind / self.returned if self.returned else float("nan")

    @property
    def recall(self) -> float:
        """Share of the map's features of that kind among the first k (capped at k)."""
        best = min(self.k, self.on_map)
        return self.of_kind / best if best else float("nan")


def _score(resolver: Resolver, cases: list[NameCase], row: AccuracyRow) -> None:
    for c in cases:
        t0 = time.perf_counter()
        try:
            f = resolver.ground(c.text).candidates[0].feature
            got, ok = f.name, (f.level, f.index) == (c.level, c.index)
        except NavChatError:
            got, ok = "(nothing)", False
        row.ms.append(1000 * (time.perf_counter() - t0))
        row.n += 1
        row.right += ok
        if not ok:
            row.misses.append((c.text, c.name, got))


def eval_names(
    maps: Mapping[str, HierarchicalMap],
    typed_on: str = "providence-80km",
    advance: Callable[[int], None] | None = None,
) -> list[AccuracyRow]:
    """Typed-name rows (per rule, on ``typed_on``) and own-name rows (one per map)."""
    rows: list[AccuracyRow] = []
    hmap = maps[typed_on]
    resolver = Resolver(hmap)
    for level in ("city", "neighbourhood"):
        by_rule: dict[str, list[NameCase]] = {}
        for c in perturbed_names(hmap, level=level, seed=0):
            by_rule.setdefault(c.rule, []).append(c)
        for rule, cases in sorted(by_rule.items()):
            row = AccuracyRow(f"typed {level} names ({typed_on})", rule)
            _score(resolver, cases, row)
            rows.append(row)
            if advance:
                advance(len(cases))
    for name, m in maps.items():
        if name.startswith("providence-"):
            continue
        row = AccuracyRow("own names", name)
        cases = own_names(m)
        _score(Resolver(m), cases, row)
        rows.append(row)
        if advance:
            advance(len(cases))
    return rows


def eval_categories(maps: Mapping[str, HierarchicalMap]) -> list[CategoryRow]:
    """One row per :data:`CATEGORY_CASES` entry whose map is given."""
    rows = []
    for name, text, k, means in CATEGORY_CASES:
        if name not in maps:
            continue
        hmap = maps[name]
        lm = hmap.landmarks
        on_map = sum(bool(lm.names[i]) and means(lm.tags[i]) for i in range(len(lm)))
        try:
            g = Resolver(hmap).ground(text, k=k)
        except NavChatError:
            rows.append(CategoryRow(name, text, k, 0, 0, on_map, 0, False))
            continue
        good = [means(c.feature.tags) for c in g.candidates]
        rows.append(
            CategoryRow(name, text, k, len(good), sum(good), on_map, sum(good[:5]), g.approximate)
        )
    return rows
