"""Save and load a built map as a versioned, checksummed bundle directory.

Layout (format version :data:`navchat.maps.FORMAT_VERSION`)::

    manifest.json                  format_version, counts, source, centre,
                                   radius, report, warnings, sha256 + size of
                                   every other file
    <level>.<array>.npy            numeric arrays (no pickle; the edge arrays
                                   are memory-mapped on load)
    <level>.parents.<level>.npy    H
    <level>.geometry.wkb           WKB of every geometry, concatenated
    <level>.geometry_offsets.npy   where each one starts
    <level>.names.json, <level>.tags.json

Nothing in a bundle can execute code on load: arrays go through
``numpy.load(allow_pickle=False)``, geometries through shapely's WKB reader,
the rest through ``json``. Loading never re-reads the OSM file.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from shapely.errors import GEOSException

from navchat.errors import MapError
from navchat.maps.hmap import LEVEL_NAMES, HierarchicalMap, Level

__all__ = ["MANIFEST", "is_bundle", "load_bundle", "save_bundle", "sha256_file"]

MANIFEST = "manifest.json"
_ARRAYS = ("osm_type", "osm_id", "lat", "lon", "approximated", "edges", "edge_length_m")
_MMAP = frozenset({"edges", "edge_length_m"})


def sha256_file(path: str | os.PathLike[str], chunk: int = 1 << 20) -> str:
    """Hex sha256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        while block := fh.read(chunk):
            h.update(block)
    return h.hexdigest()


def is_bundle(path: str | os.PathLike[str]) -> bool:
    """True when ``path`` is a directory holding a bundle manifest."""
    return (Path(path) / MANIFEST).is_file()


def _format_version() -> int:
    from navchat.maps import FORMAT_VERSION

    return FORMAT_VERSION


def _write_level(d: Path, lv: Level) -> None:
    for name in _ARRAYS:
        np.save(d / f"{lv.name}.{name}.npy", np.ascontiguousarray(getattr(lv, name)))
    for parent, arr in lv.parents.items():
        np.save(d / f"{lv.name}.parents.{parent}.npy", np.asarray(arr, np.int32))
    wkb = shapely.to_wkb(lv.geometry) if len(lv) else np.zeros(0, dtype=object)
    lengths = np.fromiter((len(b) for b in wkb), np.int64, count=len(wkb))
    np.save(d / f"{lv.name}.geometry_offsets.npy", np.concatenate([[0], np.cumsum(lengths)]))
    with open(d / f"{lv.name}.geometry.wkb", "wb") as fh:
        fh.write(b"".join(wkb))
    for what, value in (("names", lv.names), ("tags", lv.tags)):
        with open(d / f"{lv.name}.{what}.json", "w", encoding="utf-8") as fh:
            json.dump(value, fh, ensure_ascii=False, separators=(",", ":"))


def save_bundle(hmap: HierarchicalMap, out_dir: str | os.PathLike[str]) -> Path:
    """Write ``hmap`` as a bundle directory, replacing any bundle already there.

    The bundle is written to a temporary sibling directory and renamed into
    place, so a reader never sees a half-written bundle.

    Raises
    ------
    MapError
        When ``out_dir`` exists and is not a bundle directory (nothing is
        overwritten then), or cannot be written.
    """
    out = Path(out_dir)
    if out.exists() and not (out.is_dir() and (is_bundle(out) or not any(out.iterdir()))):
        msg = f"{out} exists and is not a nav-chat map bundle; choose another -o directory"
        raise MapError(msg)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent))
    except OSError as err:
        msg = f"cannot write the bundle to {out}: {err.strerror or err}"
        raise MapError(msg) from None
    try:
        for lv in hmap.levels.values():
            _write_level(tmp, lv)
        files = {
            p.name: {"sha256": sha256_file(p), "bytes": p.stat().st_size}
            for p in sorted(tmp.iterdir())
        }
        manifest = {
            "format": "nav-chat map bundle",
            "format_version": _format_version(),
            "counts": {name: len(lv) for name, lv in hmap.levels.items()},
            "parents": {name: sorted(lv.parents) for name, lv in hmap.levels.items()},
            "center": list(hmap.center),
            "radius_km": hmap.radius_km,
            "source": dict(hmap.source),
            "report": hmap.report,
            "warnings": list(hmap.warnings),
            "files": files,
        }
        with open(tmp / MANIFEST, "w", encoding="utf-8") as fh:
            json.dump(manifest, fh, ensure_ascii=False, indent=1)
        old = None
        if out.exists():
            old = out.with_name(f".{out.name}.old-{os.getpid()}")
            os.replace(out, old)
        os.replace(tmp, out)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except OSError as err:
        shutil.rmtree(tmp, ignore_errors=True)
        msg = f"cannot write the bundle to {out}: {err.strerror or err}"
        raise MapError(msg) from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


def _read_manifest(d: Path) -> dict[str, Any]:
    path = d / MANIFEST
    if not path.is_file():
        msg = f"{d} is not a map bundle (no {MANIFEST}); build one with `nav-chat map build`"
        raise MapError(msg)
    try:
        if path.stat().st_size > 10_000_000:
            raise ValueError("manifest too large")
        manifest = json.loads(path.read_text(encoding="utf-8"))
        version = int(manifest["format_version"])
        files = manifest["files"]
        if not isinstance(files, dict):
            raise ValueError("files is not an object")
    except (OSError, ValueError, KeyError, TypeError) as err:
        msg = f"map bundle {d} has an unreadable manifest ({err}); rebuild it (nav-chat map build)"
        raise MapError(msg) from None
    supported = _format_version()
    if version > supported:
        msg = (
            f"map bundle {d} has format version {version}, newer than this nav-chat "
            f"supports ({supported}); upgrade nav-chat or rebuild the bundle"
        )
        raise MapError(msg)
    if version < 1:
        msg = f"map bundle {d} has an invalid format version {version}; rebuild it"
        raise MapError(msg)
    return manifest


def _verify(d: Path, files: dict[str, Any]) -> None:
    for name, meta in files.items():
        p = d / name
        if "/" in name or "\\" in name or name.startswith("."):
            msg = f"map bundle {d} lists a file outside the bundle: {name!r}; rebuild it"
            raise MapError(msg)
        if not p.is_file() or p.stat().st_size != int(meta["bytes"]):
            msg = f"map bundle {d} is damaged: {name} is missing or has the wrong size; rebuild it"
            raise MapError(msg)
        if sha256_file(p) != meta["sha256"]:
            msg = f"map bundle {d} is damaged: checksum mismatch in {name}; rebuild it"
            raise MapError(msg)


def _load_level(d: Path, name: str, parents: list[str]) -> Level:
    arrays = {
        a: np.load(d / f"{name}.{a}.npy", allow_pickle=False, mmap_mode="r" if a in _MMAP else None)
        for a in _ARRAYS
    }
    offsets = np.load(d / f"{name}.geometry_offsets.npy", allow_pickle=False)
    blob = (d / f"{name}.geometry.wkb").read_bytes()
    n = int(arrays["lat"].shape[0])
    if offsets.shape != (n + 1,) or int(offsets[-1]) != len(blob):
        msg = f"map bundle {d} is damaged: {name} geometry index does not match; rebuild it"
        raise MapError(msg)
    chunks = np.empty(n, dtype=object)
    chunks[:] = [blob[a:b] for a, b in itertools.pairwise(offsets.tolist())]
    geometry = np.asarray(shapely.from_wkb(chunks), dtype=object) if n else chunks
    with open(d / f"{name}.names.json", encoding="utf-8") as fh:
        names = json.load(fh)
    with open(d / f"{name}.tags.json", encoding="utf-8") as fh:
        tags = json.load(fh)
    if (
        len(names) != n
        or len(tags) != n
        or any(a.shape[0] != n for k, a in arrays.items() if k not in _MMAP)
    ):
        msg = f"map bundle {d} is damaged: {name} arrays differ in length; rebuild it"
        raise MapError(msg)
    return Level(
        name=name,
        names=names,
        tags=tags,
        geometry=geometry,
        parents={p: np.load(d / f"{name}.parents.{p}.npy", allow_pickle=False) for p in parents},
        **arrays,
    )


def load_bundle(path: str | os.PathLike[str], *, verify: bool = True) -> HierarchicalMap:
    """Load a bundle directory written by :func:`save_bundle`.

    Parameters
    ----------
    path : str or PathLike
        The bundle directory.
    verify : bool
        Check every file's size and sha256 against the manifest first.

    Raises
    ------
    MapError
        When the directory is not a bundle, its format version is newer
        than this nav-chat's, or a file is missing, damaged or inconsistent.
    """
    d = Path(path)
    manifest = _read_manifest(d)
    if verify:
        _verify(d, manifest["files"])
    try:
        levels = {
            name: _load_level(d, name, list(manifest.get("parents", {}).get(name, [])))
            for name in LEVEL_NAMES
        }
    except MapError:
        raise
    except (OSError, ValueError, KeyError, TypeError, GEOSException) as err:
        msg = f"map bundle {d} cannot be loaded ({type(err).__name__}: {err}); rebuild it"
        raise MapError(msg) from None
    center = manifest.get("center") or [0.0, 0.0]
    radius = manifest.get("radius_km")
    return HierarchicalMap(
        levels=levels,
        center=(float(center[0]), float(center[1])),
        radius_km=None if radius is None else float(radius),
        source={str(k): str(v) for k, v in dict(manifest.get("source", {})).items()},
        report=dict(manifest.get("report", {})),
        warnings=[str(w) for w in manifest.get("warnings", [])],
    )
