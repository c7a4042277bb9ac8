"""Reading a bundle's files, each checked against its manifest entry (size and sha256)."""

from __future__ import annotations

import hashlib
import io
import json
import os
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from navchat.errors import MapError
from navchat.maps.stamps import file_stat

__all__ = ["MMAP_BYTES", "BundleReader", "LazyExtra", "sha256_file"]

#: Arrays larger than this are memory-mapped read-only.
MMAP_BYTES = 16 << 20


def sha256_file(path: str | os.PathLike[str], chunk: int = 1 << 20) -> str:
    """Hex sha256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        while block := fh.read(chunk):
            h.update(block)
    return h.hexdigest()


class BundleReader:
    """Reads each bundle file once, checking its size and sha256 on the way.

    Files in ``trusted`` (see :mod:`navchat.maps.stamps`) passed their check
    in an earlier load and are unchanged since; their size is checked, their
    sha256 is not computed again. :attr:`hashed` collects the stat of every
    file whose sha256 this reader checked.
    """

    def __init__(
        self, d: Path, files: dict[str, Any], verify: bool, trusted: frozenset[str] = frozenset()
    ) -> None:
        self.d, self.files, self.verify, self.trusted = d, files, verify, trusted
        self.hashed: dict[str, list[int]] = {}

    def _path(self, name: str) -> Path:
        meta = self.files.get(name)
        p = self.d / name
        if meta is None or not p.is_file() or p.stat().st_size != int(meta["bytes"]):
            msg = f"map bundle {self.d} is damaged: {name} is missing or the wrong size; rebuild it"
            raise MapError(msg)
        return p

    def _hashes(self, name: str, p: Path) -> bool:
        """Whether ``name`` is to be hashed; if so, its stat before it is read is kept."""
        if not self.verify or name in self.trusted:
            return False
        self.hashed[name] = file_stat(p)
        return True

    def _check(self, name: str, digest: str) -> None:
        if digest != self.files[name]["sha256"]:
            msg = f"map bundle {self.d} is damaged: checksum mismatch in {name}; rebuild it"
            raise MapError(msg)

    def read(self, name: str) -> bytes:
        p = self._path(name)
        hashes = self._hashes(name, p)
        data = p.read_bytes()
        if hashes:
            self._check(name, hashlib.sha256(data).hexdigest())
        return data

    def array(self, name: str) -> np.ndarray[Any, Any]:
        p = self._path(name)
        if p.stat().st_size > MMAP_BYTES:
            if self._hashes(name, p):
                self._check(name, sha256_file(p))
            return np.load(p, allow_pickle=False, mmap_mode="r")
        return np.load(io.BytesIO(self.read(name)), allow_pickle=False)

    def check_all(self) -> None:
        for name in self.files:
            if "/" in name or "\\" in name or name.startswith("."):
                msg = f"map bundle {self.d} lists a file outside the bundle: {name!r}; rebuild it"
                raise MapError(msg)
            self._path(name)


class LazyExtra(Mapping[str, Any]):
    """One extra's fields: its arrays as read, its JSON fields parsed when first asked for.

    Grounding's extra holds 5 MB of names as JSON, which ``plan-ltl`` never
    reads; the bytes are read (and checked) with the bundle, parsed on use.

    Parameters
    ----------
    arrays : dict
        The extra's array fields.
    plain : list of str
        The names of its JSON fields.
    text : bytes
        The (checked) JSON object holding them.
    """

    def __init__(self, arrays: dict[str, Any], plain: list[str], text: bytes) -> None:
        self._arrays, self._plain, self._text = arrays, plain, text
        self._parsed: dict[str, Any] | None = None

    def __getitem__(self, name: str) -> Any:
        if name in self._arrays:
            return self._arrays[name]
        if name not in self._plain:
            raise KeyError(name)
        if self._parsed is None:
            self._parsed = json.loads(self._text)
        return self._parsed[name]

    def __iter__(self) -> Iterator[str]:
        return iter([*self._arrays, *self._plain])

    def __len__(self) -> int:
        return len(self._arrays) + len(self._plain)
