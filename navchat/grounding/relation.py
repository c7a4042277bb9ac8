"""Places placed by other places: "the school in Lincoln", "the pond near Cumberland".

A user often names a place by a description and another place it is in or
near: "the school in Lincoln", "the pond near Cumberland", "the church north
of Pawtucket". :func:`parse_relation` splits such an expression at its
relation word into the head ("the school"), the relation ("in") and the
anchor ("Lincoln"), so that grounding can find the anchor first and the head
only among the places that stand in that relation to it, which
:func:`related_locations` computes.

Relation words come in five families, each named by its canonical word:

- ``in``: in, inside (of), within;
- ``near``: near, nearby, next to, close to, around, by, beside;
- ``outside``: outside (of);
- ``north of``, ``south of``, ``east of``, ``west of`` (optionally "just ...").

What each family means on the map (distances are from the anchor's geometry,
so 0 inside an area; see :func:`related_locations`):

- ``in``: inside the anchor's area, or below it in the hierarchy (H). A
  point anchor has no inside, so "in" a point means "near" it;
- ``near``: within :data:`NEAR_M` of the anchor (2 km of a landmark or a
  neighbourhood, 3 km beyond a city's boundary: a town is bigger, and "near
  Cumberland" is said of places a short drive out of it), inside included;
- ``outside``: not inside, and within :data:`FAR_M` (10 km), so that the
  nearest places outside come first rather than any place on the map;
- ``north of`` etc.: not inside, within :data:`FAR_M`, and in the 90-degree
  sector around that direction, seen from the anchor's point (a town's
  admin centre).

Real names contain relation words too ("Church of St. Mary in the Woods",
"Stratford-upon-Avon"), so the caller passes ``is_name``: the whole
expression is tried as a plain name first, and among several relation words
the split whose anchor is a name on the map wins.

Examples
--------
>>> parse_relation("the school in Lincoln")
PlacedExpression(head='the school', relation='in', anchor='Lincoln', word='in')
>>> parse_relation("the church just north of Pawtucket").relation
'north of'
>>> parse_relation("Lincoln") is None
True
>>> names = {"church of st. mary in the woods"}
>>> parse_relation("Church of St. Mary in the Woods", is_name=lambda s: s.lower() in names)
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray

from navchat.maps.hmap import EARTH_RADIUS_M, LEVEL_NAMES, HierarchicalMap

__all__ = [
    "FAR_M",
    "NEAR_M",
    "RELATIONS",
    "PlacedExpression",
    "anchor_distance_m",
    "nearest_to_anchor",
    "parse_relation",
    "related_locations",
]

# "near" reach from the anchor's geometry, by the anchor's level.
NEAR_M: dict[str, float] = {"landmark": 2_000.0, "neighbourhood": 2_000.0, "city": 3_000.0}
# How far "outside" and "north of" etc. reach from the anchor's geometry.
FAR_M = 10_000.0
# Bearing (degrees clockwise from north) at the middle of each side's sector.
_SIDES = {"north of": 0.0, "east of": 90.0, "south of": 180.0, "west of": 270.0}

# Relation word as written (lower case, single spaces) → its family.
_WORDS: dict[str, str] = {
    "in": "in",
    "inside": "in",
    "inside of": "in",
    "within": "in",
    "near": "near",
    "nearby": "near",
    "next to": "near",
    "close to": "near",
    "around": "near",
    "by": "near",
    "beside": "near",
    "outside": "outside",
    "outside of": "outside",
    **{f"{p}{d} of": f"{d} of" for d in ("north", "south", "east", "west") for p in ("", "just ")},
}
RELATIONS: tuple[str, ...] = ("in", "near", "outside", "north of", "south of", "east of", "west of")

# Longest alternatives first, so "inside of" wins over "inside" and "in".
_ALTERNATIVES = "|".join(
    re.escape(w).replace(r"\ ", r"\s+") for w in sorted(_WORDS, key=len, reverse=True)
)
_RELATION = re.compile(rf"\s+({_ALTERNATIVES})\s+", re.IGNORECASE)


@dataclass(frozen=True)
class PlacedExpression:
    """A description placed relative to another place.

    Attributes
    ----------
    head : str
        What is looked for: "the school".
    relation : str
        The relation family, one of :data:`RELATIONS`: "in", "near",
        "outside", "north of", ...
    anchor : str
        The place it is placed by: "Lincoln".
    word : str
        The relation word as written, e.g. "next to" (family "near").

    Examples
    --------
    >>> p = PlacedExpression("the pond", "near", "Cumberland", "close to")
    >>> p.phrase
    'the pond near Cumberland'
    """

    head: str
    relation: str
    anchor: str
    word: str

    @property
    def phrase(self) -> str:
        """The expression rewritten with the canonical relation word."""
        return f"{self.head} {self.relation} {self.anchor}"


def parse_relation(
    expression: str, is_name: Callable[[str], bool] | None = None
) -> PlacedExpression | None:
    """Split ``expression`` into head, relation and anchor, or return None.

    Parameters
    ----------
    expression : str
        A referring expression, e.g. "the school in Lincoln".
    is_name : callable, optional
        Whether a text is exactly a name on the map. When given, an
        expression that is itself a name is not split, and among several
        relation words the first split whose anchor is a name is chosen
        (else the first split).

    Returns
    -------
    PlacedExpression or None
        None when there is no relation word with text on both sides, or the
        whole expression is a name.
    """
    text = " ".join(expression.split())
    if not text or (is_name is not None and is_name(text)):
        return None
    splits = []
    for m in _RELATION.finditer(text):
        head, anchor = text[: m.start()].strip(), text[m.end() :].strip()
        if _has_words(head) and _has_words(anchor):
            word = " ".join(m.group(1).lower().split())
            splits.append(PlacedExpression(head, _WORDS[word], anchor, word))
    if not splits:
        return None
    if is_name is not None:
        named = [s for s in splits if is_name(s.anchor)]
        if named:
            return named[0]
    return splits[0]


def _has_words(text: str) -> bool:
    # "the" alone is not a head or anchor: "in the" is not a relation.
    words = re.findall(r"[^\W_]+", text.casefold())
    return bool(words) and words != ["the"]


class _Frame:
    """Local metres around the anchor's point (equirectangular: fine within tens of km)."""

    def __init__(self, lat0: float, lon0: float) -> None:
        self.lat0, self.lon0 = lat0, lon0
        self.ky = math.radians(1.0) * EARTH_RADIUS_M
        self.kx = self.ky * math.cos(math.radians(lat0))

    def xy(
        self, lon: NDArray[np.float64], lat: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return (lon - self.lon0) * self.kx, (lat - self.lat0) * self.ky

    def project(self, geom: shapely.Geometry) -> shapely.Geometry:
        def fwd(c: NDArray[np.float64]) -> NDArray[np.float64]:
            x, y = self.xy(c[:, 0], c[:, 1])
            return np.column_stack([x, y])

        return shapely.transform(geom, fwd)


def _anchor(hmap: HierarchicalMap, level: str, index: int) -> tuple[_Frame, shapely.Geometry]:
    lv = hmap.level(level)
    frame = _Frame(float(lv.lat[index]), float(lv.lon[index]))
    return frame, frame.project(lv.geometry_at(index))


def anchor_distance_m(
    hmap: HierarchicalMap,
    anchor_level: str,
    anchor_index: int,
    level: str,
    indices: NDArray[np.int64],
) -> NDArray[np.float64]:
    """Distance in metres from the points of ``indices`` on ``level`` to the anchor's geometry.

    Zero for points inside an area anchor.
    """
    frame, geom = _anchor(hmap, anchor_level, anchor_index)
    lv = hmap.level(level)
    x, y = frame.xy(lv.lon[indices], lv.lat[indices])
    return np.asarray(shapely.distance(geom, shapely.points(x, y)), np.float64)


def nearest_to_anchor(
    hmap: HierarchicalMap,
    anchor_level: str,
    anchor_index: int,
    locations: Sequence[tuple[str, int]],
) -> tuple[float, str, int]:
    """``(distance_m, level, index)`` of the location nearest the anchor's geometry.

    ``locations`` must not be empty; of equally near ones, the first given on
    the lowest level wins.
    """
    best = (math.inf, "", -1)
    for level in LEVEL_NAMES:
        where = [n for n, (lv, _) in enumerate(locations) if lv == level]
        if not where:
            continue
        indices = np.asarray([locations[n][1] for n in where], np.int64)
        dist = anchor_distance_m(hmap, anchor_level, anchor_index, level, indices)
        j = int(np.argmin(dist))
        if dist[j] < best[0]:
            best = (float(dist[j]), level, int(indices[j]))
    return best


def related_locations(
    hmap: HierarchicalMap, relation: str, anchor_level: str, anchor_index: int
) -> tuple[dict[str, NDArray[np.int64]], str]:
    """The locations of every level that stand in ``relation`` to an anchor location.

    Parameters
    ----------
    hmap : HierarchicalMap
        The map.
    relation : str
        One of :data:`RELATIONS`.
    anchor_level, anchor_index : str, int
        The anchor location ("Lincoln", the city).

    Returns
    -------
    locations : dict of str to ndarray of int64
        Level → sorted indices of its locations in the relation (never the
        anchor itself).
    relation : str
        The relation applied: "near" when "in" was asked of a point anchor.

    Raises
    ------
    ValueError
        For a relation not in :data:`RELATIONS` (a bug of the caller).
    """
    if relation not in RELATIONS:
        msg = f"unknown relation {relation!r}; expected one of {', '.join(RELATIONS)}"
        raise ValueError(msg)
    frame, geom = _anchor(hmap, anchor_level, anchor_index)
    areal = bool(shapely.area(geom) > 0)
    if relation == "in" and not areal:
        relation = "near"
    reach = {"in": 0.0, "near": NEAR_M[anchor_level]}.get(relation, FAR_M)
    minx, miny, maxx, maxy = shapely.bounds(geom)
    out: dict[str, NDArray[np.int64]] = {}
    for level in LEVEL_NAMES:
        lv = hmap.level(level)
        x, y = frame.xy(lv.lon, lv.lat)
        box = (x >= minx - reach) & (x <= maxx + reach) & (y >= miny - reach) & (y <= maxy + reach)
        cand = np.flatnonzero(box)
        dist = np.asarray(shapely.distance(geom, shapely.points(x[cand], y[cand])), np.float64)
        child = _children(hmap, anchor_level, anchor_index, level, cand)
        inside = child | (dist == 0.0) if areal else child
        if relation == "in":
            keep = inside
        elif relation == "near":
            keep = dist <= reach
        else:
            keep = ~inside & (dist <= reach)
            if relation in _SIDES:
                bearing = np.degrees(np.arctan2(x[cand], y[cand]))
                off = (bearing - _SIDES[relation] + 180.0) % 360.0 - 180.0
                keep &= np.abs(off) <= 45.0
        if level == anchor_level:
            keep &= cand != anchor_index
        out[level] = cand[keep]
    return out, relation


def _children(
    hmap: HierarchicalMap, anchor_level: str, anchor_index: int, level: str, cand: NDArray[np.int64]
) -> NDArray[np.bool_]:
    """Which candidates lie below the anchor in the hierarchy (H)."""
    parents = hmap.level(level).parents.get(anchor_level)
    if parents is None or level == anchor_level:
        return np.zeros(cand.shape[0], np.bool_)
    return np.asarray(parents[cand] == anchor_index, np.bool_)
