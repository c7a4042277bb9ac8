"""The roles and order cues of a command whose place mentions are given (no model needed)."""

from __future__ import annotations

from navchat.nl.features import mention_numbers
from navchat.nl.order import OrderCues, order_cues
from navchat.nl.roles import read_roles


def roles_and_cues(text: str, places: list[str]) -> tuple[dict[str, list[str]], OrderCues]:
    """Mention name (``p1``…) → roles, and the order cues, of ``places`` in ``text`` in order."""
    spans, pos = [], 0
    for p in places:
        s = text.index(p, pos)
        spans.append((s, s + len(p)))
        pos = s + len(p)
    found = read_roles(text, spans)
    numbers = mention_numbers(text, spans)
    roles: dict[str, list[str]] = {}
    for k, r in zip(numbers, found.roles, strict=True):
        roles.setdefault(f"p{k}", []).append(r)
    return roles, order_cues(text, spans, found.roles, numbers)
