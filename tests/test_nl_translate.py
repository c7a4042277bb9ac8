"""The shipped translation model: the paper's templates, people's phrasings, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from navchat.cli import main
from navchat.errors import BadInputError
from navchat.ltl.formula import Formula, parse, substitute
from navchat.nl.training.datasets import paper_tasks
from navchat.nl.training.evaluate import same_meaning
from navchat.nl.translate import Translation, Translator, default_model_path

pytestmark = pytest.mark.skipif(
    not (default_model_path() / "model.safetensors").is_file(), reason="no shipped model"
)


@pytest.fixture(scope="module")
def tr() -> Translator:
    return Translator.load()


def _grounded(t: Translation) -> Formula:
    names = {k: "_".join(v.lower().replace("'", "").split()) for k, v in t.propositions.items()}
    return substitute(parse(t.lifted), names)


def test_all_112_paper_tasks_read_from_their_readme_readings(tr: Translator) -> None:
    import json as _json
    from importlib import resources

    data = _json.loads(
        resources.files("navchat.nl").joinpath("data/paper_tasks.json").read_text("utf-8")
    )
    bad = []
    for ex, task in zip(paper_tasks(), data["tasks"], strict=True):
        t = tr.translate(ex.utterance)
        # The same letters as the paper, bound to the same place names.
        if t.lifted != _canon(task["formula"]) or dict(t.propositions) != task["mapping"]:
            bad.append((ex.utterance, t.lifted, dict(t.propositions)))
    assert not bad, bad[:5]


def _canon(text: str) -> str:
    from navchat.ltl.formula import to_str

    return to_str(parse(text))


@pytest.mark.parametrize(
    ("utterance", "formula", "places"),
    [
        ("go to Boston and go through the state forest on the way", "F(b & F(a))",
         {"a": "Boston", "b": "the state forest"}),
        ("Please head over to North Smithfield, but stay clear of Cumberland!", "F(a) & G(!b)",
         {"a": "North Smithfield", "b": "Cumberland"}),
        ("I need you to make your way to the old cemetery without passing through Hope Street",
         "F(a) & G(!b)", {"a": "the old cemetery", "b": "Hope Street"}),
        ("swing by St. Mary's Church, then head to woonsocket. at no point enter lincoln",
         "F(b & F(a)) & G(!c)", {"a": "woonsocket", "b": "St. Mary's Church", "c": "lincoln"}),
        ("first visit pawtucket, then warwick, and finally bristol",
         "F(c & F(b & F(a)))", {"a": "bristol", "b": "warwick", "c": "pawtucket"}),
        ("never go near the Route 6/10 interchange", "G(!a)",
         {"a": "the Route 6/10 interchange"}),
        ("don't go near Fall River on the way to Freetown-Fall River State Forest", "!b U a",
         {"a": "Freetown-Fall River State Forest", "b": "Fall River"}),
    ],
)  # fmt: skip
def test_people_phrasings(tr: Translator, utterance: str, formula: str, places: dict) -> None:
    t = tr.translate(utterance)
    expected = Translation(utterance, formula, places)
    assert same_meaning(_grounded(t), _grounded(expected)), (t.lifted, dict(t.propositions))


def test_commands_written_by_people_are_read_right(tr: Translator) -> None:
    # The team's own dev set (navchat/nl/data/people_dev.tsv), never generated.
    from navchat.nl.training.datasets import people
    from navchat.nl.training.evaluate import evaluate

    (row,) = evaluate(tr, {("people", "dev"): people("dev")})
    assert row.accuracy >= 0.95, row.errors


@pytest.mark.parametrize(
    ("utterance", "places"),
    [
        ("go to Elmgrove-Lloyd Brook and never enter Whipple's Brook",
         {"Elmgrove-Lloyd Brook", "Whipple's Brook"}),
        ("Bring the truck to Johnston asap", {"Johnston"}),
        ("fly the drone to the school in Lincoln", {"the school in Lincoln"}),
    ],
)  # fmt: skip
def test_one_name_is_one_place(tr: Translator, utterance: str, places: set[str]) -> None:
    assert set(tr.translate(utterance).propositions.values()) == places


def test_translation_record_and_immutability(tr: Translator) -> None:
    t = tr.translate("go to Providence and always avoid Pawtucket")
    assert t.to_dict() == {
        "status": "ok",
        "utterance": "go to Providence and always avoid Pawtucket",
        "lifted": "F(a) & G(!b)",
        "propositions": {"a": "Providence", "b": "Pawtucket"},
        "words": "go to Providence; never enter Pawtucket",
        "confidence": t.to_dict()["confidence"],
        "reading_source": "model",
        "roles": {"a": ["goal"], "b": ["avoid"]},
    }
    assert 0.5 < t.confidence <= 1.0
    with pytest.raises(TypeError):
        t.propositions["a"] = "Boston"  # type: ignore[index]


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("", "empty"),
        ("   \t ", "empty"),
        ("?!... ,;", "no words"),
        ("go to Boston " * 800, "characters long"),
        ("go there", "no place"),
        ("please go over there", "no place"),
        ("geh nach Boston und vermeide Cumberland bitte", "English"),
        ("aller à Boston s'il vous plaît", "English"),
        ("去波士顿然后避开坎伯兰", "English"),
        ("go to Bos\x00ton", "control character"),
        ("go to Boston\x1b[31m", "control character"),
        # a time is not a place: it was flown to a landmark called "Coastal Sunset"
        ("reach Tiverton before sunset", "'before sunset' is a time, not a place"),
        ("go to Warren by noon", "'by noon' is a time"),
    ],
)
def test_bad_input_has_a_clear_error(tr: Translator, text: str, words: str) -> None:
    with pytest.raises(BadInputError) as info:
        tr.translate(text)
    assert info.value.code == "bad_input"
    assert words in info.value.message


def test_cli_translate_json_and_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["translate", "go to Providence", "--json"]) == 0
    rec = json.loads(capsys.readouterr().out)
    assert rec["lifted"] == "F(a)" and rec["propositions"] == {"a": "Providence"}
    f = tmp_path / "in.txt"
    f.write_text("go to Warwick through Cranston\ngo there\n\x07\nvisit Lincoln\n", "utf-8")
    assert main(["translate", "--file", str(f)]) == 0
    recs = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert [r["status"] for r in recs] == ["ok", "error", "error", "ok"]
    assert recs[0]["lifted"] == "F(b & F(a))"
    assert recs[1]["error"]["code"] == "bad_input"
    assert main(["translate", "go there"]) == 2
    assert "no place" in capsys.readouterr().err


def test_bad_model_folder_is_bad_input(tmp_path: Path) -> None:
    with pytest.raises(BadInputError):
        Translator.load(tmp_path)
    (tmp_path / "config.json").write_text("{}", "utf-8")
    (tmp_path / "model.safetensors").write_bytes(b"not weights")
    with pytest.raises(BadInputError):
        Translator.load(tmp_path)


def test_a_place_named_like_a_time_is_still_a_place(tr: Translator) -> None:
    assert "Sunset Beach" in tr.translate("go to Sunset Beach").propositions.values()
