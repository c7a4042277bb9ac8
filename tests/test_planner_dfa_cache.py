"""Automata are cached on disk by formula: MONA runs once per formula per machine."""

from __future__ import annotations

from pathlib import Path

import pytest

from navchat.ltl import dfa as dfa_mod
from navchat.ltl.formula import parse


def test_a_formula_runs_mona_once_and_a_bad_cache_file_is_rebuilt(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("NAVCHAT_CACHE_DIR", str(tmp_path))
    runs: list[str] = []
    real = dfa_mod._run_mona

    def counting(program: str) -> str:
        runs.append(program)
        return real(program)

    monkeypatch.setattr(dfa_mod, "_run_mona", counting)
    f = parse("(!c U b) & F(b & F(a)) & G(!d)")
    dfa_mod._cached.cache_clear()
    first = dfa_mod.to_dfa(f)
    dfa_mod._cached.cache_clear()  # a new process: only the disk cache remains
    second = dfa_mod.to_dfa(f)
    assert len(runs) == 1
    assert (second.table == first.table).all() and second.accepting == first.accepting
    assert second.props == first.props and second.initial == first.initial
    files = list((tmp_path / "dfa").glob("*.json"))
    assert len(files) == 1 and '"table"' in files[0].read_text(encoding="utf-8")
    files[0].write_text("{not json", encoding="utf-8")
    dfa_mod._cached.cache_clear()
    third = dfa_mod.to_dfa(f)
    assert len(runs) == 2 and (third.table == first.table).all()
    dfa_mod._cached.cache_clear()
