"""The chat's own words (``help``, ``pick b 2``, ``clearance 50``, ...) and its help text.

A line that starts with one of these words is the session's when what follows
fits the word ("always b" corrects a reading); otherwise it is a command to the
robot ("always avoid Pawtucket and go to Lincoln").

>>> is_session_word("start", "41.8,-71.4"), is_session_word("start", "by going to Lincoln")
(True, False)
>>> is_session_word("start", "Scituate, RI"), is_session_word("start", "Lincoln, then go to Warren")
(True, False)
>>> is_session_word("clearance", "100 m"), is_session_word("clearance", "of Pawtucket please")
(True, False)
"""

from __future__ import annotations

import re

from navchat.errors import BadInputError, NavChatError

__all__ = ["HELP", "is_session_word", "read_metres", "sorry"]

HELP = """Tell the robot where to go, in plain English, e.g.
  go to Boston and go through the state forest on the way
  fly to Lincoln but never enter Pawtucket
Then:
  why              how the command was read, and the proof that the plan obeys it
  pick b 2         ground proposition b to its 2nd candidate and plan again
  always b         avoid b for the whole flight, not only on the way
  enroute b        avoid b only until the goal is reached
  read FORMULA     take this reading instead (same letters), e.g. read F(b & F(a)) & G(!c)
  start 41.8,-71.4 set where the robot is (or: start Providence)
  planner a-s      use another planner (exact, na-ns, na-s, a-s, a-ns)
  clearance 50     metres kept from every place a command forbids (25 by default; 0: none)
  export gpx FILE  write the last plan (geojson, gpx, kml, qgc, waypoints)
  undo             go back to the plan before
  quit             leave
Corrections in words change the last task:
  no, avoid Cumberland too · also go through Smithfield · and then come back
  instead of Warren go to Bristol · not Lincoln, Cumberland"""

_UNIT = r"(?:\s*(?:m|metres|meters))?"
# What follows a session word when the line is that word and not a command to
# the robot: "always b" corrects a reading, "always avoid Pawtucket and go to
# Lincoln" is a command; "start Providence" sets the start, "start by going to
# Lincoln" is a command; "start Scituate, RI" names the state, as the
# answer to a name in two states says to.
_ARGUMENTS = {
    "help": r"", "quit": r"", "exit": r"", "why": r"", "undo": r"",
    "pick": r"[a-z]\s+\d+", "always": r"[a-z]", "enroute": r"[a-z]",
    "start": r"-?\d+(?:\.\d+)?\s*,\s*-?\d+(?:\.\d+)?"
             r"|(?!(?:by|at|from|with|going)\b)[^,;]{1,60}(?:,\s*[A-Za-z][A-Za-z. ]{1,20})?",
    "planner": r"[a-z-]+", "export": r"\w+(?:\s+\S+)?", "read": r".*[()!&|].*|[a-z]",
    "clearance": rf"(?:\S+{_UNIT})?",
}  # fmt: skip
_COMMAND_WORDS = re.compile(r"\b(?:go|head|fly|drive|then|via|through|visit|avoid|to)\b", re.I)


def is_session_word(word: str, rest: str) -> bool:
    """Whether ``word`` followed by ``rest`` is one of the session's words, not a command."""
    pattern = _ARGUMENTS.get(word)
    if pattern is None or not re.fullmatch(pattern, rest):
        return False
    return (
        word != "start"
        or re.fullmatch(r"[-\d.,\s]+", rest) is not None
        or not (_COMMAND_WORDS.search(rest))
    )


def read_metres(rest: str) -> float:
    """The number of metres in "100", "100 m", "2.5metres".

    Raises
    ------
    BadInputError
        When it is not a number (the range is checked by the plan options).
    """
    text = re.sub(rf"{_UNIT}$", "", rest.strip(), flags=re.I)
    try:
        return float(text)
    except ValueError:
        msg = f"say 'clearance METRES', e.g. 'clearance 50', not 'clearance {rest}'"
        raise BadInputError(msg) from None


def sorry(err: NavChatError) -> str:
    """The chat's answer to an error, with the chat's word where the message gives a flag.

    The planner's messages name the command line's ``--clearance-m``; in the
    chat the clearance is changed by saying ``clearance METRES``.

    >>> sorry(BadInputError("set a smaller clearance (--clearance-m 144)"))
    "Sorry: set a smaller clearance (say 'clearance 144')"
    """

    def word(m: re.Match[str]) -> str:
        return f"say 'clearance {m.group(1) or 'METRES'}'"

    message = re.sub(r"--clearance-m(?: (\d+(?:\.\d+)?))?", word, err.message)
    return f"Sorry: {message}"
