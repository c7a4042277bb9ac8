"""Real feature names for training: every named feature of the shipped OSM extracts and twins.

The translator must keep a name whole whatever its shape ("Salt and Pepper
Deli", "Barnes & Noble", "Dave's Marketplace", "5th Street Station",
"St. Ann's Church") and in many languages, so the generator fills its slots
with the names people will actually meet: the ``name`` tag of every node,
way and relation of the extracts in ``navchat/data/osm/`` and of the
Providence twin. The list is extracted once (``python -m
navchat.nl.training.real_names``) into ``data/osm_names.txt.gz`` and shipped, so
training never depends on a map cache.
"""

from __future__ import annotations

import gzip
import re
import sys
import unicodedata
from collections.abc import Iterable
from functools import cache
from importlib import resources
from pathlib import Path

__all__ = ["extract_names", "keep_name", "real_names"]

_FILE = "data/osm_names.txt.gz"
_MAX_WORDS = 6
_MAX_CHARS = 40


def keep_name(name: str) -> bool:
    """Whether a feature name is usable in a typed command.

    Short (at most six words, 40 characters), in Latin script, without
    control characters, commas and brackets, or the arrows and separators of
    transit route names ("18 : Monaco => Menton"), and left whole by
    :func:`navchat.nl.spans.tidy_spans`.
    """
    name = name.strip()
    if not name or len(name) > _MAX_CHARS or len(name.split()) > _MAX_WORDS:
        return False
    if re.search(r"=>|->|[|;:<>{}\[\]()\",\\]", name):
        return False  # a comma or bracket inside a name reads as a list or an aside
    from navchat.nl.spans import tidy_spans

    if tidy_spans(name, [(0, len(name))]) != [(0, len(name))]:
        return False  # the span tidier would cut it ("Lda.", "the"): not a whole name
    letters = [ch for ch in name if ch.isalpha()]
    if len(letters) < 2:
        return False
    if any(unicodedata.category(ch).startswith("C") for ch in name):
        return False
    return all(ch.isascii() or "LATIN" in unicodedata.name(ch, "") for ch in letters)


def extract_names(paths: Iterable[Path]) -> list[str]:
    """The distinct usable ``name`` tags of the OSM files ``paths``, sorted."""
    import osmium

    names: set[str] = set()

    class _Names(osmium.SimpleHandler):
        def _take(self, obj: object) -> None:
            name = obj.tags.get("name")  # type: ignore[attr-defined]
            if name and keep_name(name):
                names.add(" ".join(name.split()))

        node = way = relation = _take

    for path in paths:
        _Names().apply_file(str(path))
    return sorted(names)


@cache
def real_names() -> tuple[str, ...]:
    """The shipped list (see the module docstring)."""
    raw = resources.files("navchat.nl").joinpath(_FILE).read_bytes()
    return tuple(gzip.decompress(raw).decode("utf-8").splitlines())


def _main() -> None:
    """Write ``data/osm_names.txt.gz`` from the shipped extracts and the 80 km twin."""
    import tempfile

    from navchat.maps.twin.generate import write_twin_pbf

    osm = Path(__file__).resolve().parents[1] / "data" / "osm"
    with tempfile.TemporaryDirectory() as tmp:
        twin = write_twin_pbf(Path(tmp) / "twin.osm.pbf", radius_km=80, seed=0, progress=False)
        names = extract_names([*sorted(osm.glob("*.osm.pbf")), twin])
    out = Path(__file__).resolve().parent / _FILE
    out.write_bytes(gzip.compress(("\n".join(names) + "\n").encode("utf-8"), mtime=0))
    sys.stdout.write(f"wrote {len(names):,} names to {out}\n")


if __name__ == "__main__":
    _main()
