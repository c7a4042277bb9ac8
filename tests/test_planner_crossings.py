"""The graph search reads letters only on crossing entries: none that moves the DFA is missed."""

from __future__ import annotations

import numpy as np
import pytest

from navchat.maps.store import open_map
from navchat.planner.crossings import crossing_entries
from navchat.planner.graph import graph_of
from navchat.planner.search import entry_sequences
from navchat.planner.task import prepare

TASKS = (
    (
        "(!c U b) & F(b & F(a)) & G(!d)",
        {"a": "Balzers", "b": "Ruggell", "c": "Eschen", "d": "Vaduz"},
    ),
    ("F(a) & G(!b)", {"a": "Triesenberg", "b": "Schaan"}),
    ("F(a & F(b))", {"a": "Gamprin", "b": "Mauren"}),
)


@pytest.mark.parametrize(("formula", "binds"), TASKS)
@pytest.mark.parametrize("clearance_m", [0.0, 25.0])
def test_every_entry_that_changes_the_letter_is_read(
    formula: str, binds: dict[str, str], clearance_m: float
) -> None:
    hmap = open_map("liechtenstein", progress=False)
    task = prepare(hmap, formula, binds, start="Schellenberg", clearance_m=clearance_m)
    g = graph_of(hmap.landmarks)
    cr = crossing_entries(g, task.letters)
    node = task.letters.node
    differ = np.flatnonzero(node[g.src] != node[g.indices])
    assert differ.size > 0  # the places cut the graph
    assert np.isin(differ, cr.entry).all()
    # and each kept entry reads the same letters as the dense per-entry table
    ptr, length, flat = entry_sequences(g, task.letters)
    for k, e in enumerate(cr.entry):
        dense = flat[ptr[e] : ptr[e] + length[e]]
        sparse = cr.flat[cr.ptr[k] : cr.ptr[k] + cr.length[k]]
        assert dense.tolist() == sparse.tolist()
    assert cr.hot[g.src[cr.entry]].all()
    assert int(cr.hot.sum()) == np.unique(g.src[cr.entry]).size


def test_the_bulk_query_finds_the_edges_each_region_finds_alone() -> None:
    # many places ('avoid every hospital') are labelled by one R-tree query once the tree
    # is built, one by one before: both must give every region the same edges
    from navchat.maps.derived import DerivedState
    from navchat.planner.labels import _bulk_crossings, _crossing_edges, region_of

    hmap = open_map("liechtenstein", progress=False)
    lm = hmap.landmarks
    towns = hmap.levels["city"]
    regions = [region_of(towns, i, 50.0) for i in range(len(towns))]
    regions += [region_of(lm, int(i), 150.0) for i in np.linspace(0, len(lm) - 1, 40).astype(int)]
    alone = {r.key: _crossing_edges(lm, r).tolist() for r in regions}
    saved = lm.derived
    object.__setattr__(lm, "derived", DerivedState())  # an empty cache: the bulk query fills it
    try:
        _bulk_crossings(lm, regions)
        together = {r.key: _crossing_edges(lm, r).tolist() for r in regions}
    finally:
        object.__setattr__(lm, "derived", saved)
    assert together == alone
    assert sum(map(len, alone.values())) > 100
