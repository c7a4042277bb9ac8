"""Exports of a plan record: what GIS tools and QGroundControl would read."""

import json
import xml.etree.ElementTree as ET

import pytest

from navchat.errors import BadInputError
from navchat.output.exports import export_plan, to_geojson, to_gpx, to_kml, to_qgc_plan

RECORD = {
    "status": "ok",
    "utterance": "go to Pawtucket & avoid <Cumberland>",
    "lifted": "!b U a",
    "start": {"lat": 41.82616165, "lon": -71.40328014},
    "waypoints": [
        {
            "lat": 41.85,
            "lon": -71.39,
            "name": "Main Street",
            "osm_type": "node",
            "osm_id": 7,
            "level": "landmark",
            "labels": [],
        },
        {
            "lat": 41.8787,
            "lon": -71.3826,
            "name": "Pawtucket",
            "osm_type": "node",
            "osm_id": 9,
            "level": "landmark",
            "labels": ["a"],
        },
    ],
    "length_m": 6000.0,
    "accept_radius_m": 25,
}


def test_geojson_route_and_points_in_lon_lat_order() -> None:
    doc = json.loads(to_geojson(RECORD))
    route = doc["features"][0]
    assert route["geometry"]["type"] == "LineString"
    assert route["geometry"]["coordinates"][0] == [-71.40328014, 41.82616165]
    assert len(route["geometry"]["coordinates"]) == 3
    assert doc["features"][1]["properties"]["role"] == "start"
    last = doc["features"][-1]
    assert last["properties"]["name"] == "Pawtucket" and last["properties"]["labels"] == ["a"]
    assert last["properties"]["order"] == 2 and last["properties"]["osm_id"] == 9


def test_geojson_route_says_the_clearance_kept() -> None:
    banded = {**RECORD, "clearance_m": 25.0, "min_clearance_m": 144.2}
    props = json.loads(to_geojson(banded))["features"][0]["properties"]
    assert props["clearance_m"] == 25.0 and props["min_clearance_m"] == 144.2


def test_gpx_and_kml_are_well_formed_xml_with_every_point() -> None:
    gpx = ET.fromstring(to_gpx(RECORD))
    ns = {"g": "http://www.topografix.com/GPX/1/1"}
    pts = gpx.findall(".//g:rtept", ns)
    assert [p.find("g:name", ns).text for p in pts] == ["start", "Main Street", "Pawtucket"]
    assert float(pts[-1].get("lat")) == pytest.approx(41.8787)
    kml = ET.fromstring(to_kml(RECORD))
    k = {"k": "http://www.opengis.net/kml/2.2"}
    line = kml.find(".//k:LineString/k:coordinates", k).text.split()
    assert len(line) == 3 and line[0].startswith("-71.4032801")


def test_qgc_plan_takes_off_at_start_then_flies_waypoints() -> None:
    plan = json.loads(to_qgc_plan(RECORD, altitude_m=80))
    assert plan["fileType"] == "Plan"
    items = plan["mission"]["items"]
    assert [i["command"] for i in items] == [22, 16, 16]
    assert items[2]["params"][4:] == [41.8787, -71.3826, 80]
    assert items[1]["params"][1] == 25  # acceptance radius from the record
    assert plan["mission"]["plannedHomePosition"][:2] == [41.82616165, -71.40328014]


def test_export_errors_are_bad_input() -> None:
    with pytest.raises(BadInputError, match="unknown export format"):
        export_plan(RECORD, "shapefile")
    with pytest.raises(BadInputError, match="not a successful plan"):
        export_plan({"status": "error", "error": {}}, "gpx")
    with pytest.raises(BadInputError, match="malformed"):
        export_plan({"status": "ok", "start": {"lat": 1}}, "kml")
    with pytest.raises(BadInputError, match="altitude"):
        to_qgc_plan(RECORD, altitude_m=0)
