"""The CLI faces that need no language model: render, export, and their bad input."""

import json
from pathlib import Path

import pytest

from navchat.api import Navigator
from navchat.cli import main


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    nav = Navigator.open("liechtenstein")
    plan = nav.plan_ltl("F(b & F(a))", {"a": "Vaduz", "b": "Schaan"}, start=(47.06, 9.52))
    path = tmp_path_factory.mktemp("plans") / "plan.json"
    path.write_text(json.dumps({**plan.to_dict(), "map": "liechtenstein"}), encoding="utf-8")
    return path


def test_export_every_format(
    plan_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for fmt, name in [
        ("geojson", "p.geojson"),
        ("gpx", "p.gpx"),
        ("kml", "p.kml"),
        ("qgc", "p.plan"),
        ("waypoints", "p.waypoints"),
    ]:
        assert main(["export", str(plan_file), "--format", fmt, "-o", str(tmp_path / name)]) == 0
    qgc = json.loads((tmp_path / "p.plan").read_text())
    n_waypoints = len(json.loads(plan_file.read_text())["waypoints"])
    assert len(qgc["mission"]["items"]) == 1 + n_waypoints
    assert "wrote" in capsys.readouterr().out


def test_render_uses_the_map_named_in_the_record(plan_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "plan.png"
    assert main(["render", str(plan_file), "-o", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["export", "{missing}", "--format", "gpx", "-o", "{out}"], "no such file"),
        (["export", "{garbage}", "--format", "gpx", "-o", "{out}"], "not a JSON plan record"),
        (["export", "{plan}", "--format", "shp", "-o", "{out}"], "unknown export format"),
        (["render", "{plan}", "-o", "{svg}"], ".png or .html"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    args: list[str],
    needle: str,
    plan_file: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    garbage = tmp_path / "garbage.json"
    garbage.write_text("this is not json", encoding="utf-8")
    paths = {
        "missing": tmp_path / "nope.json",
        "garbage": garbage,
        "plan": plan_file,
        "out": tmp_path / "out.txt",
        "svg": tmp_path / "x.svg",
    }
    argv = [a.format(**{k: str(v) for k, v in paths.items()}) for a in args]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and len(err.splitlines()) == 1 and "Traceback" not in err


def test_batch_output_exports_one_file_per_record_and_lists_errors(
    plan_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plan = json.loads(plan_file.read_text())
    failed = {"status": "error", "line": 7, "error": {"code": "unknown_place", "message": "no X"}}
    lines = [{**plan, "line": n} for n in range(1, 7)] + [failed]
    lines += [{**plan, "line": n} for n in range(8, 11)]
    batch = tmp_path / "plans.jsonl"
    batch.write_text("".join(json.dumps(r) + "\n" for r in lines), encoding="utf-8")
    out = tmp_path / "missions"
    assert main(["export", str(batch), "--format", "qgc", "--end", "rtl", "-o", str(out)]) == 1
    names = sorted(p.name for p in out.iterdir())
    assert names == [f"plans-{n:03d}.plan" for n in range(1, 11) if n != 7]
    assert json.loads((out / "plans-010.plan").read_text())["mission"]["items"][-1]["command"] == 20
    captured = capsys.readouterr()
    assert "record 7 (line 7): not exported: no X" in captured.err
    assert "wrote 9 of 10 records" in captured.out
    # All ten fine: ten files, exit 0; a batch never goes to one file.
    batch.write_text("".join(json.dumps({**plan, "line": n}) + "\n" for n in range(10)))
    assert main(["export", str(batch), "--format", "waypoints", "-o", str(tmp_path / "w")]) == 0
    assert len(list((tmp_path / "w").glob("plans-*.waypoints"))) == 10
    assert main(["export", str(batch), "--format", "gpx", "-o", str(plan_file)]) == 2
    assert "give a directory" in capsys.readouterr().err


def test_old_record_without_areas_warns_that_it_has_no_fence(
    plan_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    old = {**json.loads(plan_file.read_text()), "lifted": "F(a) & G(!b)"}
    old.pop("areas", None)
    path = tmp_path / "old.json"
    path.write_text(json.dumps(old), encoding="utf-8")
    assert main(["export", str(path), "--format", "qgc", "-o", str(tmp_path / "m.plan")]) == 0
    assert "no geofence" in capsys.readouterr().err
    assert json.loads((tmp_path / "m.plan").read_text())["geoFence"]["polygons"] == []


def test_python_dash_m_runs_the_same_cli(plan_file: Path, tmp_path: Path) -> None:
    # A source checkout without the console script: `python -m navchat.cli` is nav-chat.
    import os
    import subprocess
    import sys

    root = Path(__file__).resolve().parents[1]
    env = {**os.environ, "PYTHONPATH": str(root)}
    out = tmp_path / "p.gpx"
    args = ["export", str(plan_file), "--format", "gpx", "-o", str(out)]
    done = subprocess.run([sys.executable, "-m", "navchat.cli", *args], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "<rtept" in out.read_text(encoding="utf-8")
    bad = subprocess.run([sys.executable, "-m", "navchat.cli", "plan-ltl", "F(a)", "-b", "a=Vaduz",
                          "--map", "liechtenstein", "--clearance-m", "-1"], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=120)  # fmt: skip
    assert bad.returncode == 2 and bad.stderr.startswith("nav-chat: error:")
