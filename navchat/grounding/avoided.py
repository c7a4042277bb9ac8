"""A place that is only avoided binds every feature that matches as well as those chosen.

To visit "the hospital" any one of the best ``k`` matches will do, so the
planner may choose. To avoid it, a cut at ``k`` would leave hospitals that
match exactly as well free to fly through: "go to North Providence and avoid
the hospital" bound the 5 hospitals nearest the start and was free to cross
the 40 others. So an avoided expression keeps every feature scoring as high
as its ``k``-th, up to :data:`MAX_AVOIDED`; more than that is refused, with
what to say instead, rather than avoided in part; the explanation says "all
45 places" of an avoided expression, "any of 5 places" of one to visit.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

from navchat.errors import BadInputError
from navchat.grounding.resolver import ground_expression
from navchat.grounding.result import Grounding
from navchat.ltl.formula import parse
from navchat.ltl.occurrences import occurrences
from navchat.maps.hmap import HierarchicalMap

__all__ = ["MAX_AVOIDED", "describe_places", "describe_reading", "ground_avoided"]

#: The most features one avoided expression binds ("every school": 9,275 on the 80 km twin
#: plan in about 10 s; "the restaurants", 25,052, take a minute and are refused).
MAX_AVOIDED = 10_000
# Scores this close are one score (category matches score every feature of a kind alike).
_TIE = 1e-6
# The most feature names an explanation lists for one expression.
_NAMES_SHOWN = 8


def ground_avoided(
    hmap: HierarchicalMap,
    expression: str,
    k: int,
    threshold: float,
    near: tuple[float, float] | None = None,
) -> Grounding:
    """Ground an avoided expression: the best ``k``, and every feature tied with the ``k``-th.

    Raises
    ------
    BadInputError
        When more than :data:`MAX_AVOIDED` features match equally well, or
        as :func:`~navchat.grounding.resolver.ground_expression`.
    UnknownPlaceError
        When nothing on the map is similar enough.
    """
    g = ground_expression(hmap, expression, k=k, threshold=threshold, near=near)
    if len(g.candidates) < k:  # every match above the threshold is in already
        return g
    every = ground_expression(hmap, expression, k=MAX_AVOIDED + 1, threshold=threshold, near=near)
    cut = g.candidates[-1].score - _TIE
    kept = tuple(c for c in every.candidates if c.score >= cut)
    if len(kept) > MAX_AVOIDED:
        msg = (
            f"{expression!r} matches more than {MAX_AVOIDED:,} places equally well, too many"
            " to avoid them all; name the ones to avoid (e.g. "
            f"'{expression} in Cranston') or a town to stay out of"
        )
        raise BadInputError(msg)
    return replace(g, candidates=kept) if len(kept) > len(g.candidates) else g


def describe_places(g: Grounding, avoided: bool) -> str:
    """``any of 3 places (A, B, C)``; avoided, ``all 45 places (A, ..., and 37 more)``.

    Examples
    --------
    >>> from navchat.grounding.result import Candidate, Grounding
    >>> from navchat.maps.hmap import Feature
    >>> c = [Candidate(Feature("city", i, "relation", i, n, 0, 0), 1, "city") for i, n in
    ...      enumerate(["Scituate", "Scituate"])]
    >>> describe_places(Grounding("Scituate", "city", tuple(c), True), avoided=True)
    'both places (Scituate (city), Scituate (city))'
    """
    n = len(g.candidates)
    names = ", ".join(c.describe() for c in g.candidates[:_NAMES_SHOWN])
    more = f", and {n - _NAMES_SHOWN} more" if n > _NAMES_SHOWN else ""
    many = ("both" if n == 2 else f"all {n}") if avoided else f"any of {n}"
    return f"{many} places ({names}{more})"


def describe_reading(
    utterance: str, lifted: str, start: str | None, groundings: Mapping[str, Grounding]
) -> str:
    """The explanation's first sentence: the reading and what each letter was grounded to.

    ``start`` is the letter bound to the start point ("and come back"), if any.
    """
    occ = occurrences(parse(lifted))
    parts = []
    for letter, g in groundings.items():
        best = g.candidates[0]
        if len(g.candidates) > 1:
            pos, neg = occ.get(letter, (False, False))[:2]
            parts.append(f"{letter} = {g.expression!r}: {describe_places(g, neg and not pos)}")
        else:
            parts.append(
                f"{letter} = {g.expression!r}: {best.describe()}, similarity {best.score:.2f}"
            )
        parts[-1] += f", {g.describe_relation()}" if g.relation else ""
    if start is not None:
        parts.append(f"{start} = the start point (to come back to)")
    return f"I read {utterance!r} as {lifted}, where " + "; ".join(parts) + "."
