"""A turn of the chat (what was understood and planned for one command) and how it is told."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from navchat.faces.milestones import holding_feature, place_name

if TYPE_CHECKING:
    from navchat.grounding.resolver import Grounding
    from navchat.maps.hmap import HierarchicalMap
    from navchat.nl.translate import Translation
    from navchat.planner.record import Plan

__all__ = ["Turn", "describe_turn"]


@dataclass
class Turn:
    """What the robot understood and planned for one command."""

    utterance: str
    translation: Translation
    groundings: dict[str, Grounding]
    plan: Plan
    picture: Path | None = None


def _place_lines(letter: str, g: Grounding, avoided: bool) -> list[str]:
    """The lines of one proposition: its place, or its places to pick from, or all avoided."""
    from navchat.grounding.avoided import describe_places

    best = g.candidates[0]
    kind = "" if best.kind == g.level else f", {best.kind}"
    if len(g.candidates) == 1:
        lines = [
            f"  {letter} = {g.expression!r} → {best.feature.name} "
            f"({g.level}{kind}, similarity {best.score:.2f})"
        ]
        if g.namesake_note:  # "Lincoln": Lincoln, RI; say so, and how to ask for the other
            other = " or ".join(repr(n.expression) for n in g.namesakes if n.state != best.state)
            lines.append(f"    ({g.namesake_note}; say {other} for that one)")
        return lines
    if avoided:  # every one is avoided: none to pick, and maybe thousands
        return [f"  {letter} = {g.expression!r} → {describe_places(g, True)}, each avoided"]
    options = "; ".join(f"{i}. {c.describe()} {c.score:.2f}" for i, c in enumerate(g.candidates, 1))
    lines = [
        f"  {letter} = {g.expression!r} → any of {len(g.candidates)} places:",
        f"    {options}",
    ]
    if g.ambiguous:
        lines.append(f"    (they fit about equally well; say 'pick {letter} N' to choose one)")
    return lines


def describe_turn(turn: Turn, hmap: HierarchicalMap) -> str:
    """What the chat says about a planned turn: the reading, the places, the plan."""
    from navchat.ltl.formula import parse
    from navchat.ltl.occurrences import occurrences
    from navchat.ltl.rewrite import avoided_on_the_way

    formula = parse(turn.translation.lifted)
    occ = occurrences(formula)
    lines = [f"I read this as {turn.translation.lifted}, where"]
    for letter, g in turn.groundings.items():
        pos, neg = occ.get(letter, (False, False))[:2]
        lines.extend(_place_lines(letter, g, neg and not pos))
    for letter in avoided_on_the_way(formula):
        lines.append(
            f"  ({letter} is avoided only on the way; say 'always {letter}' to avoid it "
            "for the whole flight)"
        )
    plan = turn.plan
    km, n = plan.length_m / 1000, len(plan.waypoints)
    if n == 0:
        lines.append(
            f"Plan ({plan.planner}): nothing to fly, the start already satisfies the formula."
        )
    else:
        lines.append(
            f"Plan ({plan.planner}): {km:.1f} km, {n} waypoint{'s' if n != 1 else ''}, "
            "checked against the formula."
        )
    if plan.min_clearance_m is not None:  # a place was avoided: say how far it stayed
        closest = f"the closest approach is {plan.min_clearance_m:.0f} m"
        lines.append(
            f"Clearance: at least {plan.clearance_m:g} m from every avoided place; {closest}."
            if plan.clearance_m > 0
            else f"No clearance asked ('clearance METRES' to keep one): {closest}."
        )
    marks: list[str] = []
    seen: tuple[str, ...] = ()
    for w in plan.waypoints:  # where a proposition starts to hold: the milestones
        if w.labels and w.labels != seen:
            where = place_name(hmap, w.lat, w.lon, w.name)
            held = []
            for letter in w.labels:
                name = holding_feature(
                    hmap, plan.propositions.get(letter, {}), w.lat, w.lon,
                    plan.accept_radius_m,
                )  # fmt: skip
                shown = name and name not in where
                held.append(f"{letter} ({name})" if shown else letter)
            marks.append(f"{where}: {', '.join(held)}")
        seen = w.labels
    if marks:
        lines.append("Milestones: " + " → ".join(marks))
    if turn.picture is not None:
        lines.append(f"Picture: {turn.picture}")
    lines.append("Ask 'why' for the reasoning.")
    return "\n".join(lines)
