"""One check for every piece of text a person types, whatever face it comes through.

Utterances (translate, plan, chat, batch), place expressions (ground) and
bound names (plan-ltl ``--bind``) all pass :func:`check_text` first, so a
control character or a megabyte of input is refused the same way everywhere.

>>> check_text("  go to\\tBoston ", "utterance")
'go to Boston'
>>> check_text("Bos\\x1bton", "place expression")
Traceback (most recent call last):
...
navchat.errors.BadInputError: the place expression contains the control character U+001B: ...
"""

from __future__ import annotations

import unicodedata

from navchat.errors import BadInputError

__all__ = ["check_text"]

_CONTROL = ("Cc", "Cf", "Cs", "Co", "Cn")


def check_text(text: object, what: str, max_chars: int = 1000) -> str:
    """``text`` with tabs as spaces and outer white space removed.

    Raises
    ------
    BadInputError
        When it is not a string, is empty, is longer than ``max_chars``, or holds a
        control character.
    """
    if not isinstance(text, str):
        msg = f"the {what} must be text, not {type(text).__name__}"
        raise BadInputError(msg)
    text = text.replace("\t", " ").strip()
    if not text:
        example = "'go to Boston'" if what == "utterance" else "'Boston' or 'the state forest'"
        msg = f"the {what} is empty: type one such as {example}"
        raise BadInputError(msg)
    if len(text) > max_chars:
        msg = f"the {what} is {len(text)} characters long: keep it under {max_chars}"
        raise BadInputError(msg)
    for ch in text:
        if unicodedata.category(ch) in _CONTROL:
            msg = (
                f"the {what} contains the control character U+{ord(ch):04X}: "
                "remove it and type plain text"
            )
            raise BadInputError(msg)
    return text
