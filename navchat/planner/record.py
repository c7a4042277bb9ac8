"""The plan value type and its JSON record (docs/contract.md, "The plan record").

Files and pictures made from a plan are :mod:`navchat.output`'s.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = ["Plan", "Waypoint"]


@dataclass(frozen=True)
class Waypoint:
    """One landmark the robot flies to."""

    lat: float
    lon: float
    name: str
    osm_type: str
    osm_id: int
    level: str
    labels: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        """The waypoint object of the plan record."""
        return {
            "lat": self.lat,
            "lon": self.lon,
            "name": self.name,
            "osm_type": self.osm_type,
            "osm_id": self.osm_id,
            "level": self.level,
            "labels": list(self.labels),
        }


@dataclass(frozen=True)
class Plan:
    """A checked plan: waypoints from the start that satisfy the formula.

    Attributes
    ----------
    lifted : str
        The lifted formula (canonical text).
    propositions : dict
        ``{prop: {"expression", "level", "features": [...]}}``.
    start : (lat, lon)
    waypoints : tuple of Waypoint
    length_m : float
        Great-circle length of start → waypoints.
    accept_radius_m : float
    planner : str
    stats : dict
        ``states``, ``expanded``, ``bellman_backups``; ``path_nodes`` and
        ``graph_length_m`` (the graph path before waypoint thinning) and
        ``thin_fallback`` (1 when the thinned route failed the check and the
        graph path was used instead).
    timing_s : dict
        ``translate``, ``ground``, ``plan``, ``total``.
    explanation : str
    trace : tuple of tuple of str
        The checked trace (label sets along the flight, collapsed): the proof.
    utterance : str or None
    areas : tuple of dict
        The places to keep out of (``role: avoid``) or stay within
        (``role: stay_within``) for the whole task, with their shapes
        (:mod:`navchat.planner.areas`); what a geofence is made of.
    clearance_m : float
        Metres the route was planned and checked to keep from every place
        while the formula forbids it.
    min_clearance_m : float or None
        The smallest such distance the checker measured along the flight
        (None when the formula forbids no place along it).
    reading : dict or None
        How the command was read: ``words``, ``confidence`` (the reading's
        share of the translator's n-best probability) and ``source``.
    """

    lifted: str
    propositions: dict[str, dict[str, Any]]
    start: tuple[float, float]
    waypoints: tuple[Waypoint, ...]
    length_m: float
    accept_radius_m: float
    planner: str
    stats: dict[str, float]
    timing_s: dict[str, float]
    explanation: str
    trace: tuple[tuple[str, ...], ...] = ()
    utterance: str | None = None
    status: str = field(default="ok")
    areas: tuple[dict[str, Any], ...] = ()
    clearance_m: float = 0.0
    min_clearance_m: float | None = None
    reading: dict[str, Any] | None = None  # the reading in words, its confidence and source

    def to_dict(self) -> dict[str, Any]:
        """The plan record (docs/contract.md)."""
        out = {
            "status": self.status,
            "utterance": self.utterance,
            "lifted": self.lifted,
            "propositions": self.propositions,
            "start": {"lat": self.start[0], "lon": self.start[1]},
            "waypoints": [w.to_dict() for w in self.waypoints],
            "length_m": self.length_m,
            "accept_radius_m": self.accept_radius_m,
            "clearance_m": self.clearance_m,
            "min_clearance_m": self.min_clearance_m,
            "planner": self.planner,
            "stats": dict(self.stats),
            "timing_s": dict(self.timing_s),
            "explanation": self.explanation,
            "areas": list(self.areas),
        }
        if self.reading is not None:
            out["reading"] = dict(self.reading)
        return out
