"""Indexes derived from a map's levels, built once at map build and kept in its bundle.

Planning needs them in every process, and building them from the levels
costs more than reading them back (0.2 s for the 250k-landmark graph's entry
order, 0.2 s for the name index, 0.1 s for the edge boxes):

- the **CSR order** of a level's graph: its directed entries (every edge
  ``(i, j)`` as ``i → j`` then every edge as ``j → i``, entry ``e`` or
  ``m + e``) sorted by (source, target), and the row pointers;
- the **edge boxes**: ``(minlon, minlat, maxlon, maxlat)`` of every edge;
- the **name index**: every normalised name (:func:`navchat.maps.normalize.normalize_name`)
  of a level and the locations that carry it.

Each is kept on the level (``Level.derived``): read from the bundle when the
map was loaded from one (:func:`attach`), else built on first use.
:func:`index_fields` gives what a bundle stores, under the extra ``"index"``.

>>> import numpy as np
>>> ix = NameIndex.build(["Vaduz", "", "the Vaduz", "Schaan."])
>>> ix.get("vaduz"), ix.get("schaan"), ix.get("triesen")
([0, 2], [3], None)
"""

from __future__ import annotations

import bisect
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navchat.errors import MapError
from navchat.maps.hmap import LEVEL_NAMES, HierarchicalMap, Level
from navchat.maps.normalize import normalize_name

__all__ = [
    "EXTRA",
    "KeyIndex",
    "NameIndex",
    "attach",
    "csr_order",
    "edge_boxes",
    "index_fields",
    "name_index",
]

EXTRA = "index"


@dataclass(frozen=True, eq=False)
class NameIndex:
    """Normalised names of one level, sorted, each with the locations carrying it.

    Attributes
    ----------
    keys : list of str
        The distinct normalised names, sorted.
    indptr : ndarray of int64, shape (len(keys) + 1,)
        ``rows[indptr[k]:indptr[k + 1]]`` are the locations named ``keys[k]``.
    rows : ndarray of int32
        Location indices, ascending within each name.
    """

    keys: list[str]
    indptr: NDArray[np.int64]
    rows: NDArray[np.int32]

    @classmethod
    def build(cls, names: Sequence[str]) -> NameIndex:
        """Index ``names`` (empty names are left out)."""
        # A map repeats its names (a town's name on its streets, stops and schools): once each.
        norm = {n: normalize_name(n) for n in set(names) if n}
        by_key: dict[str, list[int]] = {}
        for i, name in enumerate(names):
            if name and (key := norm[name]):
                by_key.setdefault(key, []).append(i)
        keys = sorted(by_key)
        sizes = np.fromiter((len(by_key[k]) for k in keys), np.int64, count=len(keys))
        indptr = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
        rows = np.fromiter((i for k in keys for i in by_key[k]), np.int32, count=int(indptr[-1]))
        return cls(keys, indptr, rows)

    def _at(self, key: str) -> int:
        k = bisect.bisect_left(self.keys, key)
        return k if k < len(self.keys) and self.keys[k] == key else -1

    def get(self, key: str) -> list[int] | None:
        """The locations whose normalised name is ``key``, ascending; None when none is."""
        k = self._at(key)
        if k < 0:
            return None
        return self.rows[self.indptr[k] : self.indptr[k + 1]].tolist()

    def first(self, k: int) -> int:
        """The first location named ``keys[k]``."""
        return int(self.rows[self.indptr[k]])

    def __iter__(self) -> Iterator[str]:
        return iter(self.keys)

    def __len__(self) -> int:
        return len(self.keys)


class KeyIndex(Mapping[str, NDArray[np.int64]]):
    """A read-only inverted index: sorted texts, each with its ascending row numbers.

    What a bundle stores of a ``dict[str, list[int]]``: the keys (JSON) and two
    arrays, so that loading it builds no dictionary.

    >>> ix = KeyIndex.build({"b": [2, 0], "a": [1]})
    >>> list(ix), ix["b"].tolist(), "c" in ix
    (['a', 'b'], [0, 2], False)
    """

    def __init__(self, keys: list[str], indptr: NDArray[np.int64], rows: NDArray[np.int32]) -> None:
        self.texts, self.indptr, self.rows = keys, indptr, rows

    @classmethod
    def build(cls, pairs: Mapping[str, Sequence[int]]) -> KeyIndex:
        """From key → rows."""
        keys = sorted(pairs)
        sizes = np.fromiter((len(pairs[k]) for k in keys), np.int64, count=len(keys))
        indptr = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
        rows = np.fromiter((i for k in keys for i in sorted(pairs[k])), np.int32,
                           count=int(indptr[-1]))  # fmt: skip
        return cls(keys, indptr, rows)

    def fields(self, prefix: str) -> dict[str, Any]:
        """The bundle fields ``<prefix>_keys``, ``<prefix>_indptr`` and ``<prefix>_rows``."""
        return {f"{prefix}_keys": list(self.texts), f"{prefix}_indptr": self.indptr,
                f"{prefix}_rows": self.rows}  # fmt: skip

    @classmethod
    def stored(cls, fields: Mapping[str, Any], prefix: str, n_rows: int) -> KeyIndex | None:
        """The index kept under ``prefix``, or None when absent or not fitting ``n_rows`` rows."""
        try:
            keys = fields[f"{prefix}_keys"]
            indptr = np.asarray(fields[f"{prefix}_indptr"], np.int64)
            rows = np.asarray(fields[f"{prefix}_rows"])
        except KeyError:
            return None
        ok = isinstance(keys, list) and indptr.shape == (len(keys) + 1,)
        ok = ok and int(indptr[0]) == 0 and rows.shape == (int(indptr[-1]),)
        ok = ok and bool(np.all(np.diff(indptr) >= 0))
        ok = ok and (rows.size == 0 or (int(rows.min()) >= 0 and int(rows.max()) < n_rows))
        return cls(keys, indptr, rows) if ok else None

    def _at(self, key: str) -> int:
        k = bisect.bisect_left(self.texts, key)
        return k if k < len(self.texts) and self.texts[k] == key else -1

    def row_range(self, k: int) -> NDArray[np.int64]:
        """The rows of ``texts[k]``."""
        return self.rows[self.indptr[k] : self.indptr[k + 1]].astype(np.int64)

    def __getitem__(self, key: str) -> NDArray[np.int64]:
        k = self._at(key) if isinstance(key, str) else -1
        if k < 0:
            raise KeyError(key)
        return self.row_range(k)

    def __contains__(self, key: object) -> bool:
        return isinstance(key, str) and self._at(key) >= 0

    def __iter__(self) -> Iterator[str]:
        return iter(self.texts)

    def __len__(self) -> int:
        return len(self.texts)


def _build_order(level: Level) -> tuple[NDArray[np.int64], NDArray[np.int32]]:
    n, m = len(level), int(level.edges.shape[0])
    src = np.concatenate([level.edges[:, 0], level.edges[:, 1]]).astype(np.int64)
    dst = np.concatenate([level.edges[:, 1], level.edges[:, 0]]).astype(np.int64)
    order = np.lexsort((dst, src)).astype(np.int32)  # stable: (source, target) pairs are unique
    indptr = np.zeros(n + 1, np.int64)
    np.cumsum(np.bincount(src, minlength=n), out=indptr[1:])
    if 2 * m >= 2**31:
        msg = f"the {level.name} graph has too many edges ({m}) for a map bundle"
        raise MapError(msg)
    return indptr, order


def csr_order(level: Level) -> tuple[NDArray[np.int64], NDArray[np.int32]]:
    """Row pointers ``(n + 1,)`` and the directed entries in (source, target) order ``(2m,)``.

    Entry ``e < m`` is edge ``e`` from ``edges[e, 0]``; entry ``m + e`` is it
    from ``edges[e, 1]``.
    """
    return level.derived.get("maps.csr_order", lambda: _build_order(level))


def _build_boxes(level: Level) -> NDArray[np.float64]:
    e = level.edges
    lon = np.stack([level.lon[e[:, 0]], level.lon[e[:, 1]]])
    lat = np.stack([level.lat[e[:, 0]], level.lat[e[:, 1]]])
    return np.stack([lon.min(0), lat.min(0), lon.max(0), lat.max(0)], axis=1)


def edge_boxes(level: Level) -> NDArray[np.float64]:
    """``(minlon, minlat, maxlon, maxlat)`` of every edge of ``level``, an (E, 4) array."""
    return level.derived.get("maps.edge_boxes", lambda: _build_boxes(level))


def name_index(level: Level) -> NameIndex:
    """The level's :class:`NameIndex`."""
    return level.derived.get("maps.name_index", lambda: NameIndex.build(level.names))


def index_fields(hmap: HierarchicalMap) -> dict[str, Any]:
    """What a bundle stores of every level's indexes (arrays, and the name keys as JSON)."""
    out: dict[str, Any] = {}
    for name in LEVEL_NAMES:
        lv = hmap.levels[name]
        indptr, order = csr_order(lv)
        names = name_index(lv)
        out[f"{name}.csr_indptr"] = indptr
        out[f"{name}.csr_order"] = order
        out[f"{name}.edge_boxes"] = edge_boxes(lv)
        out[f"{name}.name_keys"] = list(names.keys)
        out[f"{name}.name_indptr"] = names.indptr
        out[f"{name}.name_rows"] = names.rows
    return out


def _checked(lv: Level, f: dict[str, Any]) -> bool:
    n, m = len(lv), int(lv.edges.shape[0])
    keys, nptr, rows = f["name_keys"], f["name_indptr"], f["name_rows"]
    order, boxes = f["csr_order"], f["edge_boxes"]
    return (
        f["csr_indptr"].shape == (n + 1,)
        and order.shape == (2 * m,)
        and (m == 0 or (int(order.min()) >= 0 and int(order.max()) < 2 * m))
        and boxes.shape == (m, 4)
        and isinstance(keys, list)  # of str: the checksummed JSON the bundle wrote
        and nptr.shape == (len(keys) + 1,)
        and rows.shape == (int(nptr[-1]) if len(nptr) else 0,)
        and (rows.size == 0 or (int(rows.min()) >= 0 and int(rows.max()) < n))
    )


def attach(hmap: HierarchicalMap, stored: Mapping[str, Any]) -> None:
    """Keep a bundle's stored indexes on the levels of ``hmap``.

    Raises
    ------
    MapError
        When a stored index does not fit its level.
    """
    for name in LEVEL_NAMES:
        lv = hmap.levels[name]
        fields = ("csr_indptr", "csr_order", "edge_boxes", "name_keys", "name_indptr", "name_rows")
        try:
            f = {k: stored[f"{name}.{k}"] for k in fields}
            ok = _checked(lv, f)
        except (KeyError, TypeError, AttributeError, ValueError):
            ok = False
        if not ok:
            msg = f"the map bundle's {name} indexes do not fit the map; rebuild it"
            raise MapError(msg)
        lv.derived.put("maps.csr_order", (f["csr_indptr"], f["csr_order"]))
        lv.derived.put("maps.edge_boxes", f["edge_boxes"])
        lv.derived.put(
            "maps.name_index", NameIndex(f["name_keys"], f["name_indptr"], f["name_rows"])
        )
