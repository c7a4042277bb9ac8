"""Typed errors shared by every part of nav-chat.

Each error carries the ``code`` used in JSON records (docs/contract.md, "Error codes") and
the CLI exit code (0 ok, 1 no plan exists, 2 bad input, 3 internal error). Every
deliberate error of every part is defined here, so that a caller catches one family.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "AmbiguousPlaceError",
    "AmbiguousReadingError",
    "ApproximatePlaceError",
    "BadFormulaError",
    "BadInputError",
    "InternalError",
    "MapError",
    "MonaMissingError",
    "NavChatError",
    "TimeCapError",
    "UnknownOptionError",
    "UnknownPlaceError",
    "UnreachableError",
    "UnsatisfiableError",
    "error_record",
    "exit_code_of",
]


class NavChatError(Exception):
    """Base class of every error nav-chat raises on purpose.

    Parameters
    ----------
    message : str
        One line naming the problem and what to do about it.
    """

    code: str = "internal_error"
    exit_code: int = 3

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message

    def to_dict(self) -> dict[str, str]:
        """Return the ``error`` object of a JSON record."""
        return {"code": self.code, "message": self.message}


class BadInputError(NavChatError, ValueError):
    """The user's input (file, option, utterance) cannot be used."""

    code = "bad_input"
    exit_code = 2


class UnknownOptionError(BadInputError, TypeError):
    """A keyword that is no option of the call (a ``TypeError`` too, as Python's own would be)."""


class BadFormulaError(BadInputError):
    """An LTLf formula is malformed or uses unknown operators."""

    code = "bad_formula"


class UnknownPlaceError(BadInputError):
    """A place name or feature reference matches nothing on the map."""

    code = "unknown_place"


class ApproximatePlaceError(BadInputError):
    """A place was grounded only to a look-alike of its name, and ``--strict`` refuses that."""

    code = "approximate_place"


class AmbiguousPlaceError(BadInputError):
    """A place name said without its state names towns in two states ("Scituate").

    Nothing is planned: the wrong state's town must not be flown to.
    ``candidates`` holds the places to choose from, nearest the start first,
    each a dict with ``name``, ``state``, ``level``, ``lat``, ``lon``, ``km``
    (from the start) and ``expression`` (the name with its state, e.g.
    ``"Scituate, RI"``, which grounds to that one); ``letter`` is the
    proposition ("" when grounding alone).
    """

    code = "ambiguous_place"

    def __init__(
        self, message: str, candidates: tuple[dict[str, object], ...] = (), letter: str = ""
    ) -> None:
        super().__init__(message)
        self.candidates = candidates
        self.letter = letter

    def to_dict(self) -> dict[str, object]:  # type: ignore[override]
        """The ``error`` object, with the candidate places."""
        out: dict[str, object] = {"code": self.code, "message": self.message}
        if self.letter:
            out["letter"] = self.letter
        out["candidates"] = list(self.candidates)
        return out


class MapError(BadInputError):
    """A map source or bundle cannot be read, built or loaded."""

    code = "map_error"


class AmbiguousReadingError(BadInputError):
    """The command has more than one plausible reading, or none that fits its words.

    Nothing is planned: a misread command must not be flown. ``candidates``
    holds the readings to choose from, best first, each a dict with
    ``lifted``, ``propositions``, ``words`` (the reading in English) and
    ``confidence``.
    """

    code = "ambiguous_reading"

    def __init__(
        self, message: str, candidates: tuple[dict[str, object], ...] = (), why: str = ""
    ) -> None:
        super().__init__(message)
        self.candidates = candidates
        self.why = why  # what makes it unclear, when the words say ("it corrects itself ...")

    def to_dict(self) -> dict[str, object]:  # type: ignore[override]
        """The ``error`` object, with the candidate readings."""
        return {"code": self.code, "message": self.message, "candidates": list(self.candidates)}


class UnsatisfiableError(NavChatError):
    """The formula has no satisfying finite trace at all."""

    code = "unsatisfiable"
    exit_code = 1


class UnreachableError(NavChatError):
    """The formula is satisfiable but no path on this map satisfies it."""

    code = "unreachable"
    exit_code = 1


class TimeCapError(UnreachableError):
    """A paper configuration ran past its time cap."""


class InternalError(NavChatError):
    """A bug: something nav-chat should have handled was not."""

    code = "internal_error"
    exit_code = 3


class MonaMissingError(InternalError):
    """The ``mona`` program that builds automata is not installed."""


_BY_CODE: dict[str, type[NavChatError]] = {
    cls.code: cls
    for cls in (
        BadInputError,
        BadFormulaError,
        AmbiguousReadingError,
        UnknownPlaceError,
        ApproximatePlaceError,
        AmbiguousPlaceError,
        MapError,
        UnsatisfiableError,
        UnreachableError,
        InternalError,
    )
}


def exit_code_of(code: str) -> int:
    """The CLI exit code for an error record's ``code``.

    Examples
    --------
    >>> exit_code_of("unreachable"), exit_code_of("ambiguous_reading"), exit_code_of("???")
    (1, 2, 3)
    """
    return _BY_CODE.get(code, InternalError).exit_code


def error_record(err: NavChatError, **context: Any) -> dict[str, Any]:
    """The JSON record of a failed command: ``status``, what was understood, ``error``.

    Every face (plan, batch, ground, translate, bench) writes its failures
    through this one function, so the records agree.

    Examples
    --------
    >>> error_record(BadInputError("empty command"), utterance="")
    {'status': 'error', 'utterance': '', 'error': {'code': 'bad_input', 'message': 'empty command'}}
    """
    context.pop("status", None)
    return {"status": "error", **context, "error": err.to_dict()}
