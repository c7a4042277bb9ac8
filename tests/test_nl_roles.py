"""The safety net of reading: roles from the words, and no reading that contradicts them."""

from __future__ import annotations

import math

import pytest

from navchat.errors import AmbiguousReadingError, exit_code_of
from navchat.ltl.formula import parse, to_str
from navchat.nl.beam import Candidate
from navchat.nl.features import mention_numbers
from navchat.nl.lifting import to_tokens
from navchat.nl.order import order_cues, order_disagreements
from navchat.nl.reading import add_return, choose, role_reading, sure_alone
from navchat.nl.roles import agrees, disagreements, limited, read_roles, return_at
from navchat.nl.training.datagen import generate
from navchat.nl.training.datasets import paper_tasks, people
from navchat.nl.words import say


def _roles(text: str, places: list[str]) -> tuple[str, ...]:
    spans, pos = [], 0
    for p in places:
        s = text.index(p, pos)
        spans.append((s, s + len(p)))
        pos = s + len(p)
    return read_roles(text, spans).roles


@pytest.mark.parametrize(
    ("text", "places", "roles"),
    [
        ("go to Middletown; avoid Newport and Portsmouth", ["Middletown", "Newport", "Portsmouth"],
         ("goal", "avoid", "avoid")),
        ("go to Lincoln avoiding Pawtucket and Central Falls",
         ["Lincoln", "Pawtucket", "Central Falls"], ("goal", "avoid", "avoid")),
        ("head to Foster, staying out of Scituate and Glocester",
         ["Foster", "Scituate", "Glocester"], ("goal", "avoid", "avoid")),
        ("avoid Seekonk and Rehoboth and go to Taunton", ["Seekonk", "Rehoboth", "Taunton"],
         ("avoid", "avoid", "goal")),
        ("stay inside Johnston and visit a park", ["Johnston", "a park"], ("within", "goal")),
        ("don't leave Smithfield and find a church", ["Smithfield", "a church"],
         ("within", "goal")),
        ("go to Lincoln, then Warren, and then back to Lincoln", ["Lincoln", "Warren", "Lincoln"],
         ("goal", "goal", "return")),
        ("go to Lincoln and never go to Lincoln", ["Lincoln", "Lincoln"], ("goal", "avoid")),
        ("I want to go to Woonsocket; at no point should you enter Cumberland",
         ["Woonsocket", "Cumberland"], ("goal", "avoid")),
        ("get to Newport without ever going into Middletown", ["Newport", "Middletown"],
         ("goal", "avoid")),
        ("Pawtucket is off limits, go to Central Falls", ["Pawtucket", "Central Falls"],
         ("avoid", "goal")),
        ("whenever you visit Lincoln, go to Cumberland afterwards", ["Lincoln", "Cumberland"],
         ("condition", "goal")),
        ("Go to Johnston, but not before you've gone to Smithfield", ["Johnston", "Smithfield"],
         ("goal", "goal")),
        ("go to Warwick via Cranston", ["Warwick", "Cranston"], ("goal", "through")),
        ("bring it to Lincoln; Cumberland and Pawtucket are a no-fly zone",
         ["Lincoln", "Cumberland", "Pawtucket"], ("goal", "avoid", "avoid")),
        ("go to Lincoln; Pawtucket and Central Falls are dangerous, stay away",
         ["Lincoln", "Pawtucket", "Central Falls"], ("goal", "avoid", "avoid")),
        ("Lincoln please, and no Pawtucket", ["Lincoln", "Pawtucket"], ("goal", "avoid")),
        ("Lincoln and Cumberland yes, Pawtucket no", ["Lincoln", "Cumberland", "Pawtucket"],
         ("unknown", "unknown", "avoid")),
        ("Pawtucket. Avoid it, and go to Lincoln", ["Pawtucket", "Lincoln"], ("avoid", "goal")),
        ("go round Pawtucket and land in Central Falls", ["Pawtucket", "Central Falls"],
         ("avoid", "goal")),
        ("enter the room that is not yellow", ["yellow"], ("avoid",)),
    ],
)  # fmt: skip
def test_roles_come_from_the_words_around_each_place(
    text: str, places: list[str], roles: tuple[str, ...]
) -> None:
    assert _roles(text, places) == roles


def test_a_return_to_the_start_is_found_without_a_place() -> None:
    assert return_at("go to Warren and come back", [(6, 12)]) == 17
    assert return_at("fly to Block Island and return home") is not None
    assert return_at("visit Narragansett, then back to where you started") is not None
    text = "go to Lincoln, then Warren, and then back to Lincoln"
    assert return_at(text, [(6, 13), (20, 26), (45, 52)]) is None
    assert return_at("go to Warren and come back to Lincoln", [(6, 12), (30, 37)]) is None


def test_every_gold_reading_of_the_peoples_sets_agrees_with_the_roles() -> None:
    # The rules must never reject the right reading (that would ask needlessly).
    # (Not the held-out check set: the rules are not tuned on it.)
    # The generator's rows stand in for many phrasings of order (its labels follow the README).
    rows = people("dev") + people("test") + paper_tasks()
    for ex in rows + generate("val_gen", 400, 0):
        numbers = mention_numbers(ex.utterance, ex.spans)
        found = read_roles(ex.utterance, ex.spans)
        roles: dict[str, list[str]] = {}
        for k, r in zip(numbers, found.roles, strict=True):
            roles.setdefault(f"p{k}", []).append(r)
        if "start_point" in ex.target or "not through" in ex.utterance:
            continue  # strict-order rows ("but not through X or Y, then X") are Lang2LTL's
        f = parse(ex.target)
        why = disagreements(f, roles, not limited(ex.utterance)) if ex in rows else []
        why += order_disagreements(f, order_cues(ex.utterance, ex.spans, found.roles, numbers))
        assert not why, (ex.utterance, ex.target, found.roles, why)


def test_the_misreadings_of_the_issue_disagree_with_the_roles() -> None:
    avoid2 = {"p1": ["goal"], "p2": ["avoid"], "p3": ["avoid"]}
    assert not agrees(parse("F(p1) & F(p2) & F(p3)"), avoid2)
    assert not agrees(parse("(!p2 U p1) & (!p3 U p2) & F(p3)"), avoid2)
    assert agrees(parse("F(p1) & G(!p2) & G(!p3)"), avoid2, unlimited=True)
    # an avoidance with no limit in time holds throughout
    assert not agrees(parse("(!p2 U p1) & (!p3 U p1)"), avoid2, unlimited=True)
    assert agrees(parse("(!p2 U p1) & (!p3 U p1)"), avoid2, unlimited=False)
    within = {"p1": ["within"], "p2": ["goal"]}
    assert agrees(parse("G(p1) & F(p2)"), within)
    assert not agrees(parse("F(p1) & F(p2)"), within)
    twice = {"p1": ["goal", "return"], "p2": ["goal"]}
    assert not agrees(parse("F(p1 & F(p2))"), twice)
    assert agrees(parse("F(p1 & F(p2 & F(p1)))"), twice)


def _cand(formula: str, p: float) -> Candidate:
    return Candidate(tuple(to_tokens(parse(formula))), math.log(p))


def test_a_reading_is_flown_only_when_it_fits_the_roles_and_is_clearly_best() -> None:
    text = "go to Middletown; avoid Newport and Portsmouth"
    roles = {"p1": ["goal"], "p2": ["avoid"], "p3": ["avoid"]}
    good = "F(p1) & G(!p2) & G(!p3)"
    reading, _ = choose([_cand(good, 0.9), _cand("F(p1) & F(p2) & F(p3)", 0.1)], roles, text)
    assert reading is not None and to_str(reading.formula) == good
    assert reading.confidence == pytest.approx(0.9)
    # the model prefers visiting all three: ask, offering the reading the roles give first
    reading, options = choose(
        [_cand("F(p1) & F(p2) & F(p3)", 0.95), _cand("G(!p1) & G(!p2) & G(!p3)", 0.05)], roles, text
    )
    assert reading is None
    assert to_str(options[0].formula) == good and options[0].source == "roles"
    # two fitting readings about equally likely: ask
    close = [_cand("F(p1) & G(!p2) & G(!p3)", 0.5), _cand("F(p1 & F(p1)) & G(!p2) & G(!p3)", 0.4)]
    assert choose(close, roles, text)[0] is None
    # a reading the words rule out is no rival: the best reading that fits is flown...
    rival = [_cand("F(p1) & F(p2) & F(p3)", 0.6), _cand(good, 0.4)]
    reading, _ = choose(rival, roles, text)
    assert reading is not None and to_str(reading.formula) == good
    # ...unless the model finds the ruled-out one far more probable (FLOOR): then ask
    assert choose([_cand("F(p1) & F(p2) & F(p3)", 0.99), _cand(good, 0.01)], roles, text)[0] is None


def test_a_sure_greedy_reading_skips_the_n_best_and_flies_what_choose_would() -> None:
    text = "go to Middletown; avoid Newport and Portsmouth"
    roles = {"p1": ["goal"], "p2": ["avoid"], "p3": ["avoid"]}
    good = _cand("F(p1) & G(!p2) & G(!p3)", 0.8)
    sure = sure_alone(good, roles, text)
    assert sure is not None and sure.confidence == pytest.approx(0.8)
    assert sure_alone(_cand("F(p1) & G(!p2) & G(!p3)", 0.6), roles, text) is None  # beam decides
    assert sure_alone(_cand("F(p1) & F(p2) & F(p3)", 0.99), roles, text) is None  # misread


def test_a_contradiction_is_read_as_said() -> None:
    text = "go to Lincoln and never go to Lincoln"
    reading, _ = choose(
        [_cand("G(!p1)", 0.99), _cand("F(p1)", 0.01)], {"p1": ["goal", "avoid"]}, text
    )
    assert reading is not None and to_str(reading.formula) == "F(p1) & G(!p1)"
    assert role_reading({"p1": ["goal"], "p2": ["avoid"]}, "go to X and then avoid Y") is None


def test_the_start_point_is_visited_last() -> None:
    assert to_str(add_return(parse("F(p1)"), "p9")) == "F(p1 & F(p9))"
    assert (
        to_str(add_return(parse("F(p1 & F(p2)) & G(!p3)"), "p9"))
        == "F(p1 & F(p2 & F(p9))) & G(!p3)"
    )
    both = add_return(parse("F(p1) & F(p2)"), "p9")
    assert to_str(both) == "F(p1 & F(p9)) & F(p2 & F(p9))"


def test_readings_in_words() -> None:
    names = {"a": "Lincoln", "b": "Pawtucket", "c": "Cranston"}
    assert say(parse("!b U a"), names) == "avoid Pawtucket until you reach Lincoln"
    assert say(parse("F(a) & G(c)"), names) == "go to Lincoln; stay inside Cranston"
    assert say(parse("F(a) & F(c)"), names) == "go to Lincoln and Cranston (any order)"


def test_ambiguous_reading_is_bad_input_with_its_candidates() -> None:
    err = AmbiguousReadingError("unclear", ({"lifted": "F(a)", "words": "go to X"},))
    assert err.exit_code == 2 and exit_code_of("ambiguous_reading") == 2
    assert err.to_dict()["candidates"] == [{"lifted": "F(a)", "words": "go to X"}]


def test_planner_equivalence_and_flips() -> None:
    from navchat.nl.equivalence import flips, planner_equivalent

    # a planner stopping at the goal cannot tell these apart
    assert planner_equivalent(parse("!b U a"), parse("F(a) & G(!b)"))
    assert planner_equivalent(parse("(!b U a) & (!c U a)"), parse("F(a) & G(!b) & G(!c)"))
    # but after a waypoint the difference shows, and a missing avoidance is no reading
    assert not planner_equivalent(parse("(!c U b) & F(b & F(a))"), parse("F(b & F(a)) & G(!c)"))
    assert not planner_equivalent(parse("F(a)"), parse("F(a) & G(!b)"))
    assert flips(parse("F(a) & G(!b) & G(!c)"), parse("F(a) & F(b) & F(c)")) == ["b", "c"]
    assert flips(parse("F(a)"), parse("G(!a)")) == ["a"]
    assert flips(parse("!b U a"), parse("F(a) & G(!b)")) == []


@pytest.mark.parametrize(
    "text",
    ["go to Lincoln then come back and then go to Cumberland",
     "go to Lincoln, return home, then fly to Warren"],
)  # fmt: skip
def test_a_return_said_before_another_place_is_asked_about(text: str) -> None:
    # a return is flown at the end; a place the words name after it would be visited first
    from navchat.nl.translate import Translator, default_model_path

    if not (default_model_path() / "model.safetensors").is_file():
        pytest.skip("no shipped model")
    with pytest.raises(AmbiguousReadingError, match="comes back before it goes to") as info:
        Translator.load().translate(text)
    assert all(c.get("fits_words") is False for c in info.value.candidates)
    # said at the end, or after the places, it is flown as before
    assert Translator.load().translate("visit Cumberland and then come back").start is not None


@pytest.mark.parametrize(
    "text",
    ["go to Woonsocket, no wait, go to North Smithfield", "go to Warren, I mean Bristol",
     "go to Lincoln, scratch that, go to Cumberland"],
)  # fmt: skip
def test_a_command_that_corrects_itself_is_asked_about(text: str) -> None:
    # it was flown to both places, the one taken back first
    from navchat.nl.translate import Translator, default_model_path

    if not (default_model_path() / "model.safetensors").is_file():
        pytest.skip("no shipped model")
    with pytest.raises(AmbiguousReadingError, match="it corrects itself") as info:
        Translator.load().translate(text)
    assert all(c.get("fits_words") is False for c in info.value.candidates)
