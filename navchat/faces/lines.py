"""Input files of one item per line (batch commands, expressions, utterances), streamed.

A file is read line by line, never whole, so a huge or endless input
(``/dev/zero``) cannot exhaust memory. A line that is not UTF-8 or is over
:data:`MAX_LINE_CHARS` becomes its own error; the lines after it are read as
usual.

>>> import io
>>> lines = list(iter_lines(io.BytesIO(b"go to Lincoln\\n\\xff\\xfe bad\\ngo to Warren")))
>>> [(x.number, x.text, x.error is None) for x in lines]
[(1, 'go to Lincoln', True), (2, '', False), (3, 'go to Warren', True)]
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from navchat.errors import BadInputError

__all__ = ["MAX_LINE_CHARS", "InputLine", "iter_lines", "open_lines"]

#: Far above any command (utterances are at most a few hundred characters).
MAX_LINE_CHARS = 10_000
_MAX_SKIP_BYTES = 1 << 20  # an over-long line must end within this, or the file is not text


@dataclass(frozen=True)
class InputLine:
    """One line of an input file: its number, its text, or why it cannot be used."""

    number: int
    text: str
    error: str | None = None


def iter_lines(stream: BinaryIO, max_chars: int = MAX_LINE_CHARS) -> Iterator[InputLine]:
    """The lines of a binary stream, decoded one at a time.

    Raises
    ------
    BadInputError
        When a line has no end within a megabyte (not a text file); the lines
        before it have been yielded.
    """
    limit = 4 * max_chars + 2  # UTF-8 takes at most four bytes a character
    number = 0
    while raw := stream.readline(limit):
        number += 1
        if len(raw) == limit and not raw.endswith(b"\n"):
            _skip_rest(stream, number)
            yield InputLine(number, "", f"line {number} is over {max_chars:,} characters long")
            continue
        try:
            text = raw.decode("utf-8").rstrip("\r\n")
        except UnicodeDecodeError as err:
            bad = raw[err.start : err.start + 1].hex()
            msg = f"line {number} is not UTF-8 text (byte 0x{bad} at column {err.start + 1})"
            yield InputLine(number, "", msg)
            continue
        if len(text) > max_chars:
            yield InputLine(number, "", f"line {number} is over {max_chars:,} characters long")
            continue
        yield InputLine(number, text)


def _skip_rest(stream: BinaryIO, number: int) -> None:
    skipped = 0
    while chunk := stream.readline(1 << 16):
        if chunk.endswith(b"\n"):
            return
        skipped += len(chunk)
        if skipped > _MAX_SKIP_BYTES:
            msg = f"line {number} does not end within a megabyte: this is not a text file of lines"
            raise BadInputError(msg)


def open_lines(path: Path) -> BinaryIO:
    """Open an input file for :func:`iter_lines` (``-``: standard input).

    Raises
    ------
    BadInputError
        When the file is missing, a folder, or unreadable.
    """
    if str(path) == "-":  # commands piped in: `... | nav-chat batch -`
        return sys.stdin.buffer
    if path.is_dir():
        msg = f"{path} is a folder: give a text file with one item per line"
        raise BadInputError(msg)
    try:
        return path.open("rb")
    except FileNotFoundError:
        msg = f"no such file: {path}"
        raise BadInputError(msg) from None
    except OSError as err:
        msg = f"cannot read {path}: {err.strerror or err}"
        raise BadInputError(msg) from None
