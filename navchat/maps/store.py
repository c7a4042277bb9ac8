"""Find, build and cache maps: what ``--map M`` means.

``open_map(spec)`` accepts

- ``None``: the default map, :data:`DEFAULT_MAP` (the 80 km Providence twin);
- a bundle directory written by :func:`navchat.maps.bundle.save_bundle`;
- an OSM file (``.osm``, ``.osm.pbf``, ``.osm.bz2``): built once and cached,
  keyed by the file's sha256 and the build options;
- a built-in name of an extract shipped in the package (``porto``, or the
  file stem ``porto_portugal``), see :data:`BUILTIN_MAPS`;
- a twin name (``providence-30km``, ``providence-80km``): the twin's
  ``.osm.pbf`` is generated into the cache on first use, then built and
  bundled beside it.

The cache lives in ``platformdirs.user_cache_dir("nav-chat")``, or in
``$NAVCHAT_CACHE_DIR`` when set. Entries are written to a temporary
directory and renamed into place, so concurrent users never see half a map.
"""

from __future__ import annotations

import hashlib
import importlib
import json
import os
import sys
import tempfile
import time
from importlib import resources
from pathlib import Path
from typing import Any

from navchat.errors import MapError
from navchat.maps.bundle import is_bundle, load_bundle, save_bundle, sha256_file
from navchat.maps.hmap import HierarchicalMap
from navchat.maps.osmfiles import OSM_SUFFIXES, check_osm_path
from navchat.paths import cache_dir

__all__ = [
    "BUILTIN_MAPS",
    "DEFAULT_MAP",
    "TWIN_CENTER",
    "TWIN_MAPS",
    "build_bundle",
    "build_osm",
    "builtin_path",
    "cache_dir",
    "known_maps",
    "open_map",
]

DEFAULT_MAP = "providence-80km"
TWIN_CENTER: tuple[float, float] = (41.82616165, -71.40328014)
TWIN_MAPS: dict[str, float] = {"providence-30km": 30.0, "providence-80km": 80.0}
BUILTIN_MAPS: dict[str, str] = {
    "andorra": "andorra_2020-05-01.osm.pbf",
    "boston-small": "boston_ma_usa_small.osm.pbf",
    "harrisburg": "harrisburg_pa_usa.osm.pbf",
    "helsinki": "helsinki_centre.osm.pbf",
    "liechtenstein": "liechtenstein-2015-07-27.osm.pbf",
    "litchfield": "litchfield_hudson_nh_usa.osm.pbf",
    "melun": "melun_france_communes_fixture.osm.pbf",
    "monaco": "monaco.osm.pbf",
    "porto": "porto_portugal.osm.pbf",
}
# Bump when the builder changes what it makes from the same OSM file.
BUILD_VERSION = 2


def known_maps() -> list[str]:
    """Every name ``--map`` accepts besides paths."""
    return sorted(TWIN_MAPS) + sorted(BUILTIN_MAPS)


def _stem(filename: str) -> str:
    for suffix in sorted(OSM_SUFFIXES, key=len, reverse=True):
        if filename.endswith(suffix):
            return filename[: -len(suffix)]
    return filename


def builtin_path(name: str) -> Path | None:
    """The shipped extract called ``name`` (short name or file stem), or None."""
    key = name.strip().lower()
    filename = BUILTIN_MAPS.get(key)
    if filename is None:
        filename = next((f for f in BUILTIN_MAPS.values() if _stem(f).lower() == key), None)
    if filename is None:
        return None
    return Path(str(resources.files("navchat") / "data" / "osm" / filename))


def _status(message: str, progress: bool) -> Any:
    from rich.console import Console

    console = Console(stderr=True)
    if progress and sys.stderr.isatty():
        return console.status(message)
    from contextlib import nullcontext

    return nullcontext()


def build_osm(
    path: str | os.PathLike[str],
    *,
    center: tuple[float, float] | None = None,
    radius_km: float | None = None,
    progress: bool = True,
) -> HierarchicalMap:
    """Read and build an OSM file (no cache).

    Raises
    ------
    MapError
        When the file cannot be read or nothing is left to build.
    """
    if radius_km is not None and not radius_km > 0:
        msg = f"--radius-km must be a positive number of kilometres, got {radius_km}"
        raise MapError(msg)
    # The readers and builder (osmium, scipy's Delaunay) load only when a map is built.
    from navchat.maps.build import build_map
    from navchat.maps.osm import read_osm

    data = read_osm(path, progress=progress)
    p = Path(path).resolve()
    with _status(f"building the map of {p.name}", progress):
        hmap = build_map(
            data.features,
            center=center,
            radius_km=radius_km,
            source={"path": str(p), "sha256": sha256_file(p)},
            report=data.stats,
            warnings=data.warnings,
            water=data.water,
        )
    # Names, kinds and their embeddings for grounding, once per build (maps/embed.py).
    from navchat.maps.embed import describe_map

    describe_map(hmap, progress=progress and sys.stderr.isatty())
    return hmap


def _load_cached(d: Path) -> HierarchicalMap | None:
    """A cached bundle, or None when it is missing, stale or damaged (then rebuilt)."""
    if not is_bundle(d):
        return None
    try:
        return load_bundle(d)
    except MapError:
        return None


def _options_key(sha: str, center: tuple[float, float] | None, radius_km: float | None) -> str:
    from navchat.maps.bundle import FORMAT_VERSION

    opts = json.dumps([sha, center, radius_km, FORMAT_VERSION, BUILD_VERSION])
    return hashlib.sha256(opts.encode()).hexdigest()[:16]


def _cached_osm(
    path: Path,
    *,
    center: tuple[float, float] | None = None,
    radius_km: float | None = None,
    progress: bool = True,
) -> HierarchicalMap:
    check_osm_path(path)
    sha = sha256_file(path)
    d = cache_dir() / "maps" / f"{_stem(path.name)}-{_options_key(sha, center, radius_km)}"
    cached = _load_cached(d)
    if cached is not None:
        return cached
    hmap = build_osm(path, center=center, radius_km=radius_km, progress=progress)
    _save_quietly(hmap, d)
    return hmap


def _save_quietly(hmap: HierarchicalMap, d: Path) -> None:
    """Cache a map; a read-only cache only costs a rebuild next time."""
    try:
        save_bundle(hmap, d)
    except MapError as err:
        print(f"nav-chat: warning: could not cache the map ({err.message})", file=sys.stderr)


def _twin(name: str, progress: bool) -> HierarchicalMap:
    from navchat.maps.twin import TWIN_VERSION

    radius = TWIN_MAPS[name]
    d = cache_dir() / "twins" / f"{name}-v{TWIN_VERSION}"
    pbf = d / f"{name}.osm.pbf"
    bundle = d / f"bundle-b{BUILD_VERSION}"
    cached = _load_cached(bundle)
    if cached is not None and Path(cached.source.get("path", "")) == pbf.resolve():
        return cached
    # The generator (30 ms of imports) loads only when the twin is to be generated or built.
    try:
        twin: Any = importlib.import_module("navchat.maps.twin.generate")
    except ImportError:
        msg = (
            f"the {name} twin map cannot be generated: navchat.maps.twin.generate is not installed"
        )
        raise MapError(msg) from None
    d.mkdir(parents=True, exist_ok=True)
    _ensure_twin_pbf(twin, pbf, radius, progress)
    try:
        hmap = build_osm(pbf, center=TWIN_CENTER, radius_km=radius, progress=progress)
    except MapError as err:
        msg = f"the cached twin {pbf} cannot be built ({err.message}); delete {d} to regenerate it"
        raise MapError(msg) from None
    _save_quietly(hmap, bundle)
    return hmap


def _ensure_twin_pbf(twin: Any, pbf: Path, radius: float, progress: bool) -> None:
    """Generate the twin's ``.osm.pbf`` unless a copy whose checksum still holds is cached.

    The checksum is written beside the file when it is generated, so a damaged
    or edited cached file is regenerated instead of failing every later run.
    """
    digest = pbf.with_name(pbf.name + ".sha256")
    if pbf.is_file() and digest.is_file():
        try:
            if digest.read_text(encoding="utf-8").strip() == sha256_file(pbf):
                return
        except OSError:
            pass
    # Generate next to the target and rename, so a killed run leaves no half file.
    fd, tmp_name = tempfile.mkstemp(prefix=f".{pbf.stem}.", suffix=".osm.pbf", dir=pbf.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    tmp.unlink()
    try:
        written = twin.write_twin_pbf(tmp, radius_km=radius, seed=0, progress=progress)
        digest.write_text(sha256_file(written) + "\n", encoding="utf-8")
        os.replace(written, pbf)
    except OSError as err:
        msg = f"cannot write the twin map to {pbf.parent}: {err.strerror or err}"
        raise MapError(msg) from None
    finally:
        tmp.unlink(missing_ok=True)


def open_map(
    spec: str | os.PathLike[str] | None = None, *, progress: bool = True
) -> HierarchicalMap:
    """Open the map ``spec`` names (see the module docstring).

    Parameters
    ----------
    spec : str, PathLike or None
        A bundle directory, an OSM file, a built-in or twin name, or None
        for :data:`DEFAULT_MAP`.
    progress : bool
        Show progress on stderr while building.

    Raises
    ------
    MapError
        When the name is unknown, the path is missing or unreadable, or a
        bundle is damaged or from a newer nav-chat.
    """
    spec = DEFAULT_MAP if spec is None else spec
    text = os.fspath(spec)
    path = Path(text).expanduser()
    if path.is_dir():
        if not is_bundle(path):
            msg = f"{path} is a directory but not a map bundle (no manifest.json)"
            raise MapError(msg)
        return load_bundle(path)
    if path.is_file():
        return _cached_osm(path, progress=progress)
    key = text.strip().lower()
    if key in TWIN_MAPS:
        return _twin(key, progress)
    builtin = builtin_path(key)
    if builtin is not None:
        return _cached_osm(builtin, progress=progress)
    if os.sep in text or text.lower().endswith((*OSM_SUFFIXES, ".bz2")):
        msg = f"map file not found: {text}"
        raise MapError(msg)
    msg = f"unknown map {text!r}; known maps: {', '.join(known_maps())} (or a file/bundle path)"
    raise MapError(msg)


def build_bundle(
    source: str | os.PathLike[str],
    out_dir: str | os.PathLike[str] | None = None,
    center: tuple[float, float] | None = None,
    radius_km: float | None = None,
    *,
    progress: bool = True,
) -> tuple[Path, HierarchicalMap, float]:
    """Build ``source`` (OSM path, built-in or twin name) into a bundle directory.

    Without ``out_dir`` the bundle goes into the cache, where ``--map SOURCE``
    then finds it. Returns the bundle directory, the map and the build time
    in seconds.

    Raises
    ------
    MapError
        As :func:`open_map`, and when ``radius_km`` is not positive.
    """
    if radius_km is not None and not radius_km > 0:
        msg = f"--radius-km must be a positive number of kilometres, got {radius_km}"
        raise MapError(msg)
    text = os.fspath(source)
    path = Path(text).expanduser()
    t0 = time.perf_counter()
    key = text.strip().lower()
    if not path.exists() and key in TWIN_MAPS and center is None and radius_km is None:
        hmap = _twin(key, progress)
        elapsed = time.perf_counter() - t0
        twin_bundle = Path(hmap.source["path"]).parent / f"bundle-b{BUILD_VERSION}"
        if out_dir is None:
            return twin_bundle, hmap, elapsed
        save_bundle(hmap, out_dir)
        return Path(out_dir), hmap, elapsed
    if not path.exists():
        if key in TWIN_MAPS:
            path = Path(_twin(key, progress).source["path"])
        else:
            found = builtin_path(text)
            if found is None:
                open_map(text, progress=progress)  # raises the right MapError
                msg = f"cannot build {text!r}: give an OSM file, a built-in or twin name"
                raise MapError(msg)
            path = found
    if path.is_dir():
        msg = f"{path} is a directory; map build takes an OSM file or a map name"
        raise MapError(msg)
    if key in TWIN_MAPS and center is None:
        center = TWIN_CENTER
    hmap = build_osm(path, center=center, radius_km=radius_km, progress=progress)
    elapsed = time.perf_counter() - t0
    if out_dir is None:
        sha = hmap.source.get("sha256", "")
        out = cache_dir() / "maps" / f"{_stem(path.name)}-{_options_key(sha, center, radius_km)}"
    else:
        out = Path(out_dir)
    save_bundle(hmap, out)
    return out, hmap, elapsed
