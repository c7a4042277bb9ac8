"""Batch runs: one utterance per line in, one result record per line out.

Input lines are plain utterances, or JSON objects ``{"utterance": ...,
"start": "LAT,LON" | [lat, lon] | NAME, "clearance_m": METRES}`` (start and
clearance optional: the run's own otherwise). Blank lines and lines starting
with ``#`` are skipped. A bad line gives an error record (with its line
number) and the run goes on; so does a key no line takes (a misspelt
"clearance" would otherwise be flown with the run's clearance, silently).
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from navchat.errors import BadInputError, error_record
from navchat.faces.lines import InputLine
from navchat.planner.options import PlanOptions

if TYPE_CHECKING:
    from navchat.api import Navigator

__all__ = ["BatchItem", "parse_batch_lines", "run_batch"]


@dataclass(frozen=True)
class BatchItem:
    """One input line: its number, the utterance, an optional start and clearance."""

    line: int
    utterance: str
    start: str | tuple[float, float] | None = None
    error: str | None = None
    clearance_m: float | None = None


_KEYS = ("utterance", "start", "clearance_m")


def _start_of(value: Any) -> str | tuple[float, float] | None:
    if value is None or isinstance(value, str):
        return value
    try:
        if isinstance(value, list | tuple) and len(value) == 2:
            return (float(value[0]), float(value[1]))
        if isinstance(value, dict) and {"lat", "lon"} <= value.keys():
            return (float(value["lat"]), float(value["lon"]))
    except (TypeError, ValueError):
        pass  # not numbers: said below, as for any other shape
    msg = f"'start' must be \"LAT,LON\", [lat, lon], {{'lat','lon'}} or a place name, not {value!r}"
    raise BadInputError(msg)


def _json_item(number: int, text: str) -> BatchItem:
    """The item of a JSON line, or one with the error said in words (no Python names)."""
    try:
        obj = json.loads(text)
        if not isinstance(obj, dict) or "utterance" not in obj:
            msg = 'it needs an "utterance" (the command), as in {"utterance": "go to Lincoln"}'
            raise BadInputError(msg)
        if not isinstance(obj["utterance"], str):
            msg = "'utterance' must be a string"
            raise BadInputError(msg)
        unknown = sorted(set(obj) - set(_KEYS))
        if unknown:
            msg = f"no line takes {', '.join(map(repr, unknown))} (only {', '.join(_KEYS)})"
            raise BadInputError(msg)
        clearance = obj.get("clearance_m")
        if clearance is not None:
            PlanOptions(clearance_m=clearance)  # zero or more finite metres, else said here
        start = _start_of(obj.get("start"))
        return BatchItem(number, obj["utterance"], start, clearance_m=clearance)
    except json.JSONDecodeError as err:  # one line: its column says where
        detail = f"{err.msg} at column {err.colno}"
    except BadInputError as err:
        detail = err.message
    error = f"line {number} is not a usable JSON record: {detail}"
    return BatchItem(number, text.strip(), error=error)


def parse_batch_lines(lines: Iterable[str | InputLine]) -> Iterator[BatchItem]:
    """Read batch input lines into items; malformed lines become items with ``error``.

    ``lines`` are texts (numbered from 1) or :class:`InputLine` values from
    :func:`navchat.faces.lines.iter_lines`, whose own errors are kept.

    Examples
    --------
    >>> lines = ["go to Lincoln", "", '{"utterance": "go to Warren", "start": [41.8, -71.4]}']
    >>> [(i.utterance, i.start) for i in parse_batch_lines(lines)]
    [('go to Lincoln', None), ('go to Warren', (41.8, -71.4))]
    """
    for count, line in enumerate(lines, start=1):
        number = line.number if isinstance(line, InputLine) else count
        if isinstance(line, InputLine) and line.error is not None:
            yield BatchItem(number, line.text, error=line.error)
            continue
        raw = line.text if isinstance(line, InputLine) else line
        text = raw.strip()
        if not text or text.startswith("#"):
            continue
        if not text.startswith("{"):
            yield BatchItem(number, text)
            continue
        yield _json_item(number, raw)  # as in the file, so that a column is the file's


def run_batch(
    nav: Navigator,
    lines: Iterable[str | InputLine],
    options: PlanOptions | None = None,
    **overrides: Any,
) -> Iterator[dict[str, Any]]:
    """Plan every line; yield one record per line (errors included, with ``line``).

    The options are checked once, before the first line (``BadInputError``);
    a line's own ``start`` and ``clearance_m`` replace the options' for that line.
    """
    opts = PlanOptions.of(options, **overrides)
    for item in parse_batch_lines(lines):
        if item.error is not None:
            err = BadInputError(item.error)
            yield {"line": item.line, **error_record(err, utterance=item.utterance)}
            continue
        own = {"start": item.start, "clearance_m": item.clearance_m}
        line_opts = PlanOptions.of(opts, **{k: v for k, v in own.items() if v is not None})
        record = nav.plan_record(item.utterance, line_opts)
        yield {"line": item.line, **record}
