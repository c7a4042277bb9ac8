"""Draw a hierarchical map like the paper's Figure 2.

Four panels: the landmark level (a partial view around the centre, points
coloured by the city H puts them in), the neighbourhood level, the city
level (approximated boundaries dashed), and the merged hierarchy as three
stacked planes with the H links between them.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from numpy.typing import NDArray

from navchat.errors import MapError
from navchat.maps.hmap import HierarchicalMap, Level

__all__ = ["render_map"]

_LEVEL_COLOURS = {"landmark": "#1f77b4", "neighbourhood": "#2ca02c", "city": "#d62728"}
_MAX_LANDMARKS_VIEW = 2500
_MAX_LINKS = 400


def _edges_in(lv: Level, mask: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Segments ``(E, 2, 2)`` in lon/lat of the edges with both ends in ``mask``."""
    e = np.asarray(lv.edges)
    if e.shape[0] == 0:
        return np.zeros((0, 2, 2))
    keep = mask[e[:, 0]] & mask[e[:, 1]]
    e = e[keep]
    return np.stack(
        [
            np.column_stack([lv.lon[e[:, 0]], lv.lat[e[:, 0]]]),
            np.column_stack([lv.lon[e[:, 1]], lv.lat[e[:, 1]]]),
        ],
        axis=1,
    )


def _draw_polygons(
    ax: Any, geoms: Any, *, colours: list[Any], alpha: float, dashed: Any = None
) -> None:
    for i, g in enumerate(geoms):
        if g is None or shapely.get_type_id(g) not in (3, 6, 7):
            continue
        for part in shapely.get_parts(g):
            if shapely.get_type_id(part) != 3:
                continue
            x, y = part.exterior.xy
            ax.fill(x, y, color=colours[i % len(colours)], alpha=alpha, lw=0)
            style = "--" if dashed is not None and dashed[i] else "-"
            ax.plot(x, y, style, color="0.35", lw=0.6)


def _landmark_window(hmap: HierarchicalMap) -> NDArray[np.bool_]:
    """The landmarks nearest the centre, at most :data:`_MAX_LANDMARKS_VIEW`."""
    lm = hmap.landmarks
    if len(lm) <= _MAX_LANDMARKS_VIEW:
        return np.ones(len(lm), bool)
    idx, _ = lm.nearest(hmap.center[0], hmap.center[1], k=_MAX_LANDMARKS_VIEW)
    mask = np.zeros(len(lm), bool)
    mask[idx] = True
    return mask


def _setup(ax: Any, title: str, lat0: float) -> None:
    ax.set_title(title, fontsize=11)
    ax.set_aspect(1.0 / max(np.cos(np.radians(lat0)), 0.1))
    ax.set_xlabel("longitude", fontsize=8)
    ax.set_ylabel("latitude", fontsize=8)
    ax.tick_params(labelsize=7)


def _draw_level(
    ax: Any,
    lv: Level,
    palette: list[Any],
    *,
    alpha: float,
    width: float,
    size: float,
    label_limit: int,
    dashed: bool = False,
) -> None:
    """One level's geometries, Delaunay edges and points, named when few enough to read."""
    from matplotlib.collections import LineCollection

    _draw_polygons(
        ax, lv.geometry, colours=palette, alpha=alpha, dashed=lv.approximated if dashed else None
    )
    edges = list(_edges_in(lv, np.ones(len(lv), bool)))
    ax.add_collection(LineCollection(edges, colors="k", linewidths=width))
    ax.scatter(lv.lon, lv.lat, s=size, color=_LEVEL_COLOURS[lv.name], zorder=3)
    if len(lv) <= label_limit:
        for i in range(len(lv)):
            ax.annotate(
                lv.names[i], (lv.lon[i], lv.lat[i]), fontsize=6, xytext=(2, 2),
                textcoords="offset points",
            )  # fmt: skip


def _landmark_panel(
    ax: Any, hmap: HierarchicalMap, mask: NDArray[np.bool_], palette: list[Any]
) -> None:
    """Landmarks near the centre, coloured by their city (H)."""
    from matplotlib.collections import LineCollection

    lm, lat0 = hmap.levels["landmark"], hmap.center[0]
    seg = _edges_in(lm, mask)
    ax.add_collection(LineCollection(list(seg), colors="0.6", linewidths=0.3))
    city_of = lm.parents.get("city", np.full(len(lm), -1))[mask]
    colours = np.asarray(
        [palette[c % len(palette)] if c >= 0 else (0.4, 0.4, 0.4) for c in city_of]
    )
    if mask.any():
        ax.scatter(lm.lon[mask], lm.lat[mask], s=4, c=colours, zorder=3)
    view = "all" if mask.all() else f"{int(mask.sum()):,} nearest the centre"
    _setup(ax, f"landmark level: {len(lm):,} locations ({view}), colour = city", lat0)
    if mask.sum() > 20:
        # Robust limits: a few far-flung centroids (long rivers, roads) would shrink the view.
        lo = np.percentile(np.column_stack([lm.lon[mask], lm.lat[mask]]), 0.5, axis=0)
        hi = np.percentile(np.column_stack([lm.lon[mask], lm.lat[mask]]), 99.5, axis=0)
        pad = (hi - lo) * 0.05 + 1e-4
        ax.set_xlim(lo[0] - pad[0], hi[0] + pad[0])
        ax.set_ylim(lo[1] - pad[1], hi[1] + pad[1])
    else:
        ax.autoscale_view()


def _hierarchy_panel(ax3d: Any, hmap: HierarchicalMap, mask: NDArray[np.bool_]) -> None:
    """The merged hierarchy: three planes and the H links between them."""
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    lm, nb, ct = hmap.levels["landmark"], hmap.levels["neighbourhood"], hmap.levels["city"]
    z = {"landmark": 0.0, "neighbourhood": 1.0, "city": 2.0}
    rng = np.random.default_rng(0)
    # Over the whole map a random sample of landmarks shows H better than the centre view.
    mask3d = mask.copy()
    if len(lm) > _MAX_LANDMARKS_VIEW:
        mask3d[:] = False
        mask3d[rng.choice(len(lm), _MAX_LANDMARKS_VIEW, replace=False)] = True
    for lv in (lm, nb, ct):
        sel = mask3d if lv is lm else np.ones(len(lv), bool)
        if sel.any():
            ax3d.scatter(
                lv.lon[sel],
                lv.lat[sel],
                z[lv.name],
                s=3 if lv is lm else 12,
                color=_LEVEL_COLOURS[lv.name],
                label=f"{lv.name} ({len(lv):,})",
                depthshade=False,
            )
        seg2 = _edges_in(lv, sel)[:: max(1, len(lv.edges) // 3000)]
        if len(seg2):
            seg3 = np.concatenate([seg2, np.full((*seg2.shape[:2], 1), z[lv.name])], axis=2)
            ax3d.add_collection3d(Line3DCollection(list(seg3), colors="0.7", linewidths=0.3))
    for child, parent in ((lm, "neighbourhood"), (lm, "city"), (nb, "city")):
        par = child.parents.get(parent)
        if par is None:
            continue
        idx = np.flatnonzero((par >= 0) & (mask3d if child is lm else True))
        if idx.size > _MAX_LINKS:
            idx = np.sort(rng.choice(idx, _MAX_LINKS, replace=False))
        up = hmap.levels[parent]
        j = par[idx]
        links = np.stack(
            [
                np.column_stack([child.lon[idx], child.lat[idx], np.full(idx.size, z[child.name])]),
                np.column_stack([up.lon[j], up.lat[j], np.full(idx.size, z[parent])]),
            ],
            axis=1,
        )
        ax3d.add_collection3d(
            Line3DCollection(list(links), colors=_LEVEL_COLOURS[parent], linewidths=0.3, alpha=0.5)
        )


def render_map(hmap: HierarchicalMap, out: str | os.PathLike[str], *, dpi: int = 130) -> Path:
    """Write a four-panel PNG picture of ``hmap`` to ``out``.

    Raises
    ------
    MapError
        When the file cannot be written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    nb, ct = hmap.levels["neighbourhood"], hmap.levels["city"]
    lat0 = hmap.center[0]
    palette = list(plt.get_cmap("tab20").colors)  # type: ignore[attr-defined]
    fig = plt.figure(figsize=(14, 12))
    axes = [fig.add_subplot(2, 2, i + 1) for i in range(3)]
    ax3d = fig.add_subplot(2, 2, 4, projection="3d")

    mask = _landmark_window(hmap)
    _landmark_panel(axes[0], hmap, mask, palette)

    # 2. Neighbourhoods with their geometries.
    ax = axes[1]
    _draw_level(ax, nb, palette, alpha=0.25, width=0.6, size=14, label_limit=30)
    _setup(
        ax, f"neighbourhood level: {len(nb):,} locations, {int(nb.edges.shape[0]):,} edges", lat0
    )
    ax.autoscale_view()

    # 3. Cities; approximated boundaries dashed.
    ax = axes[2]
    _draw_level(ax, ct, palette, alpha=0.3, width=0.8, size=20, label_limit=40, dashed=True)
    closed = int((~ct.approximated).sum())
    title = (
        f"city level: {len(ct)} cities ({closed} closed, {len(ct) - closed} approximated, dashed)"
    )
    _setup(ax, title if len(ct) else "city level: empty (no admin_level=8 boundary)", lat0)
    ax.autoscale_view()

    _hierarchy_panel(ax3d, hmap, mask)
    ax3d.set_zticks([0, 1, 2], ["landmark", "neighbourhood", "city"], fontsize=8)
    ax3d.tick_params(labelsize=6)
    ax3d.set_title("hierarchical map: levels and containment links (H)", fontsize=11)
    ax3d.legend(fontsize=7, loc="upper left")
    src = Path(hmap.source.get("path", "map")).name
    fig.suptitle(
        f"nav-chat hierarchical map of {src}   (© OpenStreetMap contributors)", fontsize=13
    )
    fig.tight_layout()
    path = Path(out)
    try:
        fig.savefig(path, dpi=dpi)
    except OSError as err:
        msg = f"cannot write {path}: {err.strerror or err}"
        raise MapError(msg) from None
    finally:
        plt.close(fig)
    return path
