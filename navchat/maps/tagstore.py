"""The OSM tags of a bundle's locations, read one location at a time.

A bundle keeps every location's tags as one JSON array (``tags.json``) and
where each element starts (``tags_offsets.npy``). Parsing the whole array
costs a third of a second on the 80 km map, and planning reads the tags of a
handful of locations: :class:`LazyTags` holds the checked bytes and parses an
element when it is first asked for (the whole array when it is iterated).

>>> data, offsets = encode_tags([{"name": "Vaduz"}, {}])
>>> tags = LazyTags(data, offsets, 0, 2)
>>> tags[0], len(tags), list(tags)
({'name': 'Vaduz'}, 2, [{'name': 'Vaduz'}, {}])
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Sequence
from typing import Any, overload

import numpy as np
from numpy.typing import NDArray

__all__ = ["LazyTags", "encode_tags"]


def encode_tags(tags: Sequence[dict[str, str]]) -> tuple[bytes, NDArray[np.int64]]:
    """One JSON array of ``tags`` and the byte offset of each element (plus the end)."""
    # One encoder for all: json.dumps with options makes a new one per call (half the time).
    encode = json.JSONEncoder(ensure_ascii=False, separators=(",", ":")).encode
    items = [encode(t).encode() for t in tags]
    sizes = np.fromiter((len(b) + 1 for b in items), np.int64, count=len(items))
    offsets = np.concatenate([[1], 1 + np.cumsum(sizes)]).astype(np.int64)
    return b"[" + b",".join(items) + b"]", offsets


class LazyTags(Sequence[dict[str, str]]):
    """Tags ``start .. stop`` of a bundle's JSON array, each parsed on first use.

    Parameters
    ----------
    data : bytes
        The whole ``tags.json`` (already checked against the manifest).
    offsets : ndarray of int64
        Where element ``i`` starts; element ``i`` ends one byte before ``offsets[i + 1]``.
    start, stop : int
        This level's elements.
    """

    def __init__(self, data: bytes, offsets: NDArray[np.int64], start: int, stop: int) -> None:
        self._data = data
        self._offsets = offsets
        self._start = start
        self._n = stop - start
        self._parsed: dict[int, dict[str, str]] = {}
        self._all: list[dict[str, str]] | None = None

    def __len__(self) -> int:
        return self._n

    def _one(self, i: int) -> dict[str, str]:
        if self._all is not None:
            return self._all[i]
        if i not in self._parsed:
            a = int(self._offsets[self._start + i])
            b = int(self._offsets[self._start + i + 1]) - 1
            value = json.loads(self._data[a:b])
            if not isinstance(value, dict):
                raise ValueError(f"tags.json element {self._start + i} is not an object")
            self._parsed[i] = value
        return self._parsed[i]

    def _every(self) -> list[dict[str, str]]:
        if self._all is None:
            if self._n == 0:
                self._all = []
            else:
                a = int(self._offsets[self._start])
                b = int(self._offsets[self._start + self._n]) - 1
                self._all = json.loads(b"[" + self._data[a:b] + b"]")
        return self._all

    @overload
    def __getitem__(self, i: int) -> dict[str, str]: ...
    @overload
    def __getitem__(self, i: slice) -> list[dict[str, str]]: ...
    def __getitem__(self, i: Any) -> Any:
        if isinstance(i, slice):
            return [self._one(k) for k in range(*i.indices(self._n))]
        k = int(i)
        if k < 0:
            k += self._n
        if not 0 <= k < self._n:
            raise IndexError("tag index out of range")
        return self._one(k)

    def __iter__(self) -> Iterator[dict[str, str]]:
        return iter(self._every())

    def __eq__(self, other: object) -> bool:
        # Equal to any sequence of the same tags, as the list it stands for.
        if isinstance(other, Sequence) and not isinstance(other, str | bytes):
            return len(other) == self._n and list(self) == list(other)
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]  # a list-like value: unhashable, as a list
