"""The terminal dialogue's logic, kept apart from the terminal so it can be tested.

A :class:`ChatSession` takes one line at a time and answers with text. A line
is either a command to the robot ("go to Boston and go through the state
forest on the way") or one of the session's own words:

``help``, ``quit``, ``why`` (the last plan's explanation and proof),
``pick b 2`` (ground proposition b to its 2nd candidate and plan again),
``always b`` / ``enroute b`` (avoid b the whole time / only on the way),
``read FORMULA`` (correct the reading),
``start LAT,LON`` or ``start NAME`` (where the robot is), ``undo`` (back to
the plan before), ``planner NAME``, ``clearance METRES`` (kept from every
place a command forbids), ``export FORMAT FILE``
(:mod:`navchat.faces.session_words`). After a plan, corrections in words
change the task ("no, avoid Cumberland too", "also go through Smithfield",
"and then come back", "instead of Warren go to Bristol", "not Lincoln,
Cumberland"; :mod:`navchat.faces.corrections`), and a question about an
unclear reading is answered with its number ("1").
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

from navchat.errors import AmbiguousReadingError, BadInputError, NavChatError
from navchat.faces.namesake_turns import namesake_question, open_question, pick_namesake
from navchat.faces.namesake_turns import read_choice as _choice
from navchat.faces.session_words import HELP, is_session_word, read_metres, sorry
from navchat.faces.turns import Turn, describe_turn
from navchat.nl.translation import options_in_words
from navchat.output.exports import export_plan
from navchat.planner.options import PlanOptions

if TYPE_CHECKING:
    from collections.abc import Callable

    from navchat.api import Navigator
    from navchat.grounding.resolver import Grounding
    from navchat.ltl.formula import Formula
    from navchat.nl.translate import Translation
    from navchat.planner.record import Plan

__all__ = ["ChatSession", "Turn"]


@dataclass
class ChatSession:
    """One operator's dialogue with the planner over one map.

    Parameters
    ----------
    nav : Navigator
        The facade that translates, grounds and plans.
    start : str or (lat, lon), optional
        The robot's position; the map's default start when None.
    picture_dir : Path, optional
        Where each plan's picture is written; no pictures when None.
    clearance_m : float
        Metres kept from every place a command forbids.
    """

    nav: Navigator
    start: str | tuple[float, float] | None = None
    picture_dir: Path | None = None
    planner: str = "exact"
    k: int = 5
    threshold: float = 0.55
    clearance_m: float = 25.0
    history: list[Turn] = field(default_factory=list)
    done: bool = False
    # A command waiting for a yes: some place was grounded only to a look-alike.
    pending: tuple[str, Translation, dict[str, Grounding]] | None = None
    # The question the last command left open: (utterance, candidate readings).
    asking: tuple[str, tuple[dict[str, object], ...]] | None = None
    # A place named in two states, waiting for its state: (..., the letter asked about).
    choosing: tuple[str, Translation, dict[str, Grounding], str] | None = None

    def __post_init__(self) -> None:
        # A bad clearance or planner is refused at once, not by every command after.
        PlanOptions(planner=self.planner, k=self.k, threshold=self.threshold,
                    clearance_m=self.clearance_m)  # fmt: skip

    def handle(self, line: str) -> str:
        """Answer one line of input (never raises for the user's mistakes)."""
        text = line.strip()
        if not text:
            return ""
        if self.pending is not None:
            return self._answer(text)
        word, _, rest = text.partition(" ")
        own = is_session_word(word.lower(), rest.strip()) and hasattr(self, f"_cmd_{word.lower()}")
        asked = open_question(self.asking, self.choosing)
        if own and asked:  # "help", "why", "start X" answer, and the question stays open
            reply = self._respond(text, own=True)
            return reply if self.done else f"{reply}\n{asked}"
        if self.choosing is not None and (picked := self._namesake_answer(text)) is not None:
            return picked
        if self.asking is not None:
            choice = _choice(text, len(self.asking[1]))
            utterance, options = self.asking
            self.asking = None
            if choice is not None:
                try:
                    return self._chosen(utterance, options[choice])
                except NavChatError as err:
                    return sorry(err)
        elif not asked and _choice(text, 9) is not None:
            return "Sorry: nothing was asked; give the robot a command, e.g. 'go to Boston'"
        return self._respond(text, own=own)

    def _respond(self, text: str, own: bool) -> str:
        """A session word's answer (``own``), or a correction's, or a new command's plan."""
        word, _, rest = text.partition(" ")
        try:
            if own:
                return str(getattr(self, f"_cmd_{word.lower()}")(rest.strip()))
            if self.history:
                corrected = self._correct(text)
                if corrected is not None:
                    return corrected
            return self._plan(text)
        except NavChatError as err:
            return sorry(err)
        except OSError as err:  # a file the user named (export) could not be written
            return f"Sorry: {err.filename or 'a file'}: {err.strerror or err}"
        except Exception as err:  # a bug must not end the session or lose its history
            return (
                f"Sorry: something went wrong inside nav-chat ({type(err).__name__}: {err}); "
                "this is a bug, please report it. Your earlier plans are kept."
            )

    def _cmd_help(self, _: str) -> str:
        return HELP

    def _cmd_quit(self, _: str) -> str:
        self.done = True
        return "Bye."

    _cmd_exit = _cmd_quit

    def _cmd_why(self, _: str) -> str:
        turn = self._last()
        proof = " → ".join("{" + ", ".join(s) + "}" if s else "{}" for s in turn.plan.trace)
        return f"{turn.plan.explanation}\nProof (labels along the flight): {proof or 'n/a'}"

    def _cmd_undo(self, _: str) -> str:
        if len(self.history) < 2:
            self.history.clear()
            return "Nothing before this; the plan is cleared."
        self.history.pop()
        return "Back to the plan before:\n" + describe_turn(self.history[-1], self.nav.map)

    def _cmd_start(self, rest: str) -> str:
        from navchat.planner.task import parse_start

        m = re.fullmatch(r"(-?\d+(?:\.\d+)?)\s*,\s*(-?\d+(?:\.\d+)?)", rest)
        start = (float(m.group(1)), float(m.group(2))) if m else rest
        # Checked now (a name on the map, a point on it), not by the next command.
        lat, lon = parse_start(self.nav.map, start)
        self.start = start
        return f"Start set to {rest}" + ("." if m else f" ({lat:.5f}, {lon:.5f}).")

    def _cmd_planner(self, rest: str) -> str:
        from navchat.planner.options import PLANNERS

        if rest not in PLANNERS:
            msg = f"unknown planner {rest!r}; choose one of {', '.join(PLANNERS)}"
            raise BadInputError(msg)
        self.planner = rest
        return f"Planner set to {rest}."

    def _cmd_clearance(self, rest: str) -> str:
        if not rest:
            return f"The clearance is {self.clearance_m:g} m ('clearance METRES' to change it)."
        metres = read_metres(rest)
        PlanOptions(clearance_m=metres)  # zero or more, finite
        self.clearance_m = metres
        if metres == 0:
            return "No clearance: a route may pass right by the places a command forbids."
        return f"Clearance set to {metres:g} m from every place a command forbids."

    def _cmd_export(self, rest: str) -> str:
        fmt, _, target = rest.partition(" ")
        if not target:
            msg = "say 'export FORMAT FILE', e.g. 'export gpx route.gpx'"
            raise BadInputError(msg)
        text = export_plan(self._last().plan.to_dict(), fmt)
        path = Path(target).expanduser()
        if path.is_dir():
            msg = f"{path} is a folder: say 'export {fmt} FILE' with a file name"
            raise BadInputError(msg)
        try:
            path.write_text(text, encoding="utf-8")
        except OSError as err:
            msg = f"cannot write {path}: {err.strerror or err}"
            raise BadInputError(msg) from None
        return f"Wrote {target}."

    def _cmd_pick(self, rest: str) -> str:
        m = re.fullmatch(r"([a-z])\s+(\d+)", rest)
        if m is None:
            msg = "say 'pick LETTER NUMBER', e.g. 'pick b 2'"
            raise BadInputError(msg)
        turn = self._last()
        letter, number = m.group(1), int(m.group(2))
        grounding = turn.groundings.get(letter)
        if grounding is None:
            known = ", ".join(turn.groundings)
            msg = f"there is no proposition {letter!r}; the last command has {known}"
            raise BadInputError(msg)
        if not 1 <= number <= len(grounding.candidates):
            msg = f"{letter} has candidates 1 to {len(grounding.candidates)}"
            raise BadInputError(msg)
        chosen = replace(grounding, candidates=(grounding.candidates[number - 1],), ambiguous=False)
        groundings = {**turn.groundings, letter: chosen}
        return self._replan(turn.utterance, turn.translation, groundings)

    def _cmd_always(self, rest: str) -> str:
        from navchat.ltl.rewrite import avoid_always

        return self._reread(lambda f: avoid_always(f, self._letter(rest)))

    def _cmd_enroute(self, rest: str) -> str:
        from navchat.ltl.rewrite import avoid_on_the_way

        return self._reread(lambda f: avoid_on_the_way(f, self._letter(rest)))

    def _cmd_read(self, rest: str) -> str:
        from navchat.ltl.formula import parse, propositions

        formula = parse(rest)
        turn = self._last()
        unknown = sorted(set(propositions(formula)) - set(turn.groundings))
        if unknown:
            known = ", ".join(turn.groundings)
            msg = f"{', '.join(unknown)} not in the last command; use its letters ({known})"
            raise BadInputError(msg)
        return self._reread(lambda _: formula)

    def _letter(self, rest: str) -> str:
        turn = self._last()
        if rest not in turn.groundings:
            known = ", ".join(turn.groundings)
            msg = f"say a letter of the last command ({known}), e.g. 'always b'"
            raise BadInputError(msg)
        return rest

    def _reread(self, change: Callable[[Formula], Formula]) -> str:
        """Plan the last command again under a corrected reading."""
        from navchat.ltl.formula import parse, propositions, to_str

        turn = self._last()
        formula = change(parse(turn.translation.lifted))
        used = set(propositions(formula))
        translation = replace(
            turn.translation,
            lifted=to_str(formula),
            propositions={k: v for k, v in turn.translation.propositions.items() if k in used},
        )
        groundings = {k: g for k, g in turn.groundings.items() if k in used}
        return self._replan(turn.utterance, translation, groundings)

    def _last(self) -> Turn:
        if not self.history:
            msg = "there is no plan yet: give a command first"
            raise BadInputError(msg)
        return self.history[-1]

    def _plan(self, utterance: str) -> str:
        try:
            translation = self.nav.translate(utterance)
        except AmbiguousReadingError as err:
            if not err.candidates:
                raise
            self.asking = (utterance, err.candidates)
            said = options_in_words(err.candidates)
            numbers = " or ".join(str(i) for i in range(1, len(err.candidates) + 1))
            why = f"{err.why[:1].upper()}{err.why[1:]}. " if err.why else ""
            return f"{why}Did you mean {said}? Say {numbers}, or rephrase the command."
        groundings = self.nav.ground_translation(translation, k=self.k, threshold=self.threshold)
        return self._ask_or_plan(utterance, translation, groundings)

    def _ask_or_plan(
        self, utterance: str, translation: Translation, groundings: dict[str, Grounding]
    ) -> str:
        """Plan, unless a place is named in two states or only a look-alike: then ask first."""
        asked = namesake_question(translation, groundings)
        if asked is not None:
            self.choosing = (utterance, translation, groundings, asked[0])
            return asked[1]
        unsure = [(letter, g) for letter, g in groundings.items() if g.approximate]
        if unsure:
            self.pending = (utterance, translation, groundings)
            lines = [f"  {letter} = {g.expression!r}: {g.reason}" for letter, g in unsure]
            return "\n".join(["I am not sure of a place:", *lines, "Use it anyway? (yes / no)"])
        return self._replan(utterance, translation, groundings)

    def _correct(self, text: str) -> str | None:
        """Change the current task by a correction in words, or None for a new command."""
        from navchat.faces.corrections import correct

        turn = self._last()
        result = correct(text, turn.translation)
        if result is None:
            return None
        translation, said = result
        groundings = {
            k: g
            for k, g in turn.groundings.items()
            if translation.propositions.get(k) == turn.translation.propositions.get(k)
        }
        fresh = self.nav.ground_translation(translation, k=self.k, threshold=self.threshold)
        groundings.update({k: g for k, g in fresh.items() if k not in groundings})
        answer = self._replan(turn.utterance, translation, groundings)
        return f"Changed: {said} ('undo' to go back).\n{answer}"

    def _chosen(self, utterance: str, option: dict[str, object]) -> str:
        """Plan the reading the user picked from the question."""
        from types import MappingProxyType

        from navchat.nl.translate import Translation

        props = dict(option["propositions"])  # type: ignore[call-overload]
        start = option.get("start")
        translation = Translation(
            utterance,
            str(option["lifted"]),
            MappingProxyType(props),
            confidence=float(option["confidence"]),  # type: ignore[arg-type]
            source="chosen",
            start=str(start) if start else None,
        )
        groundings = self.nav.ground_translation(translation, k=self.k, threshold=self.threshold)
        return self._ask_or_plan(utterance, translation, groundings)

    def _answer(self, text: str) -> str:
        """The operator's yes or no to a look-alike place; anything else asks again."""
        if self.pending is None:
            return ""
        answer = text.strip().lower().rstrip(".!")
        if answer in {"y", "yes", "ok", "sure", "use it"}:
            utterance, translation, groundings = self.pending
            self.pending = None
            try:
                return self._replan(utterance, translation, groundings)
            except NavChatError as err:
                return sorry(err)
        if answer in {"n", "no", "cancel", "stop"}:
            self.pending = None
            return "Not planned. Name the place another way."
        return "Please answer yes (use the look-alike) or no (name the place another way)."

    def _namesake_answer(self, text: str) -> str | None:
        """Plan the namesake picked ("1", "MA"); None (a new command) for another answer."""
        assert self.choosing is not None
        utterance, translation, groundings, letter = self.choosing
        self.choosing = None
        expression = pick_namesake(text, groundings[letter])
        if expression is None:
            return None
        try:
            chosen = self.nav.ground(expression, k=self.k, threshold=self.threshold)
            return self._ask_or_plan(utterance, translation, {**groundings, letter: chosen})
        except NavChatError as err:
            return sorry(err)

    def _replan(
        self, utterance: str, translation: Translation, groundings: dict[str, Grounding]
    ) -> str:
        from navchat.grounding.namesakes import check_namesakes
        from navchat.ltl.formula import parse

        # The places the plan flies to, as planning settles them ("Lincoln": Lincoln, RI
        # only), so that the turn shows, and 'pick' chooses among, what is flown.
        groundings = check_namesakes(parse(translation.lifted), groundings)
        plan = self.nav.plan_grounded(
            translation, groundings, start=self.start, planner=self.planner,
            clearance_m=self.clearance_m,
        )  # fmt: skip
        picture, warning = self._picture(plan)
        turn = Turn(utterance, translation, groundings, plan, picture)
        self.history.append(turn)
        return describe_turn(turn, self.nav.map) + warning

    def _picture(self, plan: Plan) -> tuple[Path | None, str]:
        """Draw the plan; a folder that cannot be written costs the picture, not the plan."""
        if self.picture_dir is None:
            return None, ""
        picture = self.picture_dir / f"plan-{len(self.history) + 1}.png"
        try:
            self.picture_dir.mkdir(parents=True, exist_ok=True)
            self.nav.render(plan, picture)
        except (OSError, NavChatError) as err:
            why = err.message if isinstance(err, NavChatError) else (err.strerror or str(err))
            return None, f"\n(No picture: cannot write to {self.picture_dir}: {why}.)"
        return picture, ""
