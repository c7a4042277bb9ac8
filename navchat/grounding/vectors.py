"""Sentence embeddings of a map's names and kinds: read from the bundle, or made on demand.

A map built through the cache (:func:`navchat.maps.store.open_map`) carries
the embedding of every distinct name and kind, computed once at build
(:mod:`navchat.maps.embed`) and stored as float16 in the bundle, so a
query embeds only itself. A map built in memory (tests, ``build_map``)
has none; its names are then embedded when first recalled, and kept.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from navchat.grounding.encoder import SentenceEncoder

__all__ = ["KeyVectors", "normalized"]

Vectors = NDArray[np.float32]


class KeyVectors:
    """Unit vectors for names, kinds and queries.

    Parameters
    ----------
    stored : dict, optional
        ``{"names": list[str], "name_vectors": (N, 384) float16, "kinds":
        list[str], "kind_vectors": (K, 384) float16}`` from the bundle.
    encoder : SentenceEncoder, optional
        Used for queries and for texts not stored; loaded on first use.
    """

    def __init__(
        self, stored: dict[str, Any] | None = None, encoder: SentenceEncoder | None = None
    ) -> None:
        self._encoder = encoder
        # text -> row, names before kinds; of equal texts the first row is read (a dict
        # made from the reversed pairs keeps the last it is given: the first)
        self._tables: list[tuple[dict[str, int], NDArray[Any]]] = []
        if stored:
            for texts, vecs in (
                (stored["names"], stored["name_vectors"]),
                (stored["kinds"], stored["kind_vectors"]),
            ):
                rows = dict(zip(reversed(texts), range(len(texts) - 1, -1, -1), strict=True))
                self._tables.append((rows, vecs))

    @property
    def encoder(self) -> SentenceEncoder:
        """The sentence encoder (the process-wide one, loaded on first use)."""
        if self._encoder is None:
            # Imported here: the weights take a tenth of a second; exact names never need them.
            from navchat.grounding.encoder import SentenceEncoder

            self._encoder = SentenceEncoder.shared()
        return self._encoder

    @property
    def stored(self) -> int:
        """How many texts have a stored vector."""
        return len(set().union(*(rows for rows, _ in self._tables)))

    def _stored_vector(self, text: str) -> NDArray[Any] | None:
        for rows, vecs in self._tables:
            i = rows.get(text)
            if i is not None:
                return np.asarray(vecs[i])
        return None

    def encode(self, texts: Sequence[str]) -> Vectors:
        """Unit vectors for ``texts``, stored ones read, the others embedded."""
        out = np.zeros((len(texts), 384), np.float32)
        missing = []
        for i, t in enumerate(texts):
            vec = self._stored_vector(t)
            if vec is None:
                missing.append(i)
            else:
                out[i] = vec
        if missing:
            out[missing] = self.encoder.encode([texts[i] for i in missing])
        return out


def normalized(vecs: Vectors) -> Vectors:
    """Rows scaled to unit length (zero rows stay zero)."""
    norm = np.linalg.norm(vecs, axis=1, keepdims=True)
    return np.asarray(vecs / np.maximum(norm, 1e-9), np.float32)
