"""Batch runs: one utterance per line in, one result record per line out.

Input lines are plain utterances, or JSON objects ``{"utterance": ...,
"start": "LAT,LON" | [lat, lon] | NAME}``. Blank lines and lines starting
with ``#`` are skipped. A bad line gives an error record (with its line
number) and the run goes on.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from navchat.errors import BadInputError

if TYPE_CHECKING:
    from navchat.api import Navigator

__all__ = ["BatchItem", "parse_batch_lines", "run_batch"]


@dataclass(frozen=True)
class BatchItem:
    """One input line: its number, the utterance, and an optional start."""

    line: int
    utterance: str
    start: str | tuple[float, float] | None = None
    error: str | None = None


def _start_of(value: Any) -> str | tuple[float, float] | None:
    if value is None or isinstance(value, str):
        return value
    if isinstance(value, list | tuple) and len(value) == 2:
        return (float(value[0]), float(value[1]))
    if isinstance(value, dict) and {"lat", "lon"} <= value.keys():
        return (float(value["lat"]), float(value["lon"]))
    msg = f"'start' must be \"LAT,LON\", [lat, lon], {{'lat','lon'}} or a place name, not {value!r}"
    raise BadInputError(msg)


def parse_batch_lines(lines: Iterable[str]) -> Iterator[BatchItem]:
    """Read batch input lines into items; malformed lines become items with ``error``.

    Examples
    --------
    >>> lines = ["go to Lincoln", "", '{"utterance": "go to Warren", "start": [41.8, -71.4]}']
    >>> [(i.utterance, i.start) for i in parse_batch_lines(lines)]
    [('go to Lincoln', None), ('go to Warren', (41.8, -71.4))]
    """
    for number, raw in enumerate(lines, start=1):
        text = raw.strip()
        if not text or text.startswith("#"):
            continue
        if not text.startswith("{"):
            yield BatchItem(number, text)
            continue
        try:
            obj = json.loads(text)
            utterance = obj["utterance"]
            if not isinstance(utterance, str):
                msg = "'utterance' must be a string"
                raise BadInputError(msg)
            yield BatchItem(number, utterance, _start_of(obj.get("start")))
        except (json.JSONDecodeError, KeyError, TypeError, ValueError, BadInputError) as err:
            detail = (
                err.message if isinstance(err, BadInputError) else f"{type(err).__name__}: {err}"
            )
            yield BatchItem(
                number, text, error=f"line {number} is not a usable JSON record ({detail})"
            )


def run_batch(
    nav: Navigator,
    lines: Iterable[str],
    *,
    planner: str = "exact",
    k: int = 5,
    threshold: float = 0.55,
    clearance_m: float = 25.0,
) -> Iterator[dict[str, Any]]:
    """Plan every line; yield one record per line (errors included, with ``line``).

    ``clearance_m`` metres are kept from every place a command forbids.
    """
    for item in parse_batch_lines(lines):
        if item.error is not None:
            yield {
                "status": "error",
                "line": item.line,
                "utterance": item.utterance,
                "error": {"code": "bad_input", "message": item.error},
            }
            continue
        record = nav.plan_record(
            item.utterance, start=item.start, planner=planner, k=k, threshold=threshold,
            clearance_m=clearance_m,
        )  # fmt: skip
        yield {"line": item.line, **record}
