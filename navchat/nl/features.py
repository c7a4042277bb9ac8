"""Word pieces, span labels and mention numbers shared by training and inference."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = [
    "MAX_PIECES",
    "PSEUDO_NAMES",
    "bio_labels",
    "lift_text",
    "mention_ids",
    "mention_numbers",
    "spans_from_tags",
]

MAX_PIECES = 96
# Stand-ins for the places in the lifted utterance: each one word piece of the
# MiniLM vocabulary, so the encoder reads "go to alpha via bravo" in context.
PSEUDO_NAMES = ("alpha", "bravo", "charlie", "delta", "echo", "oscar")


def lift_text(
    text: str, spans: Sequence[tuple[int, int]], numbers: Sequence[int]
) -> tuple[str, list[tuple[int, int]]]:
    """The utterance with mention ``k`` replaced by ``PSEUDO_NAMES[k - 1]``, and their spans."""
    out, new, pos = "", [], 0
    for (s, e), n in zip(spans, numbers, strict=True):
        out += text[pos:s]
        name = PSEUDO_NAMES[n - 1]
        new.append((len(out), len(out) + len(name)))
        out += name
        pos = e
    return out + text[pos:], new


def bio_labels(offsets: Sequence[tuple[int, int]], spans: Sequence[tuple[int, int]]) -> np.ndarray:
    """B/I/O labels (0/1/2) of word pieces with character ``offsets`` for ``spans``."""
    out = np.zeros(len(offsets), dtype=np.int64)
    for s, e in spans:
        first = True
        for i, (a, b) in enumerate(offsets):
            if b <= a or b <= s or a >= e:
                continue
            out[i] = 1 if first else 2
            first = False
    return out


def mention_numbers(text: str, spans: Sequence[tuple[int, int]]) -> list[int]:
    """Mention number (1-based) of each span; the same words (any case) share one."""
    seen: dict[str, int] = {}
    out = []
    for s, e in spans:
        key = " ".join(text[s:e].lower().split())
        out.append(seen.setdefault(key, len(seen) + 1))
    return out


def mention_ids(
    offsets: Sequence[tuple[int, int]], spans: Sequence[tuple[int, int]], numbers: Sequence[int]
) -> tuple[np.ndarray, np.ndarray]:
    """Per word piece: mention number (0 outside spans) and the keep mask.

    Special tokens (empty offsets) are kept as context; of a span's word
    pieces only the first is kept.
    """
    ment = np.zeros(len(offsets), dtype=np.int64)
    keep = np.ones(len(offsets), dtype=bool)
    for (s, e), n in zip(spans, numbers, strict=True):
        first = True
        for i, (a, b) in enumerate(offsets):
            if b <= a or b <= s or a >= e:
                continue
            ment[i] = n
            keep[i] = first
            first = False
    return ment, keep


def spans_from_tags(
    text: str, offsets: Sequence[tuple[int, int]], tags: Sequence[int]
) -> list[tuple[int, int]]:
    """Character spans from B/I/O tags, widened to whole words.

    An ``I`` without a preceding span starts one (the tagger's slip, not the
    user's), and a span never ends inside a word.
    """
    spans: list[tuple[int, int]] = []
    cur: list[int] | None = None
    for (a, b), t in zip(offsets, tags, strict=True):
        if b <= a:
            if cur is not None:
                spans.append((cur[0], cur[1]))
                cur = None
            continue
        if t == 1 or (t == 2 and cur is None):
            if cur is not None:
                spans.append((cur[0], cur[1]))
            cur = [a, b]
        elif t == 2 and cur is not None:
            cur[1] = b
        elif cur is not None:
            spans.append((cur[0], cur[1]))
            cur = None
    if cur is not None:
        spans.append((cur[0], cur[1]))
    out: list[tuple[int, int]] = []
    for s, e in spans:
        while s > 0 and (text[s - 1].isalnum() or text[s - 1] in "'"):
            s -= 1
        while e < len(text) and (text[e].isalnum() or text[e] == "'"):
            e += 1
        if out and s <= out[-1][1]:
            out[-1] = (out[-1][0], max(e, out[-1][1]))
        else:
            out.append((s, e))
    return out
