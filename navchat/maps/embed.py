"""What grounding needs from a map, computed once when the map is built.

:func:`describe_map` reads every named feature's kind off its OSM tags
(:func:`navchat.maps.describe.feature_kind`), groups the features into
keys (distinct name and kind), and embeds every key's name and every kind
with the sentence encoder (float16, with a progress bar). The result goes into
``hmap.extras["grounding"]``, which the bundle stores with its checksums, so a
loaded map grounds without describing or embedding its names again.

Layout of ``extras["grounding"]``::

    names, kinds          JSON lists: the keys' names, the distinct kinds
    key_kind              int32 (K,): each key's kind, an index into kinds
    key_of                int32 (N,): each location's key (-1 unnamed), the
                          levels concatenated in LEVEL_NAMES order
    name_vectors          float16 (K, 384): the keys' name embeddings
    kind_vectors          float16 (len(kinds), 384)
    exact_*, word_*,      the keys by normalised name, by name word and by
    spell_*               letters only (:class:`navchat.maps.indexes.KeyIndex`
                          fields), so grounding builds no index per process
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navchat.maps.describe import feature_kind
from navchat.maps.hmap import LEVEL_NAMES, HierarchicalMap
from navchat.maps.indexes import KeyIndex
from navchat.maps.normalize import name_forms

__all__ = ["EXTRA", "describe_map", "embed_texts", "lexical_fields"]

EXTRA = "grounding"


def embed_texts(
    texts: Sequence[str], advance: Callable[[int], None] | None = None
) -> NDArray[np.float16]:
    """Unit sentence vectors of ``texts`` as float16 (``advance(n)`` after each batch)."""
    # Straight from the model: the shared encoder's cache would keep them all as float32.
    # torch's own threads (all cores): on a quiet 2-core machine two threads embed 2,048 names
    # in 5.0-5.3 s against 7.2-8.8 s on one (they spin on each other only when other jobs
    # hold the cores).
    from navchat.minilm.encoder import sentence_embedding

    return sentence_embedding(texts, advance=advance).astype(np.float16)


def _keys(hmap: HierarchicalMap) -> tuple[list[str], list[str], list[int], NDArray[np.int32]]:
    """Keys (name, kind) of every named location, in level order, and each location's key."""
    key_of_pair: dict[tuple[str, str], int] = {}
    key_of: list[int] = []
    for level in LEVEL_NAMES:
        lv = hmap.level(level)
        for i, name in enumerate(lv.names):
            if not name:
                key_of.append(-1)
                continue
            pair = (name, feature_kind(lv.tags[i], level))
            key_of.append(key_of_pair.setdefault(pair, len(key_of_pair)))
    kinds = sorted({kind for _, kind in key_of_pair})
    kind_id = {kd: j for j, kd in enumerate(kinds)}
    names = [name for name, _ in key_of_pair]
    key_kind = [kind_id[kind] for _, kind in key_of_pair]
    return names, kinds, key_kind, np.asarray(key_of, np.int32)


def lexical_fields(names: Sequence[str]) -> dict[str, Any]:
    """The keys' lexical indexes: by normalised name, by content word, by letters only."""
    exact: dict[str, list[int]] = {}
    words: dict[str, list[int]] = {}
    spell: dict[str, list[int]] = {}
    for k, name in enumerate(names):
        norm, content, compact = name_forms(name)
        exact.setdefault(norm, []).append(k)
        for w in set(content):
            words.setdefault(w, []).append(k)
        if compact:
            spell.setdefault(compact, []).append(k)
    return {
        **KeyIndex.build(exact).fields("exact"),
        **KeyIndex.build(words).fields("word"),
        **KeyIndex.build(spell).fields("spell"),
    }


def describe_map(hmap: HierarchicalMap, *, progress: bool = True) -> dict[str, Any]:
    """Describe and embed ``hmap``'s names and kinds into ``hmap.extras["grounding"]``.

    Returns the stored dictionary (see the module docstring).

    Raises
    ------
    InternalError
        When the sentence encoder's files are missing or damaged.
    """
    names, kinds, key_kind, key_of = _keys(hmap)
    texts = [*names, *kinds]
    if progress:
        from rich.progress import Progress

        with Progress(transient=True) as bar:
            task = bar.add_task("embedding the map's names", total=len(texts))
            vecs = embed_texts(texts, lambda n: bar.advance(task, n))
    else:
        vecs = embed_texts(texts)
    stored = {
        "names": names,
        "kinds": kinds,
        "key_kind": np.asarray(key_kind, np.int32),
        "key_of": key_of,
        "name_vectors": vecs[: len(names)],
        "kind_vectors": vecs[len(names) :],
        **lexical_fields(names),
    }
    hmap.extras[EXTRA] = stored
    return stored
