"""Plans and maps to files and pictures: GeoJSON, GPX, KML, QGroundControl, PNG, HTML."""
