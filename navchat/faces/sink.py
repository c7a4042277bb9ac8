"""Where a run's JSON records go: a file replaced only when the run ends, or a stream.

Records are written to a temporary file beside the target and renamed over it
at the end, so a run that is killed leaves the old output as it was, and a
finished record is never lost to a half-written file. Targets that are not
regular files (``/dev/stdout``, a pipe, a device) are written directly.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from navchat.errors import BadInputError

__all__ = ["RecordSink"]


class RecordSink:
    """A context manager that writes one JSON record per line to ``target`` (or ``stream``).

    Raises
    ------
    BadInputError
        When the target cannot be written (on opening, on a write, or on the rename).
    """

    def __init__(self, target: Path | None, stream: IO[str] | None = None) -> None:
        self.target = target
        self._stream = stream
        self._tmp: Path | None = None
        self._fh: IO[str] | None = None

    def __enter__(self) -> RecordSink:
        if self.target is None:
            return self
        try:
            if self.target.exists() and not self.target.is_file():
                self._fh = self.target.open("w", encoding="utf-8")
            else:
                fd, name = tempfile.mkstemp(
                    prefix=f".{self.target.name}.", suffix=".tmp", dir=self.target.parent
                )
                self._tmp = Path(name)
                self._fh = os.fdopen(fd, "w", encoding="utf-8")
        except OSError as err:
            self._fail(err)
        return self

    def write(self, record: dict[str, Any]) -> None:
        """Write one record and flush it."""
        out = self._fh if self._fh is not None else self._stream
        if out is None:
            return
        try:
            out.write(json.dumps(record, ensure_ascii=False) + "\n")
            out.flush()
        except OSError as err:
            self._fail(err)

    def __exit__(
        self,
        kind: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if self._fh is None:
            return
        try:
            self._fh.close()
            if self._tmp is not None and self.target is not None:
                # Finished records are kept even when the run stops early (Ctrl-C, a bad file).
                os.replace(self._tmp, self.target)
                self._tmp = None
        except OSError as err:
            if kind is None:
                self._fail(err)
        finally:
            if self._tmp is not None:
                with contextlib.suppress(OSError):
                    self._tmp.unlink()

    def _fail(self, err: OSError) -> None:
        msg = f"cannot write the records to {self.target}: {err.strerror or err}"
        raise BadInputError(msg) from None
