"""The kinds of landmark the Providence twin places, with their weights, shapes and tags.

The weights follow the mix of named OSM objects in southern New England (see
:mod:`navchat.maps.twin.names`, whose generators write each kind's tags).
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import dataclass

from navchat.maps.twin.names import (
    Place,
    brand_tags,
    bus_stop_tags,
    cafe_tags,
    fast_food_tags,
    peak_tags,
    reservoir_tags,
    restaurant_tags,
    school_tags,
    simple_tags,
    street_tags,
    worship_tags,
)
from navchat.maps.twin.vocab import (
    BANKS,
    CONVENIENCE,
    FITNESS,
    FUEL,
    PHARMACY,
    SUPERMARKET,
    VARIETY,
)

__all__ = ["CATEGORIES", "Category"]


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


_S = simple_tags
CATEGORIES: tuple[Category, ...] = (
    Category(85, "node", 0, restaurant_tags),
    Category(55, "node", 0, fast_food_tags),
    Category(35, "node", 0, cafe_tags),
    Category(18, "node", 0, _S("amenity", "pub", ("{s}'s Pub", "The {adj} {w} Tavern", "{t} Tap"))),
    Category(40, "node", 0, worship_tags),
    Category(28, "node", 0, school_tags),
    Category(
        8, "node", 0, _S("amenity", "childcare", ("{g}'s Little Learners", "{tree} Tree Daycare"))
    ),
    Category(20, "node", 0, brand_tags("amenity", "bank", BANKS)),
    Category(22, "node", 0, brand_tags("amenity", "fuel", FUEL)),
    Category(12, "node", 0, brand_tags("amenity", "pharmacy", PHARMACY)),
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
    Category(24, "node", 0, brand_tags("shop", "convenience", CONVENIENCE)),
    Category(
        8, "node", 0, _S("shop", "convenience", ("{st} Variety", "{s}'s Market", "{t} Mini Mart"))
    ),
    Category(12, "node", 0, brand_tags("shop", "supermarket", SUPERMARKET)),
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
    Category(6, "node", 0, brand_tags("shop", "variety_store", VARIETY)),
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
    Category(14, "node", 0, peak_tags),
    Category(12, "node", 0, _S("place", "locality", ("{s} Corner", "{s} Corners", "{tree} Swamp"))),
    Category(8, "node", 0, _S("place", "hamlet", ("{s}ville", "{s} Village", "{s} Hollow"))),
    Category(3, "node", 0, _S("place", "square", ("{s} Square", "{t} Square"))),
    Category(70, "node", 0, bus_stop_tags),
    Category(
        26,
        "node",
        0,
        _S("office", "company", ("{s} & {s}, LLP", "{s} Insurance Agency", "{s} Realty")),
    ),
    Category(4, "node", 0, _S("craft", "carpenter", ("{s} Woodworking", "{s} & Sons"))),
    Category(2, "node", 0, _S("man_made", "water_tower", ("{t} Water Tower",))),
    Category(38, "line", 400, street_tags),
    Category(3, "line", 300, _S("waterway", "stream", ("{s} Brook", "{tree} Brook", "{s} River"))),
    Category(2, "line", 600, _S("highway", "path", ("{s} Trail", "{w} Trail", "{t} Bike Path"))),
    Category(4, "area", 150, _S("leisure", "park", ("{s} Park", "{t} Town Common", "{s} Field"))),
    Category(4, "area", 200, _S("natural", "water", ("{s} Pond", "{tree} Pond", "{t} Mill Pond"))),
    Category(3, "area", 120, school_tags),
    Category(2, "area", 40, worship_tags),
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
    Category(1.2, "multipolygon", 500, reservoir_tags),
)
