"""A bundle's files are hashed once; a file changed after that is hashed and refused again."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from navchat.errors import MapError
from navchat.maps import stamps
from navchat.maps.bundle import MANIFEST, load_bundle, save_bundle
from navchat.maps.hmap import HierarchicalMap


@pytest.fixture
def checked(
    liechtenstein: HierarchicalMap, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> tuple[Path, str]:
    """A bundle loaded once, whose stamp trusts files written just now (no racy margin)."""
    monkeypatch.setattr(stamps, "RACY_NS", -(10**18))
    out = save_bundle(liechtenstein, tmp_path / "hb")
    load_bundle(out)
    digest = json.loads((out / MANIFEST).read_text())["manifest_sha256"]
    return out, digest


def test_a_checked_bundle_is_not_hashed_again(checked: tuple[Path, str]) -> None:
    out, digest = checked
    files = json.loads((out / MANIFEST).read_text())["files"]
    assert set(stamps.unchanged(out, digest)) == set(files)
    assert stamps.unchanged(out, "another manifest") == {}


def test_a_file_changed_after_its_check_is_refused(checked: tuple[Path, str]) -> None:
    out, digest = checked
    lat = out / "lat.npy"
    before = lat.stat()
    data = bytearray(lat.read_bytes())
    data[-1] ^= 0xFF
    lat.write_bytes(bytes(data))
    # Same size, and the mtime set back: the ctime still tells.
    os.utime(lat, ns=(before.st_atime_ns, before.st_mtime_ns))
    assert "lat.npy" not in stamps.unchanged(out, digest)
    with pytest.raises(MapError, match=r"checksum mismatch in lat\.npy"):
        load_bundle(out)


def test_files_changed_close_to_the_stamp_are_hashed(
    liechtenstein: HierarchicalMap, tmp_path: Path
) -> None:
    out = save_bundle(liechtenstein, tmp_path / "hb")
    load_bundle(out)  # files written a moment ago: a coarse clock could hide a second write
    digest = json.loads((out / MANIFEST).read_text())["manifest_sha256"]
    assert (out / stamps.STAMP).is_file() and stamps.unchanged(out, digest) == {}


def test_a_read_only_bundle_is_checked_in_full(
    liechtenstein: HierarchicalMap, tmp_path: Path
) -> None:
    out = save_bundle(liechtenstein, tmp_path / "hb")
    out.chmod(0o555)
    try:
        if os.access(out, os.W_OK):  # root writes anyway
            pytest.skip("running as a user who can write a read-only directory")
        load_bundle(out)
        assert not (out / stamps.STAMP).exists()
    finally:
        out.chmod(0o755)
