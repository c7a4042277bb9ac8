"""Clearance: keep a distance from the places a formula requires the robot to be outside.

A formula requires the robot to be outside a place wherever the place's
proposition occurs negatively (``G(!c)``, ``!c U b``, ``F(a) & G(!b)``). For
planning, those negative occurrences are read on the place *dilated* by the
clearance: the robot must then be outside the place grown by ``clearance_m``
metres, so the flown route keeps that distance, and only while the formula
forbids the place (an avoid-until constraint only until its goal).

* A proposition that occurs only negatively keeps its name; its regions are
  dilated.
* A proposition that occurs both ways (``(!a U b) & F(a)``: avoid ``a`` until
  ``b``, then reach ``a``) gets a second proposition ``a_near`` bound to the
  same places, dilated; the negative occurrences read ``a_near`` and the
  positive ones the undilated ``a``, so reaching ``a`` is unchanged.

Dilation is metric: the polygon is scaled to a local equal-scale plane
(longitude times the cosine of its latitude), buffered there and scaled back.
The buffer's rounded corners are polygons inscribed in circles, so the radius
is enlarged by ``1 / cos(pi / (4 * quad_segs))`` to contain the true
dilation.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from dataclasses import replace
from typing import Any

import numpy as np
import shapely

from navchat.ltl.formula import And, Equiv, Formula, Implies, Not, Prop, propositions
from navchat.maps.hmap import EARTH_RADIUS_M
from navchat.planner.labels import Region
from navchat.planner.options import DEFAULT_CLEARANCE_M

__all__ = ["DEFAULT_CLEARANCE_M", "avoided", "dilate", "grown", "near_formula", "polarities"]

#: Metres kept from every place a formula requires the robot to be outside.

_DEG_M = math.pi / 180.0 * EARTH_RADIUS_M
_QUAD_SEGS = 4


def polarities(f: Formula) -> dict[str, set[int]]:
    """The signs (+1 positive, -1 negative) with which each proposition occurs.

    Every temporal operator is monotone in its arguments; ``!`` and the left
    of ``->`` flip the sign; ``<->`` gives both.

    Examples
    --------
    >>> from navchat.ltl.formula import parse
    >>> sorted(polarities(parse("(!c U b) & F(b & F(a))"))["c"])
    [-1]
    """
    out: dict[str, set[int]] = {}

    def walk(g: Formula, sign: int) -> None:
        if isinstance(g, Prop):
            out.setdefault(g.name, set()).add(sign)
        elif isinstance(g, Not):
            walk(g.arg, -sign)
        elif isinstance(g, Implies):
            walk(g.left, -sign)
            walk(g.right, sign)
        elif isinstance(g, Equiv):
            for side in (g.left, g.right):
                walk(side, sign)
                walk(side, -sign)
        else:
            for child in _children(g):
                walk(child, sign)

    walk(f, 1)
    return out


def _children(g: Formula) -> tuple[Formula, ...]:
    node: Any = g
    if hasattr(node, "args"):
        return tuple(node.args)
    if hasattr(node, "arg"):
        return (node.arg,)
    if hasattr(node, "left"):
        return (node.left, node.right)
    return ()


def near_formula(f: Formula) -> tuple[Formula, dict[str, str]]:
    """The formula whose negative occurrences read dilated places.

    Returns
    -------
    formula : Formula
        ``f`` with every negative occurrence of a mixed proposition ``p``
        replaced by ``p_near`` (``<->`` is expanded into two ``->`` first).
    near : dict of str to str
        Proposition of the returned formula whose regions are dilated →
        the proposition whose places it is bound to (itself when it occurs
        only negatively).
    """
    signs = polarities(f)
    taken = set(propositions(f))
    near: dict[str, str] = {}
    rename: dict[str, str] = {}
    for p, s in signs.items():
        if s == {-1}:
            near[p] = p
        elif -1 in s:
            name = f"{p}_near"
            while name in taken:
                name += "_"
            taken.add(name)
            near[name] = p
            rename[p] = name
    if not rename:
        return f, near
    return _replace_negative(f, rename, 1), near


def _replace_negative(g: Formula, rename: dict[str, str], sign: int) -> Formula:
    if isinstance(g, Prop):
        return Prop(rename[g.name]) if sign < 0 and g.name in rename else g
    if isinstance(g, Not):
        return Not(_replace_negative(g.arg, rename, -sign))
    if isinstance(g, Implies):
        return Implies(
            _replace_negative(g.left, rename, -sign), _replace_negative(g.right, rename, sign)
        )
    if isinstance(g, Equiv):
        both = And((Implies(g.left, g.right), Implies(g.right, g.left)))
        return _replace_negative(both, rename, sign)
    node: Any = g
    if hasattr(node, "args"):
        return replace(node, args=tuple(_replace_negative(a, rename, sign) for a in node.args))
    if hasattr(node, "arg"):
        return replace(node, arg=_replace_negative(node.arg, rename, sign))
    if hasattr(node, "left"):
        left = _replace_negative(node.left, rename, sign)
        return replace(node, left=left, right=_replace_negative(node.right, rename, sign))
    return g


def dilate(region: Region, clearance_m: float) -> Region:
    """The region grown by ``clearance_m`` metres (a disk's radius grows by it).

    Raises
    ------
    ValueError
        When ``clearance_m`` is negative.
    """
    if clearance_m < 0:
        msg = f"a clearance must not be negative, not {clearance_m}"
        raise ValueError(msg)
    done = region.dilations
    if clearance_m not in done:
        done[clearance_m] = _dilated(region, clearance_m)
    return done[clearance_m]


def _dilated(region: Region, clearance_m: float) -> Region:
    key = (region.key[0], region.key[1], region.key[2], float(clearance_m))
    if clearance_m == 0:
        return replace(region, key=key)
    if region.polygon is None:
        return replace(region, radius_m=region.radius_m + clearance_m, key=key)
    poly = grown(region.polygon, region.lat, clearance_m)
    shapely.prepare(poly)
    return replace(region, polygon=poly, key=key)


def grown(geom: Any, lat: float, clearance_m: float) -> Any:
    """A lon/lat geometry grown by ``clearance_m`` metres (as the planner grows places)."""
    c = max(math.cos(math.radians(lat)), 1e-6)
    scale = np.array([c, 1.0])
    flat = shapely.transform(geom, lambda xy: xy * scale)
    r_deg = clearance_m / _DEG_M / math.cos(math.pi / (4 * _QUAD_SEGS))
    return shapely.transform(
        shapely.buffer(flat, r_deg, quad_segs=_QUAD_SEGS), lambda xy: xy / scale
    )


def avoided(near: dict[str, str], props: Collection[str]) -> list[str]:
    """The original propositions that carry a clearance, in ``props`` order."""
    wanted = set(near.values())
    return [p for p in props if p in wanted]
