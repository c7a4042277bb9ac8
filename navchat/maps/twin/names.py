"""Names and tags of the Providence twin's synthetic landmarks and neighbourhoods.

The category mix and the naming patterns follow what named OSM objects in
southern New England look like (measured on the shipped US extracts:
restaurants, fast food, churches, schools, fuel and banks lead the named
nodes; residential streets lead the named ways), with the region's brands
(Dunkin', Cumberland Farms, Citizens Bank...) and its habits ("House of
Pizza", "Historical Cemetery #12", "Package Store", "... Corner").

Every generator takes a :class:`random.Random` and a :class:`Place` (the
town the landmark belongs to) and returns an OSM tag dict with a ``name``.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import dataclass, field

from navchat.maps.twin.vocab import (
    ADJ,
    CAR_BRANDS,
    COFFEE,
    CUISINE,
    DENOMINATIONS,
    EPIS,
    FAST_FOOD,
    FOODS,
    GIVEN,
    LADIES,
    NOUNS,
    PRESIDENTS,
    SAINTS,
    SPAN,
    STREET_TYPES,
    SURNAMES,
    TREES,
    WORDS,
    words,
)

__all__ = [
    "Place",
    "brand_tags",
    "bus_stop_tags",
    "cafe_tags",
    "fast_food_tags",
    "neighbourhood_name",
    "peak_tags",
    "reservoir_tags",
    "restaurant_tags",
    "school_tags",
    "simple_tags",
    "street_name",
    "street_tags",
    "worship_tags",
]


@dataclass
class Place:
    """The town a landmark belongs to, with the name pools its landmarks share."""

    name: str
    state: str
    population: int
    streets: list[str] = field(default_factory=list)
    quarters: list[str] = field(default_factory=list)

    def street(self, rng: random.Random) -> str:
        return rng.choice(self.streets) if self.streets else street_name(rng, self.population)

    def local(self, rng: random.Random) -> str:
        """A local name: the town's, or one of its neighbourhoods'."""
        if self.quarters and rng.random() < 0.35:
            return rng.choice(self.quarters)
        return self.name


def street_name(rng: random.Random, population: int) -> str:
    """A street name in the region's style ("Hope Street", "Sayles Hill Road", "5th Avenue")."""
    r = rng.random()
    if r < 0.30:
        base = rng.choice(SURNAMES)
    elif r < 0.50:
        base = rng.choice(TREES)
    elif r < 0.80:
        base = rng.choice(WORDS)
    elif r < 0.88:
        base = rng.choice(PRESIDENTS)
    elif r < 0.93 and population > 40_000:
        n = rng.randint(1, 20)
        nth = f"{n}{'th' if 10 <= n <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th')}"
        return f"{nth} {rng.choice(('Street', 'Street', 'Avenue'))}"
    else:
        base = f"{rng.choice(GIVEN)}"
    prefix = rng.choice(("North ", "South ", "East ", "West ", "Old ")) if r > 0.96 else ""
    return f"{prefix}{base} {rng.choice(STREET_TYPES)}"


def neighbourhood_name(rng: random.Random, town: str) -> str:
    """A plausible neighbourhood or village name ("Oak Hill", "Sayles Corner", "West Cranston")."""
    r = rng.random()
    if r < 0.12:
        return f"{rng.choice(('North', 'South', 'East', 'West'))} {town}"
    if r < 0.20:
        return f"{town} {rng.choice(('Center', 'Heights', 'Village', 'Highlands', 'Common'))}"
    base = rng.choice(SURNAMES + TREES + WORDS[:40])
    ending = rng.choice(
        words(
            "Hill|Corner|Corners|Village|Park|Heights|Point|Plain|Crossing|Mills|Falls|Dale|Grove"
        )
    )
    return f"{base} {ending}" if r < 0.9 else f"{base}ville"


def _surname_s(rng: random.Random) -> str:
    return f"{rng.choice(SURNAMES)}'s" if rng.random() < 0.5 else f"{rng.choice(GIVEN)}'s"


def restaurant_tags(rng: random.Random, p: Place) -> dict[str, str]:
    cuisine = rng.choice(CUISINE)
    pool = FOODS.get(cuisine)
    r = rng.random()
    if pool and r < 0.45:
        kind = rng.choice(pool)
        name = f"{p.local(rng)} {kind}" if r < 0.2 else f"{_surname_s(rng)} {kind}"
    elif r < 0.7:
        name = f"The {rng.choice(ADJ)} {rng.choice(NOUNS)}"
    elif r < 0.85:
        name = (
            f"{_surname_s(rng)} {rng.choice(('Restaurant', 'Grille', 'Kitchen', 'Tavern', 'Cafe'))}"
        )
    else:
        name = f"{rng.choice(NOUNS)} & {rng.choice(NOUNS)}"
    return {"amenity": "restaurant", "cuisine": cuisine, "name": name}


def brand_tags(
    amenity_key: str, value: str, pool: tuple[str, ...]
) -> Callable[..., dict[str, str]]:
    def make(rng: random.Random, p: Place) -> dict[str, str]:
        name = rng.choice(pool)
        return {amenity_key: value, "brand": name, "name": name}

    return make


def fast_food_tags(rng: random.Random, p: Place) -> dict[str, str]:
    if rng.random() < 0.6:
        name = rng.choice(FAST_FOOD)
        return {"amenity": "fast_food", "brand": name, "name": name}
    kind = rng.choice(words("Pizza|Roast Beef|Subs|Grill|Wings|Hot Wieners|Famous Wieners|Burgers"))
    name = f"{p.local(rng)} House of Pizza" if kind == "Pizza" else f"{_surname_s(rng)} {kind}"
    return {"amenity": "fast_food", "name": name}


def cafe_tags(rng: random.Random, p: Place) -> dict[str, str]:
    if rng.random() < 0.7:
        name = rng.choice(COFFEE)
        tags = {"amenity": "cafe", "brand": name, "name": name}
        if name == "Dunkin'":
            tags["cuisine"] = "coffee_shop;donut"
        return tags
    return {
        "amenity": "cafe",
        "name": f"{rng.choice(ADJ)} {rng.choice(('Bean', 'Cup', 'Mug'))} Cafe",
    }


def worship_tags(rng: random.Random, p: Place) -> dict[str, str]:
    denom, pattern = rng.choice(DENOMINATIONS)
    name = pattern.format(
        saint=rng.choice(SAINTS),
        lady=rng.choice(LADIES),
        town=p.local(rng),
        adj=rng.choice((p.name, *TREES[:6], "Trinity", "Grace", "Asbury")),
        epis=rng.choice(EPIS),
        span=rng.choice(SPAN),
    )
    return {
        "amenity": "place_of_worship",
        "religion": "christian",
        "denomination": denom,
        "name": name,
    }


def school_tags(rng: random.Random, p: Place) -> dict[str, str]:
    r = rng.random()
    if r < 0.4:
        name = f"{rng.choice(SURNAMES)} Elementary School"
    elif r < 0.55:
        name = f"{p.local(rng)} {rng.choice(('High School', 'Middle School', 'Elementary School'))}"
    elif r < 0.7:
        name = f"{rng.choice(TREES + WORDS[:20])} Street School"
    elif r < 0.85:
        name = f"Saint {rng.choice(SAINTS)} School"
    else:
        name = (
            f"{rng.choice(SURNAMES)} {rng.choice(('Academy', 'Early Learning Center', 'School'))}"
        )
    return {"amenity": "school", "name": name}


class _Fields(dict[str, str]):
    """The pattern fields, drawn only when a pattern uses them (``str.format_map``)."""

    def __init__(self, rng: random.Random, p: Place) -> None:
        super().__init__()
        self.rng, self.p = rng, p

    def __missing__(self, key: str) -> str:
        rng, p = self.rng, self.p
        draw: dict[str, Callable[[], str]] = {
            "s": lambda: rng.choice(SURNAMES),
            "g": lambda: rng.choice(GIVEN),
            "t": lambda: p.local(rng),
            "tree": lambda: rng.choice(TREES),
            "w": lambda: rng.choice(WORDS),
            "st": lambda: p.street(rng),
            "n": lambda: str(rng.randint(1, 99)),
            "adj": lambda: rng.choice(ADJ),
            "car": lambda: rng.choice(CAR_BRANDS),
        }
        # Not cached: "{s} & {s}" names two different people.
        return draw[key]()


def simple_tags(key: str, value: str, patterns: tuple[str, ...]) -> Callable[..., dict[str, str]]:
    def make(rng: random.Random, p: Place) -> dict[str, str]:
        return {key: value, "name": rng.choice(patterns).format_map(_Fields(rng, p))}

    return make


def peak_tags(rng: random.Random, p: Place) -> dict[str, str]:
    base = rng.choice((*SURNAMES, *TREES, "Bald", "Prospect", "Beacon", "Signal", "Chestnut"))
    return {"natural": "peak", "ele": str(rng.randint(40, 240)), "name": f"{base} Hill"}


def bus_stop_tags(rng: random.Random, p: Place) -> dict[str, str]:
    a, b = p.street(rng), p.street(rng)
    joint = rng.choice((" & ", " at ", " @ "))
    name = a if a == b else f"{a}{joint}{b}"
    return {"highway": "bus_stop", "public_transport": "platform", "name": name}


def street_tags(rng: random.Random, p: Place) -> dict[str, str]:
    kind = rng.choices(("residential", "tertiary", "secondary", "unclassified"), (80, 10, 6, 4))[0]
    return {"highway": kind, "name": p.street(rng)}


def reservoir_tags(rng: random.Random, p: Place) -> dict[str, str]:
    base = rng.choice((*SURNAMES, p.name, *TREES))
    kind = rng.choice(("Reservoir", "Pond", "Lake", "Mill Pond"))
    water = "reservoir" if kind == "Reservoir" else "lake" if kind == "Lake" else "pond"
    return {"type": "multipolygon", "natural": "water", "water": water, "name": f"{base} {kind}"}
