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
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

from navchat.maps.hmap import Feature, HierarchicalMap
from navchat.nl.ltl import Formula
from navchat.planner.core import plan_ltl
from navchat.planner.record import Plan

if TYPE_CHECKING:  # the translation model (torch) loads only when used
    from navchat.nl.translate import Translation

__all__ = ["Navigator"]


class Navigator:
    """Plans verified routes on one map.

    Parameters
    ----------
    hmap : HierarchicalMap
        The map to plan on (see :meth:`open`).
    """

    def __init__(self, hmap: HierarchicalMap) -> None:
        self._map = hmap

    @classmethod
    def open(
        cls, map_spec: str | os.PathLike[str] | None = None, *, progress: bool = False
    ) -> Navigator:
        """Open a map by built-in name, bundle directory or OSM file (default map when None).

        Raises
        ------
        MapError
            When the map cannot be found, read or built.
        """
        from navchat.maps.store import open_map

        return cls(open_map(map_spec, progress=progress))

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
        *,
        start: str | tuple[float, float] | None = None,
        planner: str = "exact",
        accept_m: float = 50.0,
        time_cap_s: float | None = None,
    ) -> Plan:
        """Plan a route for a lifted formula whose propositions are bound to places.

        Parameters
        ----------
        formula : str or Formula
            Lifted LTLf, e.g. ``"F(b & F(a)) & G(!c)"``.
        bindings : mapping
            Proposition → place name, ``"osm:relation/123"``, or features.
        start : str or (lat, lon), optional
            ``"LAT,LON"``, a place name or a pair; the map's centre by default
            (for the Providence twins, the paper's start point).
        planner : str
            ``exact`` (default, shortest), or one of the paper's configurations
            ``na-ns``, ``na-s``, ``a-s``, ``a-ns``.
        accept_m : float
            Radius around point features within which their proposition holds.
        time_cap_s : float, optional
            Give up on a paper configuration after this many seconds.

        Raises
        ------
        BadFormulaError, BadInputError, UnknownPlaceError
            Bad input.
        UnsatisfiableError, UnreachableError
            No plan exists.
        """
        return plan_ltl(
            self._map,
            formula,
            bindings,
            start=start,
            planner=planner,
            accept_m=accept_m,
            time_cap_s=time_cap_s,
        )
