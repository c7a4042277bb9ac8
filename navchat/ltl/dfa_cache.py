"""Automata cached on disk by formula, so MONA runs once per formula per machine.

An entry is a JSON file (no pickle) under ``<cache dir>/dfa/``, named by the
SHA-256 of the canonical formula text, holding that text (checked on read:
a hash collision or a stale file is a miss), the propositions, the
transition table, the initial and the accepting states. A file that cannot
be read or does not match is ignored and rewritten; writes go through a
temporary file and an atomic rename, so concurrent processes never read
half a file.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from navchat.paths import cache_dir

__all__ = ["FORMAT", "load", "store"]

#: Bump when the meaning of a cached automaton changes.
FORMAT = 1


def _path(text: str) -> Path:
    digest = hashlib.sha256(text.encode("utf-8")).hexdigest()[:32]
    return cache_dir() / "dfa" / f"{digest}.json"


def load(text: str) -> dict[str, Any] | None:
    """The cached automaton of ``text`` (``props``, ``table``, ``initial``, ``accepting``)."""
    try:
        data = json.loads(_path(text).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("format") != FORMAT or data.get("formula") != text:
        return None
    try:
        table = np.asarray(data["table"], dtype=np.int16)
        props = tuple(str(p) for p in data["props"])
        ok = table.ndim == 2 and table.shape[1] == 1 << len(props)
        ok = ok and bool((table >= 0).all() and (table < max(table.shape[0], 1)).all())
    except (KeyError, TypeError, ValueError):
        return None
    if not ok:
        return None
    return {
        "props": props,
        "table": table,
        "initial": int(data["initial"]),
        "accepting": frozenset(int(q) for q in data["accepting"]),
    }


def store(
    text: str, props: tuple[str, ...], table: np.ndarray, initial: int, accepting: frozenset[int]
) -> None:
    """Write the automaton of ``text``; a cache that cannot be written is skipped."""
    path = _path(text)
    data = {
        "format": FORMAT,
        "formula": text,
        "props": list(props),
        "table": np.asarray(table).tolist(),
        "initial": int(initial),
        "accepting": sorted(int(q) for q in accepting),
    }
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".dfa-", suffix=".json")
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(data, fh)
        os.replace(tmp, path)
    except OSError:
        return  # a read-only cache only costs MONA runs
