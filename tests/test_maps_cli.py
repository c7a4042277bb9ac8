"""``nav-chat map build|info|render`` through ``navchat.cli.main``: output and error contract."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from navchat.cli import main
from navchat.maps import FORMAT_VERSION
from navchat.maps.bundle import MANIFEST
from navchat.maps.store import builtin_path


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def _assert_bad_input(code: int, err: str, *words: str) -> None:
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("nav-chat: error:")
    assert "Traceback" not in err
    for w in words:
        assert w in lines[0], (w, lines[0])


def test_build_then_info_json(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out_dir = tmp_path / "mon"
    code, out, _ = _run(capsys, "map", "build", "monaco", "-o", str(out_dir))
    assert code == 0 and str(out_dir) in out
    assert (out_dir / MANIFEST).is_file()
    code, out, _ = _run(capsys, "map", "info", "--map", str(out_dir), "--json")
    assert code == 0
    info = json.loads(out)
    assert list(info)[:7] == [
        "levels",
        "bbox",
        "center",
        "radius_km",
        "format_version",
        "source",
        "warnings",
    ]
    assert set(info["levels"]) == {"landmark", "neighbourhood", "city"}
    assert info["levels"]["city"] == {"count": 5, "edges": 7, "closed": 0, "approximated": 5}
    assert set(info["levels"]["landmark"]) == {"count", "edges"}
    assert info["format_version"] == FORMAT_VERSION and info["radius_km"] is None
    src = builtin_path("monaco")
    assert src is not None and info["source"]["path"] == str(src.resolve())
    assert len(info["source"]["sha256"]) == 64
    minlon, minlat, maxlon, maxlat = info["bbox"]
    assert minlon < 7.42 < maxlon and minlat < 43.73 < maxlat
    # The human form is a table.
    code, out, _ = _run(capsys, "map", "info", "--map", str(out_dir))
    assert code == 0 and "neighbourhood" in out and "approximated" in out and "sha256" in out


def test_build_with_center_and_radius(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, _, _ = _run(
        capsys,
        "map",
        "build",
        "porto",
        "-o",
        str(tmp_path / "p"),
        "--center",
        "41.1456,-8.6109",
        "--radius-km",
        "1.5",
    )
    assert code == 0
    code, out, _ = _run(capsys, "map", "info", "--map", str(tmp_path / "p"), "--json")
    info = json.loads(out)
    assert info["radius_km"] == 1.5 and info["center"] == [41.1456, -8.6109]
    assert 0 < info["levels"]["landmark"]["count"] < 5310


def test_render_writes_a_png(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    png = tmp_path / "hb.png"
    code, _, _ = _run(capsys, "map", "render", "--map", "harrisburg", "-o", str(png))
    assert code == 0
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 50_000


def test_missing_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, _, err = _run(capsys, "map", "build", str(tmp_path / "nope.osm.pbf"))
    _assert_bad_input(code, err, "not found", "nope.osm.pbf")


def test_empty_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    p = tmp_path / "empty.osm.pbf"
    p.write_bytes(b"")
    code, _, err = _run(capsys, "map", "build", str(p))
    _assert_bad_input(code, err, "empty")


def test_truncated_pbf(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    src = builtin_path("porto")
    assert src is not None
    p = tmp_path / "cut.osm.pbf"
    p.write_bytes(src.read_bytes()[:200_000])
    code, _, err = _run(capsys, "map", "build", str(p))
    _assert_bad_input(code, err, "cut.osm.pbf", "cannot read")


def test_text_file_renamed_pbf(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    p = tmp_path / "notes.osm.pbf"
    p.write_text("these are my shopping notes, not a map\n" * 20)
    code, _, err = _run(capsys, "map", "info", "--map", str(p))
    _assert_bad_input(code, err, "notes.osm.pbf")


@pytest.mark.parametrize("r", ["0", "-2"])
def test_non_positive_radius(capsys: pytest.CaptureFixture[str], tmp_path: Path, r: str) -> None:
    code, _, err = _run(
        capsys, "map", "build", "monaco", "-o", str(tmp_path / "x"), "--radius-km", r
    )
    _assert_bad_input(code, err, "--radius-km")
    assert not (tmp_path / "x").exists()


def test_bad_center(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(capsys, "map", "build", "monaco", "--center", "north,west")
    _assert_bad_input(code, err, "--center")


def test_unknown_builtin_name(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(capsys, "map", "info", "--map", "atlantis")
    _assert_bad_input(code, err, "atlantis", "porto", "liechtenstein")


def test_bundle_of_newer_format(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out_dir = tmp_path / "m"
    assert _run(capsys, "map", "build", "melun", "-o", str(out_dir))[0] == 0
    manifest = json.loads((out_dir / MANIFEST).read_text())
    manifest["format_version"] = FORMAT_VERSION + 5
    (out_dir / MANIFEST).write_text(json.dumps(manifest))
    code, _, err = _run(capsys, "map", "info", "--map", str(out_dir))
    _assert_bad_input(code, err, "newer", str(FORMAT_VERSION + 5))


def test_damaged_bundle(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out_dir = tmp_path / "m"
    assert _run(capsys, "map", "build", "melun", "-o", str(out_dir))[0] == 0
    (out_dir / "edges.npy").write_bytes((out_dir / "edges.npy").read_bytes()[:-4] + b"oops")
    code, _, err = _run(capsys, "map", "info", "--map", str(out_dir))
    _assert_bad_input(code, err, "checksum")


def test_render_needs_png(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, _, err = _run(capsys, "map", "render", "--map", "melun", "-o", str(tmp_path / "x.jpg"))
    _assert_bad_input(code, err, "PNG")


def test_info_text_has_one_coordinate_order_and_names_it(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, _ = _run(capsys, "map", "info", "--map", "liechtenstein")
    assert code == 0 and "latitude first (lat, lon)" in out
    centre = out.split("centre", 1)[1].split()[0:2]
    south_west = out.split("south-west", 1)[1].split()[0:2]
    # Liechtenstein: latitude ~47, longitude ~9.5, in that order on both lines.
    for lat, lon in (centre, south_west):
        assert 46.9 < float(lat.rstrip(",")) < 47.4 and 9.4 < float(lon) < 9.7
