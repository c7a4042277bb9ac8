"""The twin's OSM elements in memory, before :mod:`navchat.maps.twin.generate` writes them."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from navchat.maps.twin.places import TwinWorld

__all__ = ["ElementBuilder", "TwinPlan"]


@dataclass
class TwinPlan:
    """The twin's elements before writing, in lon/lat (what the .pbf will hold).

    ``nodes`` are ``(lon, lat, tags or None)``; ``ways`` are ``(node indices,
    tags or None)`` and ``relations`` ``(members, tags)`` with members
    ``(type, index, role)`` into the node/way lists. ``cities`` lists
    ``(name, lat, lon)`` of each city's admin centre.
    """

    radius_km: float
    seed: int
    nodes: list[tuple[float, float, dict[str, str] | None]] = field(default_factory=list)
    ways: list[tuple[list[int], dict[str, str] | None]] = field(default_factory=list)
    relations: list[tuple[list[tuple[str, int, str]], dict[str, str]]] = field(default_factory=list)
    cities: list[tuple[str, float, float]] = field(default_factory=list)
    counts: dict[str, int] = field(
        default_factory=lambda: {"landmark": 0, "neighbourhood": 0, "city": 0}
    )


class ElementBuilder:
    """Collects elements; coordinates come in metres and are stored as lon/lat."""

    def __init__(self, plan: TwinPlan, world: TwinWorld) -> None:
        self.plan = plan
        self.proj = world.proj
        lon, lat = self.proj.inverse(np.array([0.0, 1.0]), np.array([0.0, 1.0]))
        self._lon0, self._lat0 = float(lon[0]), float(lat[0])
        self._dlon, self._dlat = float(lon[1] - lon[0]), float(lat[1] - lat[0])

    def node(self, x: float, y: float, tags: dict[str, str] | None = None) -> int:
        """Add a node at ``(x, y)`` metres; its index."""
        lon, lat = self._lon0 + x * self._dlon, self._lat0 + y * self._dlat
        self.plan.nodes.append((lon, lat, tags))
        return len(self.plan.nodes) - 1

    def way(self, coords: np.ndarray, tags: dict[str, str] | None, closed: bool) -> int:
        """Add a way through ``coords`` (metres), closed into a ring or not; its index."""
        lon, lat = self.proj.inverse(coords[:, 0], coords[:, 1])
        first = len(self.plan.nodes)
        self.plan.nodes.extend((float(a), float(b), None) for a, b in zip(lon, lat, strict=True))
        refs = list(range(first, len(self.plan.nodes)))
        self.plan.ways.append(([*refs, first] if closed else refs, tags))
        return len(self.plan.ways) - 1
