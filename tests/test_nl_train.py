"""`nav-chat train --smoke` and `nav-chat eval nl` end to end on a tiny model."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from safetensors import safe_open

from navchat.cli import main
from navchat.errors import BadInputError
from navchat.ltl.formula import parse
from navchat.nl.translate import Translator


def test_smoke_training_writes_a_loadable_model_and_eval_reports(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "nl"
    assert main(["train", "--smoke", "--out", str(out)]) == 0
    cfg = json.loads((out / "config.json").read_text("utf-8"))
    assert cfg["format"] == "navchat-nl/1" and cfg["training"]["generated"] == 300
    with safe_open(str(out / "model.safetensors"), "pt") as f:
        assert any(k.startswith("dec.") for k in f.keys())  # noqa: SIM118
    tr = Translator.load(out)
    try:  # a tiny model may miss the place, but never answers with a malformed formula
        parse(tr.translate("go to Boston").lifted)
    except BadInputError as err:
        assert err.code == "bad_input"
    capsys.readouterr()
    assert main(["eval", "nl", "--model", str(out), "--size", "2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    names = {(r["dataset"], r["split"]) for r in report["rows"]}
    assert ("paper", "readme") in names and ("generated", "val_family") in names
    assert all(0.0 <= r["accuracy"] <= 1.0 and r["mean_ms"] > 0 for r in report["rows"])
