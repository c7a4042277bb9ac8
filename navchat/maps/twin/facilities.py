"""The region's real hospitals, colleges, airports and railway stations, tagged as OSM tags them.

People name these all the time ("the hospital", "the airport", "the train
station"), and grounding knows a kind of place by its tags
(:func:`navchat.maps.describe.feature_kind`: ``amenity=hospital`` is a
hospital, ``aeroway=aerodrome`` an airport). The table
``navchat/data/places/providence_facilities.csv`` places each at its real
place, from public facts, with its OSM tags (``iata``/``icao`` codes for
airports, ``public_transport=station`` for stations). Grounds with a size
become closed ways centred on the real point; stations are nodes. Each
row names the town of its address, and the town's area holds it
(:mod:`navchat.maps.twin.places`).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any

import numpy as np

from navchat.errors import InternalError
from navchat.maps.twin.shapes import random_blob

__all__ = ["Facility", "facilities", "write_facilities"]


@dataclass(frozen=True)
class Facility:
    """One real facility: its name, its town, real point, rough size and OSM tags."""

    name: str
    town: str
    state: str
    lat: float
    lon: float
    radius_m: float
    tags: tuple[tuple[str, str], ...]


def _tags(text: str) -> tuple[tuple[str, str], ...]:
    pairs = [item.partition("=") for item in text.split(";") if item.strip()]
    if any(not k or not v for k, _, v in pairs):
        msg = f"twin: bad tags {text!r} in providence_facilities.csv"
        raise InternalError(msg)
    return tuple((k.strip(), v.strip()) for k, _, v in pairs)


@lru_cache(maxsize=1)
def facilities() -> tuple[Facility, ...]:
    """The shipped facilities, in the table's order.

    Raises
    ------
    InternalError
        When the table is missing or malformed (a broken install).
    """
    try:
        text = resources.files("navchat.data.places").joinpath("providence_facilities.csv")
        lines = [ln for ln in text.read_text(encoding="utf-8").splitlines() if ln[:1] != "#"]
        rows = list(csv.DictReader(io.StringIO("\n".join(lines))))
        return tuple(
            Facility(
                r["name"],
                r["town"],
                r["state"],
                float(r["lat"]),
                float(r["lon"]),
                float(r["radius_m"]),
                _tags(r["tags"]),
            )
            for r in rows
        )
    except (OSError, KeyError, ValueError) as err:
        msg = f"the twin's facilities table is unreadable ({err}); reinstall nav-chat"
        raise InternalError(msg) from None


def write_facilities(b: Any, r_m: float) -> int:
    """Add every facility within ``r_m`` of the centre; how many were added.

    ``b`` is the twin's :class:`~navchat.maps.twin.builder.ElementBuilder`
    (not imported: the builder reads the places, which read this table).
    """
    n = 0
    for f in facilities():
        x, y = b.proj.forward(np.array([f.lon]), np.array([f.lat]))
        px, py = float(x[0]), float(y[0])
        if math.hypot(px, py) > r_m:
            continue
        tags = {"name": f.name, **dict(f.tags)}
        if f.radius_m <= 0:
            b.node(px, py, tags)
        else:
            seed = np.random.default_rng(list(f.name.encode()))
            ring = random_blob(seed, px, py, f.radius_m, 12)
            ring -= ring.mean(axis=0) - np.array([px, py])  # centroid on the real point
            b.way(ring, tags, closed=True)
        n += 1
    return n
