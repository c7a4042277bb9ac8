"""An ordinal before a name is the order said, not part of the place."""

from __future__ import annotations

from navchat.nl.spans import tidy_spans


def _tidy(text: str, parts: list[str]) -> list[str]:
    spans = [(text.index(p), text.index(p) + len(p)) for p in parts]
    return [text[s:e] for s, e in tidy_spans(text, spans)]


def test_a_spoken_ordinal_is_dropped_from_the_place() -> None:
    # 'first Lincoln, second Cumberland, third Woonsocket' grounded 'second Cumberland'
    # and 'third Woonsocket' as look-alikes (approximate: the chat asked, --strict refused).
    text = "first Lincoln, second Cumberland, third Woonsocket"
    assert _tidy(text, ["Lincoln", "second Cumberland", "third Woonsocket"]) == [
        "Lincoln", "Cumberland", "Woonsocket",
    ]  # fmt: skip
    assert _tidy("go to Pawtucket, next Lincoln", ["Pawtucket", "next Lincoln"]) == [
        "Pawtucket", "Lincoln",
    ]  # fmt: skip


def test_a_name_that_begins_with_an_ordinal_keeps_it() -> None:
    text = "go to Second Street then Third Avenue"
    assert _tidy(text, ["Second Street", "Third Avenue"]) == ["Second Street", "Third Avenue"]
