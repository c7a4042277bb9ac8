"""City features of an OSM extract: assembled boundaries, and approximations of the rest.

Real extracts cut boundaries at their edge and drop members; a city whose area
cannot be assembled stands at its admin centre (or the mean of its member
ways) and gets the Voronoi cell of that point, less the closed cities, flagged
``approximated`` and counted.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import shapely

from navchat.maps.geo import feature_points, voronoi_fill
from navchat.maps.hmap import MapFeature

__all__ = ["city_features"]


def city_features(
    cities: list[tuple[Any, tuple[float, float] | None]],
    way_means: dict[int, tuple[float, float]],
    bbox: tuple[float, float, float, float],
    stats: dict[str, int],
    warnings: list[str],
) -> list[MapFeature]:
    """City features (``rel`` items have the OSM reader's geometry, id, name, tags, members)."""
    stats.update(closed=0, approximated=0, dropped=0)
    seeds: list[tuple[Any, float, float, bool]] = []
    for rel, centre in cities:
        if rel.geometry is not None and not rel.geometry.is_empty:
            g = rel.geometry if rel.geometry.is_valid else shapely.make_valid(rel.geometry)
            rel.geometry = g
            if centre is None:
                pt = feature_points(np.asarray([g], dtype=object))[0]
                centre = (pt.x, pt.y)
            seeds.append((rel, centre[0], centre[1], False))
            continue
        if centre is None:
            got = [way_means[w] for w in rel.members if w in way_means]
            if not got:
                stats["dropped"] += 1
                continue
            centre = (float(np.mean([g[0] for g in got])), float(np.mean([g[1] for g in got])))
        seeds.append((rel, centre[0], centre[1], True))
    if stats["dropped"]:
        warnings.append(
            f"{stats['dropped']} admin_level=8 boundaries had no member or centre in the "
            "extract and were left out"
        )
    if not seeds:
        return []
    approx = np.asarray([s[3] for s in seeds])
    if approx.any():
        cells = voronoi_fill(
            np.asarray([s[1] for s in seeds]),
            np.asarray([s[2] for s in seeds]),
            approx,
            [s[0].geometry for s in seeds if not s[3]],
            bbox,
        )
        for i in np.flatnonzero(approx):
            seeds[i][0].geometry = cells[i]
    out = []
    for rel, x0, y0, is_approx in seeds:
        stats["approximated" if is_approx else "closed"] += 1
        out.append(
            MapFeature(
                "city",
                "relation",
                rel.osm_id,
                rel.name,
                rel.tags,
                rel.geometry,
                float(y0),
                float(x0),
                approximated=is_approx,
            )
        )
    return out
