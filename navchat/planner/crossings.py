"""The few directed entries of a landmark graph on which a labelling can change the DFA state.

An A* over the product of a DFA and a quarter-million-landmark graph reads
one letter per edge it relaxes. Only the edges across a region boundary can
move the automaton, and a task has a few hundred of them; keeping just those
(sorted, with their letter sequences) makes a new labelling cost nothing in
proportion to the map, where arrays over all of its million entries cost
milliseconds to fill on every task.
"""

from __future__ import annotations

import itertools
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
    # per edge with a sequence, its entry each way and the letters after the first: the
    # forward ones, then the backward ones (the sequence reversed), edge after edge
    edge = np.fromiter(el.edges.keys(), np.int64, count=len(el.edges))
    seqs = list(el.edges.values())
    size = np.fromiter(map(len, seqs), np.int64, count=len(seqs))
    letters = np.fromiter(itertools.chain.from_iterable(seqs), np.int64, count=int(size.sum()))
    first = np.cumsum(size) - size  # where each sequence starts in ``letters``
    inner = size - 1  # letters read after the tail's
    ptr_fwd = np.cumsum(2 * inner) - 2 * inner
    entry = np.stack([g.entry_fwd[edge], g.entry_bwd[edge]], axis=1).ravel()
    ptr_all = np.stack([ptr_fwd, ptr_fwd + inner], axis=1).ravel()
    length = np.repeat(inner, 2)
    which = np.repeat(np.arange(edge.size), inner)  # the edge of every letter kept
    step = np.arange(which.size) - np.repeat(np.cumsum(inner) - inner, inner)
    fwd = letters[first[which] + 1 + step]
    bwd = letters[first[which] + inner[which] - 1 - step]
    flat = np.empty(2 * which.size, np.int64)
    out_fwd = ptr_fwd[which] + step
    flat[out_fwd] = fwd
    flat[out_fwd + inner[which]] = bwd
    order = np.argsort(entry, kind="stable")
    hot = np.zeros(g.indptr.shape[0] - 1, np.bool_)
    ent = np.asarray(entry, np.int64)[order]
    hot[g.src[ent]] = True
    out = Crossings(entry=ent, ptr=ptr_all[order], length=length[order], flat=flat, hot=hot)
    object.__setattr__(el, "_crossings", (g, out))
    return out
