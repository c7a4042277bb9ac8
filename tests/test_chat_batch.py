"""The chat dialogue, batch runs and `nav-chat plan`, end to end on a real map (Liechtenstein)."""

import json
from pathlib import Path

import pytest

from navchat.api import Navigator
from navchat.cli import main
from navchat.errors import BadInputError
from navchat.faces.chat import ChatSession

START = "47.06,9.52"  # Balzers, in the south


@pytest.fixture(scope="module")
def nav() -> Navigator:
    return Navigator.open("liechtenstein")


def test_chat_reads_grounds_plans_and_explains(nav: Navigator, tmp_path: Path) -> None:
    chat = ChatSession(nav, start=(47.06, 9.52), picture_dir=tmp_path)
    answer = chat.handle("fly to Vaduz but never enter Triesen")
    assert "F(a) & G(!b)" in answer
    assert "a = 'Vaduz' → Vaduz (city" in answer and "b = 'Triesen' → Triesen (city" in answer
    assert "checked against the formula" in answer
    # The milestone says where the robot is: the town first, its landmark in brackets.
    assert "Milestones: Vaduz (" in answer
    assert (tmp_path / "plan-1.png").read_bytes()[:4] == b"\x89PNG"
    why = chat.handle("why")
    assert "Proof" in why and "F(a) & G(!b)" in why


def test_chat_pick_undo_export_and_mistakes(nav: Navigator, tmp_path: Path) -> None:
    chat = ChatSession(nav, start=(47.06, 9.52))
    assert "no plan yet" in chat.handle("why")
    first = chat.handle("go to the castle")
    assert "any of" in first and "pick a N" in first
    picked = chat.handle("pick a 2")
    assert "any of" not in picked
    assert chat.handle("pick a 99").startswith("Sorry: a has candidates 1 to")
    assert chat.handle("pick q 1").startswith("Sorry: there is no proposition 'q'")
    assert "Back to the plan before" in chat.handle("undo")
    gpx = tmp_path / "route.gpx"
    assert chat.handle(f"export gpx {gpx}") == f"Wrote {gpx}."
    assert "<rtept" in gpx.read_text()
    assert chat.handle("go there").startswith("Sorry: no place is named")
    assert chat.handle("planner warp").startswith("Sorry: unknown planner")
    assert chat.handle("help").startswith("Tell the robot")
    assert chat.handle("quit") == "Bye." and chat.done


def test_chat_corrects_how_an_avoidance_was_read(nav: Navigator) -> None:
    chat = ChatSession(nav, start=(47.06, 9.52))
    first = chat.handle("go to Vaduz but avoid Triesen on the way")
    assert "!b U a" in first and "say 'always b'" in first
    always = chat.handle("always b")
    assert "I read this as F(a) & G(!b)" in always and "say 'always b'" not in always
    assert "!b U a" in chat.handle("enroute b")
    assert chat.handle("always q").startswith("Sorry: say a letter of the last command (a, b)")
    assert "I read this as F(a)," in chat.handle("read F(a)")
    assert chat.handle("read F(a) & G(!z)").startswith("Sorry: z not in the last command")
    assert chat.handle("read F(a").startswith("Sorry:")


def test_chat_tells_its_own_words_from_commands(nav: Navigator) -> None:
    chat = ChatSession(nav, start=(47.06, 9.52))
    # Lines that begin with a session word but are commands to the robot.
    assert "I read this as F(a) & G(!b)" in chat.handle("always avoid Triesen and go to Vaduz")
    assert "I read this as" in chat.handle("start by going to Schaan")
    assert chat.start == (47.06, 9.52)
    assert chat.handle("start Vaduz").startswith("Start set to Vaduz (47.1")  # and where
    assert "nothing to fly, the start already satisfies" in chat.handle("never enter Triesen")


def test_batch_keeps_going_past_bad_lines(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = tmp_path / "commands.txt"
    src.write_text(
        "\n".join(
            [
                "go to Vaduz and always avoid Triesen",
                '{"utterance": "go to Schaan", "start": [47.06, 9.52]}',
                '{"utterance": 42}',
                "go there",
                "go to Atlantis",
                "# a comment",
                "",
                "avoid Triesen until you reach Vaduz",
            ]
        ),
        encoding="utf-8",
    )
    out = tmp_path / "plans.jsonl"
    code = main(["batch", str(src), "-o", str(out), "--map", "liechtenstein"])
    records = [json.loads(line) for line in out.read_text().splitlines()]
    assert code == 1  # some lines failed
    assert [r["line"] for r in records] == [1, 2, 3, 4, 5, 8]
    assert [r["status"] for r in records] == ["ok", "ok", "error", "error", "error", "ok"]
    assert records[0]["lifted"] == "F(a) & G(!b)" and records[0]["map"] == "liechtenstein"
    assert records[4]["error"]["code"] == "unknown_place"
    assert records[4]["lifted"] == "F(a)"  # what was understood before the failure is kept
    err = capsys.readouterr().err
    assert "3 planned, 3 failed" in err and "Traceback" not in err


def test_plan_cli_json_and_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    picture = tmp_path / "plan.png"
    args = ["plan", "go to Schaan", "--map", "liechtenstein", "--start", START, "--json"]
    assert main([*args, "--picture", str(picture)]) == 0
    record = json.loads(capsys.readouterr().out)
    assert (
        record["status"] == "ok" and record["propositions"]["a"]["features"][0]["name"] == "Schaan"
    )
    assert set(record["timing_s"]) == {"translate", "ground", "plan", "total"}
    assert picture.exists()
    assert main(["plan", "go to Atlantis", "--map", "liechtenstein", "--json"]) == 2
    captured = capsys.readouterr()
    assert json.loads(captured.out)["error"]["code"] == "unknown_place"
    assert len(captured.err.strip().splitlines()) == 1
    assert main(["plan", "", "--map", "liechtenstein"]) == 2


def test_milestone_names_town_then_landmark(nav: Navigator) -> None:
    from navchat.faces.milestones import place_name

    assert place_name(nav.map, 47.1415, 9.5215, "Rathaus") == "Vaduz (Rathaus)"
    assert place_name(nav.map, 47.1415, 9.5215, "Vaduz") == "Vaduz"  # no "Vaduz (Vaduz)"
    # West of the Rhine, in Switzerland: outside every town of the map.
    assert place_name(nav.map, 47.14, 9.40, "Buchs").startswith("near ")


def test_milestone_names_the_feature_of_an_ambiguous_place(nav: Navigator) -> None:
    from navchat.faces.milestones import holding_feature

    cities = nav.map.level("city")
    feats = [cities.feature(cities.names.index(n)).to_dict() for n in ("Schaan", "Vaduz")]
    prop = {"expression": "the town", "features": feats}
    assert holding_feature(nav.map, prop, 47.1415, 9.5215, 50) == "Vaduz"
    assert holding_feature(nav.map, prop, 47.06, 9.52, 50) is None  # Balzers: neither


def test_chat_sets_the_clearance_and_says_what_was_kept(nav: Navigator) -> None:
    with pytest.raises(BadInputError, match="finite number of metres, zero or more"):
        ChatSession(nav, clearance_m=-5.0)  # refused at once, not by every command after
    chat = ChatSession(nav, start=(47.06, 9.52))
    assert chat.handle("clearance") == "The clearance is 25 m ('clearance METRES' to change it)."
    assert chat.handle("clearance 300 m").startswith("Clearance set to 300 m")
    answer = chat.handle("fly to Vaduz but never enter Triesen")
    plan = chat.history[-1].plan
    assert plan.clearance_m == 300.0 and plan.min_clearance_m is not None
    assert plan.min_clearance_m >= 0.98 * 300.0
    assert f"at least 300 m from every avoided place; the closest approach is " \
           f"{plan.min_clearance_m:.0f} m." in answer  # fmt: skip
    for bad in ("clearance abc", "clearance -1", "clearance nan", "clearance inf"):
        assert chat.handle(bad).startswith("Sorry:"), bad
    assert chat.clearance_m == 300.0  # a refused value changes nothing
    assert chat.handle("clearance 0").startswith("No clearance")
    assert "No clearance asked" in chat.handle("fly to Vaduz but never enter Triesen")
    chat.handle("clearance 5000")
    # The planner's advice names the command line's flag; the chat says its own word.
    refused = chat.handle("fly to Vaduz but never enter Triesen")
    assert "say 'clearance" in refused and "--clearance-m" not in refused


def test_chat_refuses_a_bad_clearance_before_loading_the_map(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["chat", "--map", "liechtenstein", "--clearance-m", "-5"]) == 2
    captured = capsys.readouterr()
    assert "finite number of metres, zero or more" in captured.err and "Ready" not in captured.out


def test_batch_says_what_is_wrong_with_a_json_line_in_words(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from navchat.faces.batch import parse_batch_lines

    lines = ['{"utterance": ', '{"start": "47.1,9.5"}', '{"command": "go to Vaduz"}',
             '{"utterance": "go to Vaduz", "start": ["north", "east"]}']  # fmt: skip
    errors = [item.error or "" for item in parse_batch_lines(lines)]
    assert errors[0] == "line 1 is not a usable JSON record: Expecting value at column 15"
    assert 'needs an "utterance"' in errors[1] and 'needs an "utterance"' in errors[2]
    assert "'start' must be" in errors[3]
    assert not [e for e in errors if "Error" in e or "line 1 column" in e]  # no Python names
    src = tmp_path / "c.txt"
    src.write_text("\n".join(lines), encoding="utf-8")
    assert main(["batch", str(src), "--map", "liechtenstein"]) == 1
    err = capsys.readouterr().err
    assert "line 1 is not a usable JSON record" in err and "line 1: line 1" not in err


def test_a_start_is_checked_when_it_is_given_and_named_in_errors(
    nav: Navigator, capsys: pytest.CaptureFixture[str]
) -> None:
    chat = ChatSession(nav, start=(47.06, 9.52))
    assert chat.handle("start Atlantis").startswith("Sorry: no place called 'Atlantis'")
    assert chat.handle("start 95,20").startswith("Sorry: start 95.0,20.0 is not a latitude")
    assert chat.start == (47.06, 9.52)  # refused starts change nothing
    assert "I read this as" in chat.handle("fly to Vaduz")
    assert chat.handle("start Schaan").startswith("Start set to Schaan (47.")
    assert chat.start == "Schaan"
    args = ["plan-ltl", "F(a)", "-b", "a=Vaduz", "--map", "liechtenstein", "--start", "Atlantis"]
    assert main(args) == 2
    assert "the start 'Atlantis': no place called 'Atlantis'" in capsys.readouterr().err


def test_a_batch_line_may_set_its_clearance_and_a_misspelt_key_is_refused(
    tmp_path: Path,
) -> None:
    vaduz = "fly to Vaduz but never enter Triesen"
    src = tmp_path / "c.txt"
    src.write_text("\n".join([
        json.dumps({"utterance": vaduz, "start": START, "clearance_m": 300}),
        json.dumps({"utterance": vaduz, "start": START, "clearance": 300}),
        json.dumps({"utterance": vaduz, "start": START, "clearance_m": -1}),
        json.dumps({"utterance": vaduz, "start": START}),
    ]), encoding="utf-8")  # fmt: skip
    out = tmp_path / "plans.jsonl"
    assert main(["batch", str(src), "-o", str(out), "--map", "liechtenstein"]) == 1
    records = [json.loads(line) for line in out.read_text().splitlines()]
    assert [r["status"] for r in records] == ["ok", "error", "error", "ok"]
    assert records[0]["clearance_m"] == 300.0 and records[0]["min_clearance_m"] >= 294.0
    assert "no line takes 'clearance'" in records[1]["error"]["message"]
    assert "finite number of metres, zero or more" in records[2]["error"]["message"]
    assert records[3]["clearance_m"] == 25.0  # the run's own


def test_batch_reads_commands_piped_in(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    # an operator's script: `... | nav-chat batch -`
    import io
    import sys

    piped = io.TextIOWrapper(io.BytesIO(b"go to Vaduz\nfly to Nowhereville\ngo to Schaan\n"))
    monkeypatch.setattr(sys, "stdin", piped)
    assert main(["batch", "-", "--map", "liechtenstein"]) == 1  # one line failed
    records = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert [r["line"] for r in records] == [1, 2, 3]
    assert [r["status"] for r in records] == ["ok", "error", "ok"]


def test_chat_says_what_makes_a_command_unclear(nav: Navigator) -> None:
    # the question alone offered a reading 'your words say otherwise', without saying why
    answer = ChatSession(nav).handle("go to Vaduz, I mean Schaan")
    assert answer.startswith("It corrects itself ('I mean'); say the command as meant. Did you")
