"""What grounding returns: :class:`Grounding`, the ranked :class:`Candidate` features.

Small frozen value types, kept apart from the resolver so that the API, the
chat and the planner can read groundings without loading the resolver.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from navchat.maps.hmap import Feature

__all__ = ["Candidate", "Grounding", "Namesake"]


@dataclass(frozen=True)
class Candidate:
    """One feature an expression may refer to, with its similarity score."""

    feature: Feature
    score: float
    kind: str
    context: str = ""
    #: The state the feature lies in ("RI"), when the map says; else "".
    state: str = ""

    def to_dict(self) -> dict[str, Any]:
        """The feature object of the JSON records, with ``score``, ``kind``, ``in``, ``state``."""
        out = {**self.feature.to_dict(), "score": round(self.score, 4), "kind": self.kind}
        if self.context:
            out["in"] = self.context
        if self.state:
            out["state"] = self.state
        return out

    def describe(self) -> str:
        """``Hope Street (street, in Providence)``, ``Scituate (city, RI)``: namesakes apart."""
        where = f", in {self.context}" if self.context else ""
        state = f", {self.state}" if self.state and self.feature.level == "city" else ""
        return f"{self.feature.name} ({self.kind}{where}{state})"


@dataclass(frozen=True)
class Namesake:
    """One of the places in different states that a name said without its state names."""

    candidate: Candidate
    state: str
    km: float
    #: The name with its state ("Scituate, RI"): grounds to this one.
    expression: str

    def to_dict(self) -> dict[str, Any]:
        """``name``, ``state``, ``level``, ``lat``, ``lon``, ``km``, ``expression``."""
        f = self.candidate.feature
        return {
            "name": f.name,
            "state": self.state,
            "level": f.level,
            "lat": round(f.lat, 6),
            "lon": round(f.lon, 6),
            "km": round(self.km, 1),
            "expression": self.expression,
        }

    def describe(self) -> str:
        """``Scituate, RI (19 km)``; a village says its town."""
        f = self.candidate.feature
        where = f" in {self.candidate.context}" if self.candidate.context else ""
        return f"{f.name}{where}, {self.state} ({self.km:.0f} km)"


@dataclass(frozen=True)
class Grounding:
    """The features a referring expression was grounded to.

    Attributes
    ----------
    expression : str
        The referring expression as given.
    level : str
        The level chosen for the proposition (that of the best match).
    candidates : tuple of Candidate
        Best first; all on ``level``.
    ambiguous : bool
        True when several features match about equally well, so the user
        may want to pick one.
    relation : str
        For a placed expression ("the school in Lincoln"), the relation
        applied ("in", "near", "outside", "north of", ...); else "".
    anchor : Candidate or None
        The place the candidates were placed by (Lincoln, the city).
    matched : int
        How many features in the relation matched the head (the candidates
        are the best ``k`` of them); 0 for a plain expression.
    approximate : bool
        True when the best feature is neither the name said nor a typo or
        short form of it, only a look-alike ("Scituate Reservoir" → Rhodes
        Reservoir); ``reason`` then says so.
    reason : str
        "no 'Scituate Reservoir' on this map; nearest name: ...", or "".
    namesakes : tuple of Namesake
        When a name said without its state names towns (or villages) in
        two or more states ("Scituate"): one per state, nearest the start
        first. Planning refuses to visit such a place until the state is
        said (:mod:`navchat.grounding.namesakes`); empty otherwise.
    avoid_every_namesake : bool
        Set by planning for a namesake that is only avoided: every one of
        them is avoided (the record says ``"avoided_in_every_state": true``).
    namesake_note : str
        Set by planning when a name said without its state plainly means its
        nearest namesake, which is also clearly the largest ("Lincoln" near
        Providence is Lincoln, RI): the record's ``"namesake"`` says so.
    """

    expression: str
    level: str
    candidates: tuple[Candidate, ...]
    ambiguous: bool
    relation: str = ""
    anchor: Candidate | None = None
    matched: int = 0
    approximate: bool = False
    reason: str = ""
    namesakes: tuple[Namesake, ...] = ()
    #: True once every namesake was bound, for a place that is only avoided.
    avoid_every_namesake: bool = False
    #: Set by planning when the name plainly meant its nearest namesake (nearer and
    #: larger than the others): what was chosen and what else the name names.
    namesake_note: str = ""

    @property
    def features(self) -> list[Feature]:
        """The grounded features, best first."""
        return [c.feature for c in self.candidates]

    def to_dict(self) -> dict[str, Any]:
        """The ``ground`` record (docs/contract.md); ``relation``, ``anchor`` if placed."""
        out = {
            "status": "ok",
            "expression": self.expression,
            "level": self.level,
            "ambiguous": self.ambiguous,
            "features": [c.to_dict() for c in self.candidates],
        }
        if self.relation and self.anchor is not None:
            out.update(relation=self.relation, anchor=self.anchor.to_dict(), matched=self.matched)
        if self.approximate:
            out.update(approximate=True, reason=self.reason)
        if self.namesakes:
            out["namesakes"] = [n.to_dict() for n in self.namesakes]
        if self.avoid_every_namesake:
            out["avoided_in_every_state"] = True
        if self.namesake_note:
            out["namesake"] = self.namesake_note
        return out

    def describe_relation(self) -> str:
        """``2 of 14 matches in Lincoln (city)``, or "" for a plain expression."""
        if not self.relation or self.anchor is None:
            return ""
        a = self.anchor.feature
        return (
            f"{len(self.candidates)} of {self.matched} matches {self.relation} {a.name} ({a.level})"
        )
