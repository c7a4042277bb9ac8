"""The Python API: :class:`Navigator`, one facade over maps, language, grounding and planning.

Examples
--------
>>> from navchat import Navigator
>>> nav = Navigator.open("liechtenstein")  # doctest: +SKIP
>>> plan = nav.plan_ltl("F(b & F(a)) & G(!c)", {"a": "Vaduz", "b": "Schaan", "c": "Triesen"})
... # doctest: +SKIP
>>> plan.length_m, plan.explanation  # doctest: +SKIP
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from navchat.errors import (
    ApproximatePlaceError,
    InternalError,
    MapError,
    NavChatError,
    UnknownPlaceError,
    UnsatisfiableError,
    error_record,
)
from navchat.ltl.formula import Formula, parse
from navchat.maps.hmap import Feature, HierarchicalMap
from navchat.planner.areas import plan_areas
from navchat.planner.options import PlanOptions
from navchat.planner.record import Plan

if TYPE_CHECKING:  # the translation model loads only when used
    from navchat.grounding.resolver import Grounding
    from navchat.nl.translate import Translation

__all__ = ["Navigator", "PlanOptions"]


class Navigator:
    """Plans verified routes on one map.

    Parameters
    ----------
    hmap : HierarchicalMap
        The map to plan on (see :meth:`open`).
    """

    def __init__(self, hmap: HierarchicalMap, name: str | None = None) -> None:
        self._map = hmap
        self._name = name
        self.warm_s: dict[str, float] = {}

    @classmethod
    def open(
        cls,
        map_spec: str | os.PathLike[str] | None = None,
        *,
        progress: bool = False,
        warm: bool = True,
    ) -> Navigator:
        """Open a map by built-in name, bundle directory or OSM file (default map when None).

        With ``warm`` (the default) the navigator is warmed up before it is
        returned (:func:`navchat.warmup.warm_up`): the models, the map's
        indexes and the planner's kernels are loaded by planning a command
        of its own, so that the first real command is answered as fast as
        the next ones; the seconds of each step are in :attr:`warm_s`.
        ``warm=False`` opens only the map, for a one-shot script.

        Raises
        ------
        MapError
            When the map cannot be found, read or built, or ``map_spec`` is
            neither a name nor a path.
        """
        from navchat.maps.store import DEFAULT_MAP, open_map

        if map_spec is not None and not isinstance(map_spec, str | os.PathLike):
            msg = f"a map is a built-in name, an OSM file or a bundle folder, not {map_spec!r}"
            raise MapError(msg)
        name = os.fspath(map_spec) if map_spec is not None else DEFAULT_MAP
        nav = cls(open_map(map_spec, progress=progress), name=name)
        if warm:
            from navchat.warmup import warm_up

            nav.warm_s = warm_up(nav)
        return nav

    @property
    def map(self) -> HierarchicalMap:
        """The hierarchical map planned on."""
        return self._map

    def translate(self, utterance: str) -> Translation:
        """Read a command as lifted LTLf and its referring expressions (no map needed).

        The translation model is loaded on first use and shared.

        Raises
        ------
        BadInputError
            When the utterance is empty, too long, not English, has control
            characters or names no place.
        """
        from navchat.nl.translate import default_translator

        return default_translator().translate(utterance)

    def plan_ltl(
        self,
        formula: str | Formula,
        bindings: Mapping[str, str | Feature | Sequence[Feature]],
        options: PlanOptions | None = None,
        **overrides: Any,
    ) -> Plan:
        """Plan a route for a lifted formula whose propositions are bound to places.

        Parameters
        ----------
        formula : str or Formula
            Lifted LTLf, e.g. ``"F(b & F(a)) & G(!c)"``.
        bindings : mapping
            Proposition → place name, ``"osm:relation/123"``, or features.
        options : PlanOptions, optional
            ``start`` (``"LAT,LON"``, a place name or a pair; the map's centre
            by default, for the Providence twins the paper's start point),
            ``planner`` (``exact``, default and shortest, or one of the paper's
            ``na-ns``, ``na-s``, ``a-s``, ``a-ns``), ``accept_m``, ``thin``,
            ``time_cap_s``.
        **overrides
            Any field of :class:`PlanOptions` by keyword (``start=(41.8, -71.4)``).

        Raises
        ------
        BadFormulaError, BadInputError, UnknownPlaceError
            Bad input.
        UnsatisfiableError, UnreachableError
            No plan exists.
        """
        # The planner (numba and its kernels) loads on the first plan: grounding needs none of it.
        from navchat.planner.core import plan_ltl

        opts = PlanOptions.of(options, **overrides)
        _start_point(self._map, opts)  # a bad start named as the start
        plan = plan_ltl(self._map, formula, bindings, opts)
        # The whole-task areas' shapes go into the record: exports make geofences of them.
        areas = plan_areas(self._map, plan.lifted, plan.propositions, plan.accept_radius_m)
        return replace(plan, areas=tuple(areas))

    def ground(
        self,
        expression: str,
        k: int = 5,
        threshold: float = 0.55,
        near: tuple[float, float] | None = None,
    ) -> Grounding:
        """Ground a referring expression to ranked features across the three levels.

        Features that match equally well are ranked nearest to ``near`` (the
        start; the map's centre by default) first. A grounding to a
        look-alike of the name says so (``approximate`` and ``reason``).

        Raises
        ------
        BadInputError
            For an empty expression or a bad ``k`` / ``threshold``.
        UnknownPlaceError
            When nothing on the map is similar enough.
        """
        from navchat.grounding.resolver import ground_expression

        return ground_expression(self._map, expression, k=k, threshold=threshold, near=near)

    def plan_grounded(
        self,
        translation: Translation,
        groundings: Mapping[str, Grounding],
        options: PlanOptions | None = None,
        **overrides: Any,
    ) -> Plan:
        """Plan a translated command whose propositions are already grounded.

        Each proposition is true in any of its grounded features, so an
        ambiguous expression ("the state forest") lets the planner choose the
        feature that gives the shortest route, as in the paper's section IV-C.

        Raises
        ------
        BadInputError
            When a proposition of the formula has no grounding.
        AmbiguousPlaceError
            When a place to visit is named without its state and names towns
            in two states ("Scituate"); the error lists them, nearest first.
        UnsatisfiableError, UnreachableError
            No plan exists.
        """
        from navchat.grounding.avoided import describe_reading
        from navchat.grounding.namesakes import check_namesakes
        from navchat.ltl.formula import parse
        from navchat.nl.words import say
        from navchat.planner.home import close_the_loop, outside_at_start, raise_outside

        t0 = time.perf_counter()
        opts = PlanOptions.of(options, **overrides)
        start = opts.start
        # A place to visit named in two states is asked about; an avoided one avoids both.
        groundings = check_namesakes(parse(translation.lifted), groundings)
        bindings: dict[str, Any] = {letter: g.features for letter, g in groundings.items()}
        props: dict[str, Any] = {}
        home = translation.start
        if home is not None:  # "and come back": the landmark nearest the start
            from navchat.planner.home import start_feature

            feature, gap = start_feature(self._map, start)
            bindings[home] = [feature]
            props[home] = {"expression": translation.propositions.get(home, ""),
                           "bound_to_start": True, "nearest_landmark_m": round(gap, 1),
                           "candidates": [feature.to_dict()]}  # fmt: skip
        formula = parse(translation.lifted)
        outside = outside_at_start(self._map, formula, bindings, start)
        if outside:
            raise_outside([repr(translation.propositions.get(p, p)) for p in outside])
        try:
            plan = self.plan_ltl(formula, bindings, opts)
        except UnsatisfiableError as err:
            words = say(formula, translation.propositions)
            msg = f"{err.message}: the command asks to {words}, and no route can do all of it"
            raise UnsatisfiableError(msg) from err
        if home is not None:
            plan = close_the_loop(self._map, plan, formula, bindings)
        # The ground record without its status: the plan record's proposition object.
        for letter, g in groundings.items():
            props[letter] = {k: v for k, v in g.to_dict().items() if k != "status"}
        reading = describe_reading(
            translation.utterance, translation.lifted, translation.start, groundings
        )
        timing = {**plan.timing_s, "plan": round(time.perf_counter() - t0, 4)}
        return replace(
            plan,
            utterance=translation.utterance,
            propositions=dict(sorted(props.items())),
            explanation=f"{reading} {plan.explanation}",
            timing_s=timing,
            reading={
                "words": say(formula, translation.propositions),
                "confidence": round(translation.confidence, 4),
                "source": translation.source,
            },
        )

    def ground_translation(
        self,
        translation: Translation,
        k: int = 5,
        threshold: float = 0.55,
        near: tuple[float, float] | None = None,
    ) -> dict[str, Grounding]:
        """Ground every proposition of a translation but the start point's.

        Under "stay inside X" (a place held throughout, ``G(x)``) a place to
        visit is looked for inside X ("a school" → "a school in X"): one
        outside could never be reached. A place only avoided keeps every
        feature that matches as well as the ``k``-th ("avoid the hospital":
        all 45 hospitals, :func:`navchat.grounding.avoided.ground_avoided`).

        Raises
        ------
        UnknownPlaceError
            When an expression matches nothing on the map.
        BadInputError
            When an avoided expression matches too many places to avoid them all,
            or a place to visit is every place of a kind ("every state forest").
        """
        from navchat.grounding.avoided import ground_avoided
        from navchat.grounding.categories import refuse_every
        from navchat.ltl.occurrences import occurrences

        occ = occurrences(parse(translation.lifted))
        held = [p for p, (_, neg, always, _) in occ.items() if always and not neg]
        within = translation.propositions.get(held[0]) if len(held) == 1 else None
        out: dict[str, Grounding] = {}
        before = {p: translation.utterance[:s] for p, s, _ in reversed(translation.spans)}
        for letter, expression in translation.propositions.items():
            if letter == translation.start:
                continue
            pos, neg = occ.get(letter, (False, False))[:2]
            if within is not None and letter not in held and pos:
                expression = f"{expression} in {within}"
            if neg and not pos:
                out[letter] = ground_avoided(self._map, expression, k, threshold, near)
                continue
            refuse_every(expression, before.get(letter, ""))  # "visit every state forest"
            out[letter] = self.ground(expression, k=k, threshold=threshold, near=near)
        return out

    def plan(self, utterance: str, options: PlanOptions | None = None, **overrides: Any) -> Plan:
        """Plan a plain-English command: translate, ground, plan, check.

        ``options`` and ``overrides`` are as in :meth:`plan_ltl`, with ``k``
        and ``threshold`` for grounding.

        Raises
        ------
        BadInputError, UnknownPlaceError
            When the command or its places cannot be understood.
        ApproximatePlaceError
            With ``strict``, when a place is grounded only to a look-alike.
        AmbiguousPlaceError
            When a place to visit names towns in two states ("Scituate").
        UnsatisfiableError, UnreachableError
            When no route obeys it.
        """
        return self._plan(utterance, {}, PlanOptions.of(options, **overrides))

    def plan_record(
        self, utterance: str, options: PlanOptions | None = None, **overrides: Any
    ) -> dict[str, Any]:
        """Like :meth:`plan`, but always return a JSON record, errors included.

        A failed record keeps whatever was understood before the failure (the
        lifted formula, the groundings), so a batch run loses nothing.
        """
        partial: dict[str, Any] = {"utterance": utterance}
        try:
            plan = self._plan(utterance, partial, PlanOptions.of(options, **overrides))
        except NavChatError as err:
            return error_record(err, **partial, map=self._name)
        except Exception as err:  # a bug must not end a batch run
            bug = InternalError(f"{type(err).__name__}: {err}")
            return error_record(bug, **partial, map=self._name)
        return self.record(plan)

    def record(self, plan: Plan) -> dict[str, Any]:
        """The plan's JSON record, with ``map`` naming the map it was planned on."""
        return {**plan.to_dict(), "map": self._name}

    def _plan(self, utterance: str, partial: dict[str, Any], opts: PlanOptions) -> Plan:
        t0 = time.perf_counter()
        translation = self.translate(utterance)
        t1 = time.perf_counter()
        partial.update(lifted=translation.lifted, propositions={})
        partial["propositions"] = {
            letter: {"expression": expression}
            for letter, expression in translation.propositions.items()
            if letter != translation.start  # bound to the start point, not grounded by name
        }
        near = _start_point(self._map, opts)  # equal matches: the nearest first
        groundings = self.ground_translation(
            translation, k=opts.k, threshold=opts.threshold, near=near
        )
        for letter, g in groundings.items():
            partial["propositions"][letter] = g.to_dict()
            if opts.strict and g.approximate:
                msg = f"{letter} = {g.expression!r}: {g.reason} (--strict refuses a look-alike)"
                raise ApproximatePlaceError(msg)
        t2 = time.perf_counter()
        plan = self.plan_grounded(translation, groundings, opts)
        t3 = time.perf_counter()
        timing = {"translate": round(t1 - t0, 4), "ground": round(t2 - t1, 4),
                  "plan": round(t3 - t2, 4), "total": round(t3 - t0, 4)}  # fmt: skip
        return replace(plan, timing_s=timing)

    def render(self, plan: Plan | Mapping[str, Any], path: str | os.PathLike[str]) -> Path:
        """Draw a plan (or its record) on this map into a ``.png`` or ``.html`` file.

        Raises
        ------
        BadInputError
            For another file type, a record that is not a successful plan, or a
            plan made on another map.
        """
        from navchat.output.records import check_on_map, check_plan_record
        from navchat.output.render import render_plan

        record = check_plan_record(plan.to_dict() if isinstance(plan, Plan) else plan)
        check_on_map(record, self._map.bbox, self._name)
        return render_plan(record, self._map, Path(path))


def _start_point(hmap: HierarchicalMap, opts: PlanOptions) -> tuple[float, float]:
    """:func:`navchat.planner.task.parse_start`; an unknown name says it is the start's.

    Raises
    ------
    BadInputError, UnknownPlaceError, AmbiguousPlaceError
        As ``parse_start`` (a command names places too: the message says which).
    """
    from navchat.planner.task import parse_start

    try:
        return parse_start(hmap, opts.start)
    except UnknownPlaceError as err:
        msg = f"the start {opts.start!r}: {err.message}"
        raise UnknownPlaceError(msg) from None
