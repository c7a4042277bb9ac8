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

from navchat.maps.twin_vocab import (
    ADJ,
    BANKS,
    CAR_BRANDS,
    COFFEE,
    CONVENIENCE,
    CUISINE,
    DENOMINATIONS,
    EPIS,
    FAST_FOOD,
    FITNESS,
    FOODS,
    FUEL,
    GIVEN,
    LADIES,
    NOUNS,
    PHARMACY,
    PRESIDENTS,
    SAINTS,
    SPAN,
    STREET_TYPES,
    SUPERMARKET,
    SURNAMES,
    TREES,
    VARIETY,
    WORDS,
    words,
)

__all__ = ["CATEGORIES", "Category", "Place", "neighbourhood_name", "street_name"]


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


def _restaurant(rng: random.Random, p: Place) -> dict[str, str]:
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


def _brand(amenity_key: str, value: str, pool: tuple[str, ...]) -> Callable[..., dict[str, str]]:
    def make(rng: random.Random, p: Place) -> dict[str, str]:
        name = rng.choice(pool)
        return {amenity_key: value, "brand": name, "name": name}

    return make


def _fast_food(rng: random.Random, p: Place) -> dict[str, str]:
    if rng.random() < 0.6:
        name = rng.choice(FAST_FOOD)
        return {"amenity": "fast_food", "brand": name, "name": name}
    kind = rng.choice(words("Pizza|Roast Beef|Subs|Grill|Wings|Hot Wieners|Famous Wieners|Burgers"))
    name = f"{p.local(rng)} House of Pizza" if kind == "Pizza" else f"{_surname_s(rng)} {kind}"
    return {"amenity": "fast_food", "name": name}


def _cafe(rng: random.Random, p: Place) -> dict[str, str]:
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


def _worship(rng: random.Random, p: Place) -> dict[str, str]:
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


def _school(rng: random.Random, p: Place) -> dict[str, str]:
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


def _simple(key: str, value: str, patterns: tuple[str, ...]) -> Callable[..., dict[str, str]]:
    def make(rng: random.Random, p: Place) -> dict[str, str]:
        return {key: value, "name": rng.choice(patterns).format_map(_Fields(rng, p))}

    return make


def _peak(rng: random.Random, p: Place) -> dict[str, str]:
    base = rng.choice((*SURNAMES, *TREES, "Bald", "Prospect", "Beacon", "Signal", "Chestnut"))
    return {"natural": "peak", "ele": str(rng.randint(40, 240)), "name": f"{base} Hill"}


def _bus_stop(rng: random.Random, p: Place) -> dict[str, str]:
    a, b = p.street(rng), p.street(rng)
    joint = rng.choice((" & ", " at ", " @ "))
    name = a if a == b else f"{a}{joint}{b}"
    return {"highway": "bus_stop", "public_transport": "platform", "name": name}


def _street(rng: random.Random, p: Place) -> dict[str, str]:
    kind = rng.choices(("residential", "tertiary", "secondary", "unclassified"), (80, 10, 6, 4))[0]
    return {"highway": kind, "name": p.street(rng)}


def _reservoir(rng: random.Random, p: Place) -> dict[str, str]:
    base = rng.choice((*SURNAMES, p.name, *TREES))
    kind = rng.choice(("Reservoir", "Pond", "Lake", "Mill Pond"))
    water = "reservoir" if kind == "Reservoir" else "lake" if kind == "Lake" else "pond"
    return {"type": "multipolygon", "natural": "water", "water": water, "name": f"{base} {kind}"}


@dataclass(frozen=True)
class Category:
    """A kind of landmark: how often it occurs, its geometry and its tag generator.

    ``shape`` is ``"node"``, ``"line"`` (an open way), ``"area"`` (a closed way)
    or ``"multipolygon"`` (a relation with an outer way); ``size`` its rough
    extent in metres.
    """

    weight: float
    shape: str
    size: float
    make: Callable[[random.Random, Place], dict[str, str]]


_S = _simple
CATEGORIES: tuple[Category, ...] = (
    Category(85, "node", 0, _restaurant),
    Category(55, "node", 0, _fast_food),
    Category(35, "node", 0, _cafe),
    Category(18, "node", 0, _S("amenity", "pub", ("{s}'s Pub", "The {adj} {w} Tavern", "{t} Tap"))),
    Category(40, "node", 0, _worship),
    Category(28, "node", 0, _school),
    Category(
        8, "node", 0, _S("amenity", "childcare", ("{g}'s Little Learners", "{tree} Tree Daycare"))
    ),
    Category(20, "node", 0, _brand("amenity", "bank", BANKS)),
    Category(22, "node", 0, _brand("amenity", "fuel", FUEL)),
    Category(12, "node", 0, _brand("amenity", "pharmacy", PHARMACY)),
    Category(14, "node", 0, _S("amenity", "dentist", ("{t} Family Dentistry", "Dr. {g} {s}, DMD"))),
    Category(12, "node", 0, _S("amenity", "doctors", ("{t} Family Medicine", "{s} Pediatrics"))),
    Category(
        5, "node", 0, _S("amenity", "veterinary", ("{t} Animal Hospital", "{s} Veterinary Clinic"))
    ),
    Category(4, "node", 0, _S("amenity", "post_office", ("{t} Post Office",))),
    Category(
        4, "node", 0, _S("amenity", "library", ("{s} Memorial Library", "{t} Public Library"))
    ),
    Category(5, "node", 0, _S("amenity", "fire_station", ("{t} Fire Station {n}", "Engine {n}"))),
    Category(2, "node", 0, _S("amenity", "police", ("{t} Police Department",))),
    Category(2, "node", 0, _S("amenity", "townhall", ("{t} Town Hall", "{t} City Hall"))),
    Category(
        5,
        "node",
        0,
        _S("amenity", "community_centre", ("{s} Community Center", "{t} Senior Center")),
    ),
    Category(
        18,
        "node",
        0,
        _S("amenity", "grave_yard", ("{s} Family Cemetery", "Historical Cemetery #{n}", "{s} Lot")),
    ),
    Category(
        6,
        "node",
        0,
        _S("amenity", "ice_cream", ("{s}'s Creamery", "{adj} Scoop", "{t} Frozen Custard")),
    ),
    Category(24, "node", 0, _brand("shop", "convenience", CONVENIENCE)),
    Category(
        8, "node", 0, _S("shop", "convenience", ("{st} Variety", "{s}'s Market", "{t} Mini Mart"))
    ),
    Category(12, "node", 0, _brand("shop", "supermarket", SUPERMARKET)),
    Category(
        24,
        "node",
        0,
        _S("shop", "hairdresser", ("{g}'s Hair Salon", "{adj} Cuts", "{g}'s Barber Shop")),
    ),
    Category(
        14, "node", 0, _S("shop", "beauty", ("{adj} Nails", "{t} Nail Spa", "{g}'s Beauty Bar"))
    ),
    Category(
        18,
        "node",
        0,
        _S("shop", "car_repair", ("{s} Auto Body", "{t} Auto Repair", "{g}'s Garage")),
    ),
    Category(
        14, "node", 0, _S("shop", "clothes", ("{g}'s Boutique", "{adj} Threads", "{s} & Co."))
    ),
    Category(
        11,
        "node",
        0,
        _S("shop", "alcohol", ("{t} Liquors", "{s}'s Package Store", "{st} Wine & Spirits")),
    ),
    Category(7, "node", 0, _S("shop", "bakery", ("{s}'s Bakery", "Padaria {s}", "{t} Bakery"))),
    Category(
        6, "node", 0, _S("shop", "hardware", ("{s} Hardware", "{t} True Value", "{t} Ace Hardware"))
    ),
    Category(6, "node", 0, _S("shop", "florist", ("{t} Florist", "{g}'s Flowers"))),
    Category(6, "node", 0, _S("shop", "jewelry", ("{s} Jewelers", "{t} Jewelry Exchange"))),
    Category(5, "node", 0, _S("shop", "furniture", ("{s} Furniture", "{t} Mattress & Furniture"))),
    Category(7, "node", 0, _S("shop", "dry_cleaning", ("{t} Cleaners", "{s} Dry Cleaning"))),
    Category(4, "node", 0, _S("shop", "laundry", ("{st} Laundromat", "Suds & Duds"))),
    Category(7, "node", 0, _S("shop", "car", ("{s} {car}", "{t} {car}", "{t} Motors"))),
    Category(6, "node", 0, _brand("shop", "variety_store", VARIETY)),
    Category(5, "node", 0, _S("shop", "gift", ("{t} Gift Shop", "The {adj} {w} Shoppe"))),
    Category(3, "node", 0, _S("shop", "books", ("{t} Book Shop", "{s} Books"))),
    Category(4, "node", 0, _S("shop", "pet", ("{t} Pet Supply", "{g}'s Pet Grooming"))),
    Category(3, "node", 0, _S("shop", "tyres", ("{s} Tire", "{t} Tire & Service"))),
    Category(7, "node", 0, _S("leisure", "fitness_centre", (*FITNESS,))),
    Category(
        14,
        "node",
        0,
        _S("leisure", "park", ("{s} Park", "{tree} Street Park", "{s} Memorial Park")),
    ),
    Category(
        9, "node", 0, _S("leisure", "playground", ("{s} Playground", "{tree} Street Playground"))
    ),
    Category(3, "node", 0, _S("leisure", "marina", ("{t} Marina", "{s} Boat Yard"))),
    Category(5, "node", 0, _S("tourism", "hotel", ("Hampton Inn {t}", "Courtyard {t}", "{t} Inn"))),
    Category(3, "node", 0, _S("tourism", "motel", ("{t} Motor Inn", "{adj} Motel"))),
    Category(4, "node", 0, _S("tourism", "museum", ("{t} Historical Society", "{s} House Museum"))),
    Category(5, "node", 0, _S("tourism", "artwork", ("{adj} {w}", "{s} Mural"))),
    Category(3, "node", 0, _S("tourism", "picnic_site", ("{s} Picnic Area", "{w} Picnic Grove"))),
    Category(
        11,
        "node",
        0,
        _S(
            "historic",
            "memorial",
            ("{t} Veterans Memorial", "{s} Memorial", "{t} Soldiers' Monument"),
        ),
    ),
    Category(5, "node", 0, _S("historic", "building", ("{s} House", "{s} Homestead", "{s} Mill"))),
    Category(14, "node", 0, _peak),
    Category(12, "node", 0, _S("place", "locality", ("{s} Corner", "{s} Corners", "{tree} Swamp"))),
    Category(8, "node", 0, _S("place", "hamlet", ("{s}ville", "{s} Village", "{s} Hollow"))),
    Category(3, "node", 0, _S("place", "square", ("{s} Square", "{t} Square"))),
    Category(70, "node", 0, _bus_stop),
    Category(
        26,
        "node",
        0,
        _S("office", "company", ("{s} & {s}, LLP", "{s} Insurance Agency", "{s} Realty")),
    ),
    Category(4, "node", 0, _S("craft", "carpenter", ("{s} Woodworking", "{s} & Sons"))),
    Category(2, "node", 0, _S("man_made", "water_tower", ("{t} Water Tower",))),
    Category(38, "line", 400, _street),
    Category(3, "line", 300, _S("waterway", "stream", ("{s} Brook", "{tree} Brook", "{s} River"))),
    Category(2, "line", 600, _S("highway", "path", ("{s} Trail", "{w} Trail", "{t} Bike Path"))),
    Category(4, "area", 150, _S("leisure", "park", ("{s} Park", "{t} Town Common", "{s} Field"))),
    Category(4, "area", 200, _S("natural", "water", ("{s} Pond", "{tree} Pond", "{t} Mill Pond"))),
    Category(3, "area", 120, _school),
    Category(2, "area", 40, _worship),
    Category(
        2,
        "area",
        150,
        _S("landuse", "cemetery", ("{s} Cemetery", "{t} Cemetery", "North Burial Ground")),
    ),
    Category(2, "area", 50, _S("building", "yes", ("{s} Building", "{s} Hall", "{t} Mill"))),
    Category(1.5, "area", 90, _S("leisure", "pitch", ("{s} Field", "{t} Little League Field"))),
    Category(
        1, "area", 120, _S("shop", "mall", ("{t} Plaza", "{s} Shopping Center", "{w} Crossing"))
    ),
    Category(
        0.7,
        "area",
        300,
        _S("leisure", "nature_reserve", ("{s} Preserve", "{s} Woods", "{w} Conservation Area")),
    ),
    Category(
        0.3, "area", 600, _S("leisure", "golf_course", ("{t} Country Club", "{s} Golf Course"))
    ),
    Category(1.2, "multipolygon", 500, _reservoir),
)
