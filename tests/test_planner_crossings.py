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
