"""The few directed entries of a landmark graph on which a labelling can change the DFA state.

An A* over the product of a DFA and a quarter-million-landmark graph reads
one letter per edge it relaxes. Only the edges across a region boundary can
move the automaton, and a task has a few hundred of them; keeping just those
(sorted, with their letter sequences) makes a new labelling cost nothing in
proportion to the map, where arrays over all of its million entries cost
milliseconds to fill on every task.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from navchat.planner.graph import Graph
from navchat.planner.labels import EdgeLetters

__all__ = ["Crossings", "crossing_entries"]


@dataclass(frozen=True, eq=False)
class Crossings:
    """The directed entries whose reading can change the DFA state, and their letters.

    Every edge whose ends carry different letters meets a region boundary, so it
    is one of the labelling's edges with a sequence (:func:`edge_letters` reads
    every edge across a boundary); on any other entry the DFA stays where it is.
    Only these few hundred entries are kept, so a new labelling costs nothing
    in proportion to the map's million entries.

    Attributes
    ----------
    entry : ndarray of int64
        Sorted entry ids.
    ptr, length : ndarray of int64
        Per entry, its letters in ``flat`` after the first (the tail's, already read).
    flat : ndarray of int64
    hot : ndarray of bool
        Per landmark: the tail of some such entry.
    """

    entry: NDArray[np.int64]
    ptr: NDArray[np.int64]
    length: NDArray[np.int64]
    flat: NDArray[np.int64]
    hot: NDArray[np.bool_]


def crossing_entries(g: Graph, el: EdgeLetters) -> Crossings:
    """The entries of ``g`` that can change the DFA state under ``el`` (kept on ``el``)."""
    hit: tuple[Graph, Crossings] | None = getattr(el, "_crossings", None)
    if hit is not None and hit[0] is g:
        return hit[1]
    entry: list[int] = []
    ptr: list[int] = []
    length: list[int] = []
    flat: list[int] = []
    for e, seq in el.edges.items():
        for k, letters in ((g.entry_fwd[e], seq), (g.entry_bwd[e], seq[::-1])):
            entry.append(int(k))
            ptr.append(len(flat))
            length.append(len(letters) - 1)
            flat.extend(letters[1:])
    order = np.argsort(np.asarray(entry, np.int64), kind="stable")
    hot = np.zeros(g.indptr.shape[0] - 1, np.bool_)
    ent = np.asarray(entry, np.int64)[order]
    hot[g.src[ent]] = True
    out = Crossings(
        entry=ent,
        ptr=np.asarray(ptr, np.int64)[order],
        length=np.asarray(length, np.int64)[order],
        flat=np.asarray(flat, np.int64),
        hot=hot,
    )
    object.__setattr__(el, "_crossings", (g, out))
    return out
