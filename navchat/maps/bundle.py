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
    names.json                names per level
    tags.json                 every location's tags, one JSON array in level
                              order, parsed one location at a time on use
    tags_offsets.npy          where each element starts
    <extra>.<field>.npy       arrays other parts computed at build
                              (``HierarchicalMap.extras``, e.g. grounding's
                              name embeddings), listed under ``extras`` in
                              the manifest
    <extra>.json              their JSON fields
    index.*                   the levels' indexes (maps/indexes.py): CSR
                              order of each graph, edge boxes, name index

Few files keep loading fast even for tiny maps (a bundle loads 20x or more
faster than it builds). Arrays larger than :data:`MMAP_BYTES` are
memory-mapped read-only. Nothing in a bundle can execute code on load:
arrays go through ``numpy.load(allow_pickle=False)``, geometries through
shapely's WKB reader, the rest through ``json``. Loading never re-reads OSM.
"""

from __future__ import annotations

import hashlib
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
from navchat.maps.bundlefiles import MMAP_BYTES, BundleReader, LazyExtra, sha256_file
from navchat.maps.hmap import LEVEL_NAMES, HierarchicalMap, Level
from navchat.maps.indexes import EXTRA as INDEX_EXTRA
from navchat.maps.indexes import attach, index_fields
from navchat.maps.stamps import unchanged, write_stamp
from navchat.maps.tagstore import LazyTags, encode_tags
from navchat.maps.water import WATER_FILE, water_from_wkb, water_to_wkb
from navchat.maps.wkbgeoms import DeferredGeometries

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
# 4: extras (grounding names, kinds and their float16 embeddings);
# 5: the levels' indexes (index.*), names.json and tags.json apart.
FORMAT_VERSION = 5
MANIFEST = "manifest.json"
_ARRAYS = ("osm_type", "osm_id", "lat", "lon", "approximated", "edges", "edge_length_m")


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
    with open(d / "names.json", "w", encoding="utf-8") as fh:
        json.dump({lv.name: list(lv.names) for lv in lvs}, fh, ensure_ascii=False,
                  separators=(",", ":"))  # fmt: skip
    data, offsets = encode_tags([t for lv in lvs for t in lv.tags])
    (d / "tags.json").write_bytes(data)
    np.save(d / "tags_offsets.npy", offsets)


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


def _load_extras(r: BundleReader, listing: dict[str, dict[str, str]]) -> dict[str, Any]:
    extras: dict[str, Any] = {}
    for extra, fields in listing.items():
        text = r.read(f"{extra}.json")
        arrays = {name: r.array(f"{extra}.{name}.npy") for name, how in fields.items()
                  if how == "npy"}  # fmt: skip
        plain = [name for name, how in fields.items() if how != "npy"]
        extras[extra] = LazyExtra(arrays, plain, text)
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
        extras = _write_extras(tmp, {**hmap.extras, INDEX_EXTRA: index_fields(hmap)})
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


def _load_levels(r: BundleReader, manifest: dict[str, Any]) -> dict[str, Level]:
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
    names_of = json.loads(r.read("names.json"))
    tag_data, tag_offsets = r.read("tags.json"), r.array("tags_offsets.npy")
    if tag_offsets.shape != (total + 1,) or int(tag_offsets[-1]) != len(tag_data):
        msg = f"map bundle {d} is damaged: the tags index does not match; rebuild it"
        raise MapError(msg)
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
        names, tags = names_of[name], LazyTags(tag_data, tag_offsets, start, start + n)
        parents = {}
        for parent in manifest["parents"][name]:
            parents[parent] = parents_all[pstart : pstart + n]
            pstart += n
        if len(names) != n or len(tags) != n:
            raise ValueError(f"names.json has the wrong number of {name} entries")
        columns: dict[str, Any] = {
            a: arrays[a][edge if a.startswith("edge") else node] for a in _ARRAYS
        }
        levels[name] = Level(
            name=name,
            names=names,
            tags=tags,
            geometry=np.empty(0, dtype=object),
            parents=parents,
            **columns,
        )
        # decoded on first use: a plan reads a few of the 250k landmark shapes
        levels[name].defer_geometry(DeferredGeometries(blob, offsets[start : start + n + 1]))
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
        Check every file's size and sha256 against the manifest; a file
        that passed in an earlier load and is unchanged since (same size,
        inode, mtime and ctime) is not hashed again, see
        :mod:`navchat.maps.stamps`.

    Raises
    ------
    MapError
        When the directory is not a bundle, its format version is newer
        than this nav-chat's, or a file is missing, damaged or inconsistent.
    """
    d = Path(path)
    manifest = _read_manifest(d)
    digest = str(manifest["manifest_sha256"])
    trusted = unchanged(d, digest) if verify else {}
    reader = BundleReader(d, manifest["files"], verify, frozenset(trusted))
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
    hmap = HierarchicalMap(
        levels=levels,
        center=(float(center[0]), float(center[1])),
        radius_km=None if radius is None else float(radius),
        source={str(k): str(v) for k, v in dict(manifest.get("source", {})).items()},
        format_version=FORMAT_VERSION,
        report=dict(manifest.get("report", {})),
        warnings=[str(w) for w in manifest.get("warnings", [])],
        water=water,
        extras={k: v for k, v in extras.items() if k != INDEX_EXTRA},
    )
    attach(hmap, extras.get(INDEX_EXTRA, {}))
    if reader.hashed:  # the next load hashes only what changes from now on
        write_stamp(d, digest, {**trusted, **reader.hashed})
    return hmap
