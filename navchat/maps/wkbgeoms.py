"""Geometries kept as WKB until they are wanted: the bundle's landmarks, decoded on first use.

Decoding the 250k landmark geometries of the 80 km map takes a quarter of a
second (one Python object each), and a plan reads a handful of them: a
bundle's level holds its WKB (:class:`DeferredGeometries`) and the
:class:`Geometries` descriptor of ``Level.geometry`` decodes them all the
first time the array is read; ``Level.geometry_at(i)`` decodes one alone.
"""

from __future__ import annotations

import itertools
import threading
from typing import Any

import numpy as np
import shapely
from numpy.typing import NDArray

__all__ = ["DeferredGeometries", "Geometries"]

_DECODE = threading.Lock()


class Geometries:
    """The ``Level.geometry`` field: an object array, decoded from WKB on first read if need be."""

    def __set_name__(self, owner: type, name: str) -> None:
        self._attr = f"_{name}"

    def __get__(self, obj: Any, owner: Any = None) -> NDArray[np.object_]:
        if obj is None:
            raise AttributeError(self._attr)  # no default for the dataclass field
        value = obj.__dict__[self._attr]
        if isinstance(value, np.ndarray):
            return value
        with _DECODE:
            if not isinstance(obj.__dict__[self._attr], np.ndarray):
                obj.__dict__[self._attr] = np.asarray(value.decode(), dtype=object)
        decoded: NDArray[np.object_] = obj.__dict__[self._attr]
        return decoded

    def __set__(self, obj: Any, value: NDArray[np.object_] | DeferredGeometries) -> None:
        obj.__dict__[self._attr] = value


class DeferredGeometries:
    """WKB geometries decoded when asked for: all at once, or one by one.

    Parameters
    ----------
    blob : bytes
        The WKB of every geometry, concatenated (already checked).
    offsets : ndarray of int64
        Where each of these geometries starts in ``blob``, and where the last ends.
    """

    def __init__(self, blob: bytes, offsets: NDArray[np.int64]) -> None:
        self._blob, self._offsets = blob, offsets
        # each one read alone is kept: the same object every time (shapely keeps a prepared
        # geometry's index on the object, so the planner prepares it once)
        self._one: dict[int, Any] = {}

    def __len__(self) -> int:
        return int(self._offsets.shape[0]) - 1

    def decode(self) -> NDArray[np.object_]:
        """Every geometry, as an object array."""
        bounds = self._offsets.tolist()
        chunks = np.empty(len(self), dtype=object)
        chunks[:] = [self._blob[a:b] for a, b in itertools.pairwise(bounds)]
        out = np.asarray(shapely.from_wkb(chunks), dtype=object) if len(self) else chunks
        for i, geom in self._one.items():
            out[i] = geom
        return out

    def one(self, index: int) -> Any:
        """Geometry ``index`` alone."""
        if index not in self._one:
            a, b = int(self._offsets[index]), int(self._offsets[index + 1])
            self._one[index] = shapely.from_wkb(self._blob[a:b])
        return self._one[index]
