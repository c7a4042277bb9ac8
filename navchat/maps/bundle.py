"""Save and load a built map as a versioned, checksummed bundle directory.

Layout (format version :data:`FORMAT_VERSION`)::

    manifest.json             format_version, per-level counts, source, centre,
                              radius, report, warnings, sha256 + size of every
                              other file
    <array>.npy               one numeric array per kind (osm_type, osm_id, lat,
                              lon, approximated, edges, edge_length_m), the
                              levels concatenated in LEVEL_NAMES order; edges
                              hold level-local indices
    parents.npy               H, the (level, parent) arrays concatenated
    geometry.wkb              WKB of every geometry, concatenated
    geometry_offsets.npy      where each one starts
    text.json                 names and tags per level
    <extra>.<field>.npy       arrays other parts computed at build
                              (``HierarchicalMap.extras``, e.g. grounding's
                              name embeddings), listed under ``extras`` in
                              the manifest
    <extra>.json              their JSON fields

Few files keep loading fast even for tiny maps (a bundle loads 20x or more
faster than it builds). Arrays larger than :data:`MMAP_BYTES` are
memory-mapped read-only. Nothing in a bundle can execute code on load:
arrays go through ``numpy.load(allow_pickle=False)``, geometries through
shapely's WKB reader, the rest through ``json``. Loading never re-reads OSM.
"""

from __future__ import annotations

import hashlib
import io
import itertools
import json
import os
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from shapely.errors import GEOSException

from navchat.errors import MapError
from navchat.maps.hmap import LEVEL_NAMES, HierarchicalMap, Level
from navchat.maps.water import WATER_FILE, water_from_wkb, water_to_wkb

__all__ = [
    "FORMAT_VERSION",
    "MANIFEST",
    "MMAP_BYTES",
    "is_bundle",
    "load_bundle",
    "save_bundle",
    "sha256_file",
]

#: Bumped whenever what a bundle stores changes; older caches are rebuilt.
# 2: water areas (water.wkb); 3: the manifest carries its own checksum;
# 4: extras (grounding names, kinds and their float16 embeddings).
FORMAT_VERSION = 4
MANIFEST = "manifest.json"
_ARRAYS = ("osm_type", "osm_id", "lat", "lon", "approximated", "edges", "edge_length_m")
MMAP_BYTES = 16 << 20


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


def _write_levels(d: Path, levels: dict[str, Level]) -> None:
    lvs = [levels[name] for name in LEVEL_NAMES]
    for a in _ARRAYS:
        arr = np.concatenate([np.asarray(getattr(lv, a)) for lv in lvs])
        np.save(d / f"{a}.npy", np.ascontiguousarray(arr))
    # H, every (level, parent) pair in manifest order, in one array.
    parents = [np.asarray(lv.parents[p], np.int32) for lv in lvs for p in sorted(lv.parents)]
    np.save(d / "parents.npy", np.concatenate(parents) if parents else np.zeros(0, np.int32))
    geoms = np.concatenate([lv.geometry for lv in lvs])
    wkb = shapely.to_wkb(geoms) if geoms.size else np.zeros(0, dtype=object)
    lengths = np.fromiter((len(b) for b in wkb), np.int64, count=len(wkb))
    np.save(d / "geometry_offsets.npy", np.concatenate([[0], np.cumsum(lengths)]))
    with open(d / "geometry.wkb", "wb") as fh:
        fh.write(b"".join(wkb))
    text = {lv.name: {"names": lv.names, "tags": lv.tags} for lv in lvs}
    with open(d / "text.json", "w", encoding="utf-8") as fh:
        json.dump(text, fh, ensure_ascii=False, separators=(",", ":"))


def _write_extras(d: Path, extras: dict[str, Any]) -> dict[str, dict[str, str]]:
    """Write each extra's arrays as .npy and the rest as one JSON file; return the listing."""
    listing: dict[str, dict[str, str]] = {}
    for extra, fields in sorted(extras.items()):
        listing[extra] = {}
        plain = {}
        for name, value in sorted(fields.items()):
            if isinstance(value, np.ndarray):
                np.save(d / f"{extra}.{name}.npy", np.ascontiguousarray(value), allow_pickle=False)
                listing[extra][name] = "npy"
            else:
                plain[name] = value
                listing[extra][name] = "json"
        with open(d / f"{extra}.json", "w", encoding="utf-8") as fh:
            json.dump(plain, fh, ensure_ascii=False, separators=(",", ":"))
    return listing


def _load_extras(r: _Reader, listing: dict[str, dict[str, str]]) -> dict[str, Any]:
    extras: dict[str, Any] = {}
    for extra, fields in listing.items():
        plain = json.loads(r.read(f"{extra}.json"))
        extras[extra] = {
            name: r.array(f"{extra}.{name}.npy") if how == "npy" else plain[name]
            for name, how in fields.items()
        }
    return extras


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
        _remove_stale(out)
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent))
        tmp.chmod(0o755)  # mkdtemp makes it private; a bundle is an ordinary directory
    except OSError as err:
        msg = f"cannot write the bundle to {out}: {err.strerror or err}"
        raise MapError(msg) from None
    try:
        _write_levels(tmp, hmap.levels)
        if hmap.water:
            (tmp / WATER_FILE).write_bytes(water_to_wkb(hmap.water))
        extras = _write_extras(tmp, hmap.extras)
        files = {
            p.name: {"sha256": sha256_file(p), "bytes": p.stat().st_size}
            for p in sorted(tmp.iterdir())
        }
        manifest = {
            "format": "nav-chat map bundle",
            "format_version": FORMAT_VERSION,
            "counts": {name: len(hmap.levels[name]) for name in LEVEL_NAMES},
            "edges": {name: int(hmap.levels[name].edges.shape[0]) for name in LEVEL_NAMES},
            "parents": {name: sorted(lv.parents) for name, lv in hmap.levels.items()},
            "center": list(hmap.center),
            "radius_km": hmap.radius_km,
            "source": dict(hmap.source),
            "report": hmap.report,
            "warnings": list(hmap.warnings),
            "extras": extras,
            "files": files,
        }
        manifest["manifest_sha256"] = _manifest_digest(manifest)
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
    supported = FORMAT_VERSION
    if version > supported:
        msg = (
            f"map bundle {d} has format version {version}, newer than this nav-chat "
            f"supports ({supported}); upgrade nav-chat or rebuild the bundle"
        )
        raise MapError(msg)
    if version < supported:
        msg = f"map bundle {d} has the old format version {version}; rebuild it"
        raise MapError(msg)
    if manifest.get("manifest_sha256") != _manifest_digest(manifest):
        msg = (
            f"map bundle {d}: its {MANIFEST} was changed after the bundle was built "
            "(checksum mismatch); rebuild it (nav-chat map build)"
        )
        raise MapError(msg)
    return manifest


def _manifest_digest(manifest: dict[str, Any]) -> str:
    """sha256 of the manifest without its own checksum, in a canonical JSON form."""
    body = {k: v for k, v in manifest.items() if k != "manifest_sha256"}
    text = json.dumps(body, ensure_ascii=False, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


_STALE_S = 3600.0  # a save takes seconds; an hour-old temporary is from a killed run


def _remove_stale(out: Path) -> None:
    """Delete temporaries of earlier saves of ``out`` that a killed run left behind."""
    now = time.time()
    for pattern in (f".{out.name}.*.tmp", f".{out.name}.old-*"):
        for p in out.parent.glob(pattern):
            try:
                if now - p.stat().st_mtime > _STALE_S:
                    shutil.rmtree(p, ignore_errors=True)
            except OSError:
                continue


class _Reader:
    """Reads each bundle file once, checking its size and sha256 on the way."""

    def __init__(self, d: Path, files: dict[str, Any], verify: bool) -> None:
        self.d, self.files, self.verify = d, files, verify

    def _path(self, name: str) -> Path:
        meta = self.files.get(name)
        p = self.d / name
        if meta is None or not p.is_file() or p.stat().st_size != int(meta["bytes"]):
            msg = f"map bundle {self.d} is damaged: {name} is missing or the wrong size; rebuild it"
            raise MapError(msg)
        return p

    def _check(self, name: str, digest: str) -> None:
        if self.verify and digest != self.files[name]["sha256"]:
            msg = f"map bundle {self.d} is damaged: checksum mismatch in {name}; rebuild it"
            raise MapError(msg)

    def read(self, name: str) -> bytes:
        data = self._path(name).read_bytes()
        self._check(name, hashlib.sha256(data).hexdigest() if self.verify else "")
        return data

    def array(self, name: str) -> np.ndarray[Any, Any]:
        p = self._path(name)
        if p.stat().st_size > MMAP_BYTES:
            self._check(name, sha256_file(p) if self.verify else "")
            return np.load(p, allow_pickle=False, mmap_mode="r")
        return np.load(io.BytesIO(self.read(name)), allow_pickle=False)

    def check_all(self) -> None:
        for name in self.files:
            if "/" in name or "\\" in name or name.startswith("."):
                msg = f"map bundle {self.d} lists a file outside the bundle: {name!r}; rebuild it"
                raise MapError(msg)
            self._path(name)


def _load_levels(r: _Reader, manifest: dict[str, Any]) -> dict[str, Level]:
    d = r.d
    counts = [int(manifest["counts"][name]) for name in LEVEL_NAMES]
    n_edges = [int(manifest["edges"][name]) for name in LEVEL_NAMES]
    arrays = {a: r.array(f"{a}.npy") for a in _ARRAYS}
    offsets = r.array("geometry_offsets.npy")
    blob = r.read("geometry.wkb")
    total = sum(counts)
    if offsets.shape != (total + 1,) or int(offsets[-1]) != len(blob):
        msg = f"map bundle {d} is damaged: the geometry index does not match; rebuild it"
        raise MapError(msg)
    chunks = np.empty(total, dtype=object)
    chunks[:] = [blob[a:b] for a, b in itertools.pairwise(offsets.tolist())]
    geometry = np.asarray(shapely.from_wkb(chunks), dtype=object) if total else chunks
    text = json.loads(r.read("text.json"))
    parents_all = r.array("parents.npy")
    for a, arr in arrays.items():
        want = sum(n_edges) if a.startswith("edge") else total
        if arr.shape[0] != want:
            msg = f"map bundle {d} is damaged: {a}.npy has the wrong length; rebuild it"
            raise MapError(msg)
    levels: dict[str, Level] = {}
    start = estart = pstart = 0
    for name, n, e in zip(LEVEL_NAMES, counts, n_edges, strict=True):
        node = slice(start, start + n)
        edge = slice(estart, estart + e)
        names, tags = text[name]["names"], text[name]["tags"]
        parents = {}
        for parent in manifest["parents"][name]:
            parents[parent] = parents_all[pstart : pstart + n]
            pstart += n
        if len(names) != n or len(tags) != n:
            raise ValueError(f"text.json has the wrong number of {name} entries")
        columns: dict[str, Any] = {
            a: arrays[a][edge if a.startswith("edge") else node] for a in _ARRAYS
        }
        levels[name] = Level(
            name=name,
            names=names,
            tags=tags,
            geometry=geometry[node],
            parents=parents,
            **columns,
        )
        start, estart = start + n, estart + e
    if pstart != parents_all.shape[0]:
        raise ValueError("parents.npy has the wrong length")
    return levels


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
    reader = _Reader(d, manifest["files"], verify)
    reader.check_all()
    try:
        levels = _load_levels(reader, manifest)
        has_water = WATER_FILE in manifest["files"]
        water = water_from_wkb(reader.read(WATER_FILE)) if has_water else ()
        extras = _load_extras(reader, dict(manifest.get("extras", {})))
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
        format_version=FORMAT_VERSION,
        report=dict(manifest.get("report", {})),
        warnings=[str(w) for w in manifest.get("warnings", [])],
        water=water,
        extras=extras,
    )
