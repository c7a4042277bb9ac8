"""Which of a bundle's files passed their sha256 check, and are unchanged since.

Checking every file of the 80 km twin against its sha256 reads and hashes
146 MB, 0.1 s of CPU in every fresh process. A bundle is written once and read
many times, so a full check is remembered in a stamp beside the files
(:data:`STAMP`): each file's size, device, inode, mtime and ctime in
nanoseconds. A file whose stat still matches its stamp is not hashed again.
Any write to a file moves its mtime and its ctime, and the ctime cannot be set
back (``touch`` and ``os.utime`` move it forward), so an edited, truncated or
replaced file is hashed and refused as before; a copied bundle has new inodes
and is checked in full. A file changed within :data:`RACY_NS` of the stamp is
hashed anyway: a filesystem's clock may be coarser than two writes (git's
"racily clean" rule).

A bundle that cannot be written (a read-only cache) keeps no stamp and is
checked in full each time, as before.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
import time
from collections.abc import Mapping
from pathlib import Path

__all__ = ["RACY_NS", "STAMP", "file_stat", "unchanged", "write_stamp"]

#: The stamp file in a bundle directory (not listed in its manifest).
STAMP = ".checked.json"
#: Files changed this close to the stamp's writing are not trusted.
RACY_NS = 2_000_000_000


def file_stat(p: Path) -> list[int]:
    """What the stamp keeps of a file: size, device, inode, mtime and ctime (ns)."""
    st = p.stat()
    return [st.st_size, st.st_dev, st.st_ino, st.st_mtime_ns, st.st_ctime_ns]


def unchanged(d: Path, manifest_sha256: str) -> dict[str, list[int]]:
    """The files of bundle ``d`` that passed their check and are unchanged since, with their stat.

    Empty when there is no stamp, or it is unreadable or of another manifest.
    """
    try:
        stamp = json.loads((d / STAMP).read_text(encoding="utf-8"))
        if stamp["manifest_sha256"] != manifest_sha256:
            return {}
        cutoff = int(stamp["written_ns"]) - RACY_NS
        files = dict(stamp["files"])
    except (OSError, ValueError, KeyError, TypeError):
        return {}
    trusted = {}
    for name, was in files.items():
        try:
            now = file_stat(d / name)
        except OSError:
            continue
        if now == was and now[3] < cutoff and now[4] < cutoff:
            trusted[str(name)] = now
    return trusted


def write_stamp(d: Path, manifest_sha256: str, checked: Mapping[str, list[int]]) -> None:
    """Remember that the files ``checked`` (name: :func:`file_stat` before it was read) passed.

    The stat is the one taken before the file was read, so a file changed
    while it was hashed does not match its stamp. Written to a temporary
    file and renamed into place, so a concurrent reader sees the old stamp
    or the new one; a bundle that cannot be written is left without one.
    """
    tmp = None
    try:
        files = {name: checked[name] for name in sorted(checked)}
        stamp = {"manifest_sha256": manifest_sha256, "written_ns": time.time_ns(), "files": files}
        fd, tmp = tempfile.mkstemp(prefix=".checked.", suffix=".tmp", dir=d)
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(stamp, fh)
        os.chmod(tmp, 0o644)  # mkstemp's file is private; the bundle's files are not
        os.replace(tmp, d / STAMP)
    except OSError:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
