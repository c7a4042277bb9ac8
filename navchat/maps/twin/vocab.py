"""Word lists of the Providence twin's synthetic names (New England flavoured).

Surnames of old Rhode Island and Massachusetts families and of the region's
Irish, Italian, Portuguese, French-Canadian and Vietnamese communities; the
region's chains and banks; street, church and school vocabulary. Facts of
naming, not copied text.
"""

from __future__ import annotations

__all__ = [
    "ADJ",
    "BANKS",
    "CAR_BRANDS",
    "COFFEE",
    "CONVENIENCE",
    "CUISINE",
    "DENOMINATIONS",
    "EPIS",
    "FAST_FOOD",
    "FITNESS",
    "FOODS",
    "FUEL",
    "GIVEN",
    "LADIES",
    "NOUNS",
    "PHARMACY",
    "PRESIDENTS",
    "SAINTS",
    "SPAN",
    "STREET_TYPES",
    "SUPERMARKET",
    "SURNAMES",
    "TREES",
    "VARIETY",
    "WORDS",
    "words",
]


def words(text: str) -> tuple[str, ...]:
    """Split a ``|``-separated word list."""
    return tuple(s.strip() for s in text.split("|") if s.strip())


SURNAMES = words(
    "Smith|Brown|Allen|Angell|Arnold|Greene|Olney|Whipple|Waterman|Hopkins|Williams|Carpenter"
    "|Mathewson|Fenner|Harris|Potter|Sayles|Mowry|Aldrich|Ballou|Slater|Wilbur|Dexter|Burnside"
    "|Chace|Hazard|Knight|Peck|Bradford|Winslow|Alden|Howland|Cushman|Pierce|Wood|Bowen|Brayton"
    "|Durfee|Borden|Sherman|Cole|Taft|Thayer|Fisher|Metcalf|Bullock|Kent|Read|Wheaton|Stevens"
    "|Gardner|Perry|Lippitt|Sprague|Rhodes|Barber|Cooke|Tillinghast|Jenckes|Hawkins|Gorton"
    "|Phillips|Remington|Kenyon|Babcock|Champlin|Congdon|Clarke|Stanton|Lewis|Hall|Weeden"
    "|Randall|Capron|Daggett|Cady|Farnum|Paine|Richmond|Hathaway|Leonard|Lincoln|Washburn"
    "|Hayward|Packard|Ames|Morse|Shepard|Crocker|Sturgis|Nye|Swift|Gifford|Almy|Sisson|Manchester"
    "|Coggeshall|Hammond|Briggs|Tripp|Lawton|Wilcox|Macomber|Davol|Anthony|Cranston|Dyer"
    "|Andrews|Eddy|Hunt|Keach|Mann|Sweet|Tefft|Vaughn|Ward|Young|Murphy|Sullivan|Kelly|O'Brien"
    "|McCarthy|Walsh|Ryan|Doyle|Fitzgerald|Costa|Silva|Medeiros|Souza|Pacheco|Rapoza|Amaral"
    "|Ferreira|DeLuca|Russo|Santoro|Marino|Lombardi|Caruso|Rossi|Ricci|Bianchi|Gagnon|Roy"
    "|Pelletier|Bouchard|Lavoie|Cote|Fortin|Morin|Nguyen|Tran|Pham|Martinez|Rodriguez|Garcia"
)
GIVEN = words(
    "Tony|Angelo|Sal|Joe|Mike|Nick|Frank|Carmine|Vinny|Maria|Rosa|Anna|Tom|Bill|Jack|Kathy"
    "|Linda|Susan|Mary|John|Paul|George|Pete|Manny|Jose|Luis|Ana|Elena|Sam|Dave|Bob|Jim|Nancy"
    "|Ellen|Grace|Ruth|Emma|Lucy|Henry|Arthur|Walter|Ed|Ray|Gus|Lou|Dom|Gina|Tina|Kim|Jen"
)
TREES = words(
    "Elm|Oak|Maple|Pine|Cedar|Chestnut|Walnut|Birch|Willow|Spruce|Hemlock|Ash|Beech|Poplar"
    "|Laurel|Holly|Locust|Sycamore|Juniper|Hickory|Cherry|Apple|Dogwood|Linden"
)
WORDS = words(
    "Hope|Main|High|Water|Bridge|Mill|Church|School|Spring|Summer|Winter|Pleasant|Prospect"
    "|Union|Liberty|Park|Hill|Brook|Meadow|Orchard|Forest|Highland|Summit|Glen|Ridge|Valley"
    "|River|Lake|Pond|Harbor|Bay|Shore|Cove|Stone|Rock|Fox|Deer|Eagle|Hawk|Sunset|Academy"
    "|Depot|Railroad|Market|Bank|Center|Cottage|Farm|Orchard|Greenwood|Fairview|Lakeview"
    "|Riverside|Woodland|Hillside|Crescent|Grove|Meeting|Power|Providence|Benefit|Angell"
    "|Wickenden|Atwells|Broad|Elmwood|Cranston|Westminster|Weybosset|Thayer|Blackstone"
)
PRESIDENTS = words(
    "Washington|Adams|Jefferson|Madison|Monroe|Jackson|Lincoln|Grant|Garfield|Franklin"
)
STREET_TYPES = words(
    "Street|Street|Street|Street|Avenue|Avenue|Road|Road|Road|Lane|Lane|Drive|Drive|Court"
    "|Place|Way|Circle|Terrace|Boulevard|Parkway|Trail|Path|Extension|Hill Road"
)
SAINTS = words(
    "Mary|Joseph|Patrick|Anthony|Michael|John|Paul|Peter|Francis|Ann|Teresa|Rocco|Augustine"
    "|Brendan|Bartholomew|Casimir|Adalbert|Jude|Kevin|Raymond|Thomas|Luke|Mark|Matthew|Philip"
    "|Elizabeth|Margaret|Lucy|Rose of Lima|Agnes|Cecilia|Pius|Sebastian|Edward|Charles Borromeo"
)
ADJ = words(
    "Golden|Silver|Red|Blue|Green|Old|New|Little|Happy|Lucky|Royal|Grand|Village|Harbor|Coastal"
    "|Ocean|Country|Colonial|Yankee|Liberty|Main Street|Hometown|Friendly|Family|Twin|Union"
)
NOUNS = words(
    "Anchor|Lantern|Kettle|Oyster|Lobster|Clam|Gull|Whale|Lighthouse|Barn|Mill|Wheel|Bell|Rooster"
    "|Fox|Owl|Crow|Stag|Oak|Hearth|Table|Spoon|Fork|Dory|Compass|Tide|Quahog|Grist"
)
CUISINE = words(
    "pizza|italian|american|chinese|mexican|portuguese|thai|japanese|sushi|indian|seafood"
    "|diner|breakfast|burger|sandwich|vietnamese|greek|korean|mediterranean|steak_house"
)
FOODS = {
    "pizza": words("Pizza|Pizzeria|House of Pizza|Pizza & Subs"),
    "italian": words("Trattoria|Ristorante|Italian Kitchen|Cucina"),
    "chinese": words("Golden Dragon|Panda Garden|China Inn|Great Wall|Jade Palace|Peking Garden"),
    "mexican": words("Taqueria|Cantina|Burrito|Tex-Mex Grill"),
    "portuguese": words("Portuguese Restaurant|Tasca|Marisqueira|Churrasqueira"),
    "seafood": words("Clam Shack|Seafood|Fish Market & Grill|Oyster Bar|Lobster Pot"),
    "diner": words("Diner|Luncheonette|Family Restaurant|Breakfast Nook"),
}
FAST_FOOD = words(
    "McDonald's|Subway|Burger King|Wendy's|Taco Bell|Domino's|Papa John's|Pizza Hut"
    "|Chipotle Mexican Grill|KFC|Wendy's|Five Guys|Popeyes|Friendly's|Papa Gino's|D'Angelo"
    "|Kelly's Roast Beef|Nick's Roast Beef|Sbarro|Jersey Mike's Subs"
)
COFFEE = words(
    "Dunkin'|Dunkin'|Dunkin'|Dunkin'|Dunkin'|Starbucks|Starbucks|Honey Dew Donuts|Panera Bread"
)
BANKS = words(
    "Citizens Bank|Bank of America|Santander Bank|Washington Trust|TD Bank|BayCoast Bank"
    "|Navigant Credit Union|Pawtucket Credit Union|Rockland Trust|Bank Rhode Island|Webster Bank"
    "|Eastern Bank|Coastway Community Bank|Dime Bank|Chelsea Groton Bank"
    "|Westerly Community Credit Union"
)
FUEL = words(
    "Shell|Mobil|Sunoco|Gulf|Irving|Cumberland Farms|Cumberland Farms|Speedway|Citgo|Getty|Valero"
)
PHARMACY = words(
    "CVS Pharmacy|CVS Pharmacy|CVS Pharmacy|Walgreens|Walgreens|Rite Aid|Stop & Shop Pharmacy"
)
SUPERMARKET = words(
    "Stop & Shop|Shaw's|Market Basket|Price Rite|Dave's Marketplace|Walmart Supercenter"
    "|Whole Foods Market|Trader Joe's|Aldi|Big Y|Star Market|Roche Bros.|Save-A-Lot|Seabra Foods"
)
CONVENIENCE = words("Cumberland Farms|7-Eleven|Xtra Mart|Tedeschi Food Shops|Store 24|Christy's")
VARIETY = words("Dollar Tree|Family Dollar|Dollar General|Ocean State Job Lot|Big Lots|Savers")
FITNESS = words("Planet Fitness|Crunch Fitness|Anytime Fitness|YMCA|Gold's Gym|Work Out World")
CAR_BRANDS = words("Ford|Toyota|Honda|Chevrolet|Nissan|Hyundai|Subaru|Kia|Volkswagen|Jeep|Mazda")
DENOMINATIONS = (
    ("catholic", "Saint {saint}'s Church"),
    ("catholic", "St. {saint} Parish"),
    ("catholic", "Our Lady of {lady} Church"),
    ("baptist", "{town} Baptist Church"),
    ("baptist", "First Baptist Church"),
    ("congregational", "First Congregational Church"),
    ("congregational", "{town} Congregational Church"),
    ("methodist", "{adj} United Methodist Church"),
    ("episcopal", "{epis} Episcopal Church"),
    ("lutheran", "{epis} Lutheran Church"),
    ("pentecostal", "Iglesia Pentecostal {span}"),
    ("jehovahs_witness", "Kingdom Hall of Jehovah's Witnesses"),
    ("seventh_day_adventist", "{town} Seventh-day Adventist Church"),
    ("presbyterian", "{epis} Presbyterian Church"),
)
LADIES = words("Mount Carmel|Lourdes|Fatima|Mercy|Grace|Loreto|the Rosary|Good Counsel|Czestochowa")
EPIS = words(
    "Grace|Trinity|Christ|Emmanuel|St. Paul's|St. Luke's|St. Mark's|Calvary|Redeemer|Good Shepherd"
)
SPAN = words("Fuente de Vida|El Buen Pastor|Nueva Vida|Cristo Vive|Monte Sion|La Roca")
