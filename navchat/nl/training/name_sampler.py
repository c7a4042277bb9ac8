"""Place names to fill generated commands: real towns and made-up landmarks.

Town, village and protected-area names are real (``data/place_names.csv``,
from GeoNames and the project's protected-area list, CC BY 4.0); so are a
quarter of the landmarks: every named feature of the shipped OSM extracts and
the Providence twin (:func:`navchat.nl.real_names.real_names`, 80,000 names in
many languages and shapes: "Barnes & Noble", "5th Street Station"). The other
landmark names are composed from parts (``the old mill``, ``Hope Street``,
``St. Mary's Church``, ``Route 6/10 interchange``, ``Salt and Pepper Deli``).
Every list is split by a seeded shuffle into a training part (80 %) and a
held-out part, so held-out commands name places, and name parts, never seen
in training.
"""

from __future__ import annotations

import csv
import json
import random
from dataclasses import dataclass
from functools import cache
from importlib import resources

from navchat.nl.training.real_names import real_names

__all__ = ["NameSampler", "load_places"]


@cache
def _parts() -> dict[str, list[str]]:
    text = resources.files("navchat.nl").joinpath("data/name_parts.json").read_text("utf-8")
    data: dict[str, list[str]] = json.loads(text)
    return data


def load_places() -> list[tuple[str, str]]:
    """The shipped real place names as ``(name, kind)`` pairs."""
    text = resources.files("navchat.nl").joinpath("data/place_names.csv").read_text("utf-8")
    return [(r["name"], r["kind"]) for r in csv.DictReader(text.splitlines())]


def _words(text: str) -> list[str]:
    return text.split()


# Words that pair up in shop and business names ("Salt and Pepper Deli").
_PAIR_WORDS = _words(
    """Salt Pepper Bread Butter Rock Roll Fish Chips Bed Breakfast Surf Turf Ham Eggs
Rose Crown Anchor Oak Smith Sons Jones Brothers Bow Arrow Fox Hound Pen Ink Thread Needle Lock
Key Stone Barrel Cork Bottle Grape Vine Sun Moon Salt Sea Sugar Spice Coffee Cream Tea Honey
Oats Hops Kettle Pot Knife Fork Cup Saucer Hammer Nail"""
)
_SHOPS = _words(
    """Deli Cafe Grill Bakery Market Pub Diner Kitchen Bistro Tavern Company Supply Shop
Store Restaurant Bar Inn Emporium Outfitters Hardware Boutique Creamery Eatery"""
)


def _split(items: list[str], seed: int, heldout: bool) -> list[str]:
    items = sorted(set(items))
    random.Random(seed).shuffle(items)
    cut = max(1, int(len(items) * 0.8))
    return items[cut:] if heldout else items[:cut]


@dataclass
class NameSampler:
    """Draws place names of many kinds from the training or the held-out part."""

    rng: random.Random
    heldout: bool = False
    seed: int = 0

    def __post_init__(self) -> None:
        places, p = load_places(), _parts()
        h, s = self.heldout, self.seed
        self.towns = _split([n for n, k in places if k == "town"], s + 1, h)
        self.areas = _split([n for n, k in places if k != "town"], s + 2, h)
        self.surnames = _split(p["surnames"], s + 3, h)
        self.types = _split(p["types"], s + 4, h)
        self.adjs = _split(p["adj"], s + 5, h)
        self.nouns = _split(p["nouns"], s + 6, h)
        self.brands = _split(p["brands"], s + 7, h)
        self.saints = _split(p["saints"], s + 8, h)
        self.streets = _split(p["street"], s + 9, h)
        self.real = _split(list(real_names()), s + 10, h)
        self.pairs = _split(_PAIR_WORDS, s + 11, h)
        self.shops = _split(_SHOPS, s + 12, h)

    def _landmark(self) -> str:
        r, c = self.rng, self.rng.choice
        k = r.random()
        if k < 0.14:
            return f"{c(self.surnames)} {c(self.types)}"
        if k < 0.26:
            return f"{c(self.surnames)} {c(self.streets)}"
        if k < 0.40:
            return f"the {c(self.adjs)} {c(self.nouns)}"
        if k < 0.50:
            return f"the {c(self.nouns)}"
        if k < 0.55:
            return f"St. {c(self.saints)}'s {c(self.types)}"
        if k < 0.60:
            return f"{c(self.surnames)}'s {c(self.types)}"
        if k < 0.68:
            return f"{c(self.towns)} {c(self.types)}"
        if k < 0.74:
            n = r.randint(1, 295)
            return c(
                [
                    f"Route {n}",
                    f"Exit {n}{c(['', 'A', 'B'])}",
                    f"I-{c(['95', '195', '295', '495'])}",
                    f"Route {n}/{r.randint(1, 146)} interchange",
                    f"Pier {n % 20 + 1}",
                    f"Gate {c('ABCDE')}-{n % 30}",
                ]
            )
        if k < 0.78:
            return f"{c(self.surnames)}-{c(self.surnames)} {c(self.types)}"
        if k < 0.82:
            return f"the {c(self.towns)} {c(self.nouns)}"
        if k < 0.85:
            return f"{r.randint(1, 999)} {c(self.surnames)} {c(self.streets)}"
        if k < 0.89:
            return f"the {c(self.surnames)} {c(self.types)}"
        return c(self.brands)

    def _pair(self) -> str:
        """A name with "and" or "&" inside ("Salt and Pepper Deli", "Smith & Sons")."""
        c = self.rng.choice
        first, second = c(self.pairs), c(self.pairs)
        joiner = c([" and ", " & ", " and ", " n' "])
        return f"{first}{joiner}{second} {c(self.shops)}"

    def sample(self) -> str:
        """One place name, cased as a person might type it."""
        k = self.rng.random()
        if k < 0.34:
            name = self.rng.choice(self.towns)
        elif k < 0.40:
            name = self.rng.choice(self.areas)
        elif k < 0.64:
            name = self.rng.choice(self.real)
        elif k < 0.67:
            name = self._pair()
        else:
            name = self._landmark()
        case = self.rng.random()
        if case < 0.35:
            name = name.lower()
        elif case < 0.38:
            name = name.upper()
        return name
