"""Careless and hostile input: every mistake gets its exit code and one line, nothing is lost.

Each test feeds the CLI what a careless or hostile user would (through ``main``, real files
and real bytes) and asserts the exit code and the message a person would read.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navchat.api import Navigator
from navchat.cli import main
from navchat.errors import BadFormulaError, BadInputError
from navchat.ltl import parse

START = "47.06,9.52"  # Balzers, in Liechtenstein's south


@pytest.fixture(scope="module")
def plan_record() -> dict[str, object]:
    nav = Navigator.open("liechtenstein")
    plan = nav.plan_ltl("F(b & F(a))", {"a": "Vaduz", "b": "Schaan"}, start=(47.06, 9.52))
    return {**plan.to_dict(), "map": "liechtenstein"}


def _run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (["plan"], "Missing argument"),
        (["plan", "go to Vaduz", "--k", "abc"], "Invalid value for '--k'"),
        (["plan", "go to Vaduz", "--threshold", "x"], "Invalid value for '--threshold'"),
        (["--bogus"], "No such option"),
        (["bogus"], "No such command"),
        (["plan-ltl", "F(a)", "--k", "3"], "No such option: --k"),
    ],
)
def test_usage_errors_exit_2_with_one_line(
    args: list[str], says: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = _run(args, capsys)
    assert code == 2
    assert err.count("\n") == 1 and says in err and "--help" in err and "bug" not in err


def test_nonsense_numbers_are_bad_input(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["plan-ltl", "F(a)", "-b", "a=Vaduz", "--map", "liechtenstein", "--accept-m", "nan"]
    code, _, err = _run(args, capsys)
    assert code == 2 and "accept radius" in err


@pytest.mark.parametrize(
    "formula", ["!" * 3000 + "a", "F(" * 150 + "a" + ")" * 150, "F(a) & " * 10_000 + "a"]
)
def test_monstrous_formulas_are_refused_fast(formula: str) -> None:
    t0 = time.perf_counter()
    with pytest.raises(BadFormulaError, match=r"nests too deeply|characters long"):
        parse(formula)
    assert time.perf_counter() - t0 < 1.0  # refused, not worked on (a bound, not a benchmark)


def test_a_deep_formula_through_the_cli_is_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(["plan-ltl", "!" * 1500 + "a", "-b", "a=Vaduz"], capsys)
    assert code == 2 and "nests too deeply" in err


def test_an_osm_node_off_the_globe_is_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    osm = tmp_path / "bad.osm"
    osm.write_text(
        '<?xml version="1.0" encoding="UTF-8"?><osm version="0.6">'
        '<node id="1" lat="999" lon="9.5" version="1"><tag k="name" v="Bad"/></node></osm>',
        encoding="utf-8",
    )
    code, _, err = _run(["map", "info", "--map", str(osm)], capsys)
    assert code == 2 and "coordinate" in err and "bad.osm" in err


@pytest.mark.parametrize("where", ["missing-folder", "a-folder", "/dev/full"])
def test_output_paths_that_cannot_be_written_are_exit_2(
    where: str, tmp_path: Path, plan_record: dict[str, object], capsys: pytest.CaptureFixture[str]
) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(json.dumps(plan_record), encoding="utf-8")
    target = {
        "missing-folder": tmp_path / "no" / "dir" / "x.gpx",
        "a-folder": tmp_path,
        "/dev/full": Path("/dev/full"),
    }[where]
    if where == "/dev/full" and not target.exists():
        pytest.skip("no /dev/full here")
    code, _, err = _run(["export", str(plan), "--format", "gpx", "-o", str(target)], capsys)
    if where == "a-folder":  # a folder takes one file per record
        assert code == 0 and (target / "plan-001.gpx").is_file()
    else:
        assert code == 2 and "cannot write" in err, err
    code, _, err = _run(["batch", str(plan), "-o", str(tmp_path)], capsys)
    assert code == 2 and "is a folder" in err
    code, _, err = _run(["render", str(plan), "-o", str(tmp_path / "no" / "x.png")], capsys)
    assert code == 2 and "does not exist" in err


def test_a_bad_picture_path_is_refused_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    t0 = time.perf_counter()
    code, out, err = _run(
        ["plan", "go to Vaduz", "--json", "--picture", str(tmp_path / "no" / "x.png")], capsys
    )
    assert code == 2 and "does not exist" in err and out == ""
    assert time.perf_counter() - t0 < 5.0  # no map was opened, no model loaded


@pytest.mark.parametrize(
    ("change", "says"),
    [
        ({"waypoints": "notalist"}, "not a list"),
        ({"waypoints": [{"lat": 999, "lon": 999, "name": "x"}]}, "outside -90..90"),
        ({"start": {"lat": float("nan"), "lon": 9.5}}, "outside"),
        ({"waypoints": [{"lat": "47", "lon": 9.5}]}, "not a number"),
        ({"status": "error", "error": {"code": "unreachable"}}, "not a successful plan"),
        # The clearance is drawn as a band and named in warnings: a damaged one is refused.
        ({"clearance_m": "25"}, "'clearance_m' is '25', which is not a number"),
        ({"clearance_m": [25]}, "which is not a number"),
        ({"clearance_m": -5}, "'clearance_m' is -5 outside"),
        ({"min_clearance_m": "far"}, "'min_clearance_m' is 'far', which"),
    ],
)
def test_damaged_plan_files_are_refused_by_export_and_render(
    change: dict[str, object],
    says: str,
    tmp_path: Path,
    plan_record: dict[str, object],
    capsys: pytest.CaptureFixture[str],
) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(json.dumps({**plan_record, **change}), encoding="utf-8")
    for fmt in ("qgc", "geojson", "gpx", "kml"):
        code, _, err = _run(
            ["export", str(plan), "--format", fmt, "-o", str(tmp_path / "x")], capsys
        )
        assert code == 2 and says in err, (fmt, err)
    code, _, err = _run(["render", str(plan), "-o", str(tmp_path / "x.png")], capsys)
    assert code == 2 and says in err


def test_exports_are_strictly_valid_for_odd_but_legal_plans(
    tmp_path: Path, plan_record: dict[str, object]
) -> None:
    import xml.etree.ElementTree as ET

    from navchat.output.exports import export_plan

    odd = {**plan_record, "utterance": "go\x07 to \x1bVaduz", "waypoints": []}
    gj = json.loads(export_plan(odd, "geojson"))
    assert gj["features"][0]["geometry"]["type"] == "Point"
    for fmt in ("gpx", "kml"):
        ET.fromstring(export_plan(odd, fmt))  # well-formed despite the control characters
    named = {**plan_record}
    named["waypoints"] = [{**w, "name": "Café \x0b<&>"} for w in plan_record["waypoints"]]  # type: ignore[attr-defined]
    for fmt in ("gpx", "kml"):
        ET.fromstring(export_plan(named, fmt))


def test_a_plan_is_not_drawn_on_another_map(
    tmp_path: Path, plan_record: dict[str, object], capsys: pytest.CaptureFixture[str]
) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(json.dumps(plan_record), encoding="utf-8")
    code, _, err = _run(
        ["render", str(plan), "--map", "monaco", "-o", str(tmp_path / "x.png")], capsys
    )
    assert code == 2 and "outside the map" in err and "liechtenstein" in err


def test_ground_checks_text_as_translate_does(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(["ground", "Va\x1bduz", "--map", "liechtenstein"], capsys)
    assert code == 2 and "control character" in err


def test_ground_file_records_carry_line_numbers_and_bad_lines(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "names.txt"
    f.write_bytes(b"Vaduz\n\n\xff\xfe\nSchaan\n")
    code, out, _ = _run(["ground", "--file", str(f), "--map", "liechtenstein"], capsys)
    records = [json.loads(s) for s in out.splitlines()]
    assert code == 0 and [r["line"] for r in records] == [1, 3, 4]
    assert records[1]["status"] == "error" and "not UTF-8" in records[1]["error"]["message"]
    assert records[2]["features"][0]["name"] == "Schaan"


def test_an_unused_binding_is_warned_about(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["plan-ltl", "F(a)", "-b", "a=Vaduz", "-b", "z=Schaan", "--map", "liechtenstein"]
    args += ["--start", START, "--json"]
    code, out, err = _run(args, capsys)
    assert code == 0 and json.loads(out)["status"] == "ok"
    assert "--bind z=Schaan is not used" in err


def test_batch_checks_its_options_before_any_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "c.txt"
    f.write_text("go to Vaduz\ngo to Schaan\n", encoding="utf-8")
    code, out, err = _run(["batch", str(f), "--planner", "bogus", "--map", "liechtenstein"], capsys)
    assert code == 2 and out == "" and "unknown planner 'bogus'" in err


def test_batch_survives_a_bad_byte_and_keeps_the_old_output_until_done(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "c.txt"
    f.write_bytes(b"go to Vaduz\nfly to \xffSchaan\ngo to Schaan\n")
    out = tmp_path / "plans.jsonl"
    out.write_text("old\n", encoding="utf-8")
    code = main(["batch", str(f), "-o", str(out), "--map", "liechtenstein"])
    capsys.readouterr()
    records = [json.loads(s) for s in out.read_text(encoding="utf-8").splitlines()]
    assert code == 1 and [r["line"] for r in records] == [1, 2, 3]
    assert [r["status"] for r in records] == ["ok", "error", "ok"]
    assert "not UTF-8" in records[1]["error"]["message"]
    assert not list(tmp_path.glob(".plans.jsonl.*"))  # no temporary left behind


def test_the_record_sink_replaces_the_file_only_at_the_end(tmp_path: Path) -> None:
    from navchat.faces.sink import RecordSink

    out = tmp_path / "plans.jsonl"
    out.write_text("old\n", encoding="utf-8")
    with RecordSink(out) as sink:
        sink.write({"status": "ok", "line": 1})
        assert out.read_text(encoding="utf-8") == "old\n"  # a kill here leaves the old file
    assert json.loads(out.read_text(encoding="utf-8")) == {"status": "ok", "line": 1}


def test_batch_of_an_endless_file_stops_with_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    if not Path("/dev/zero").exists():
        pytest.skip("no /dev/zero here")
    code, _, err = _run(["batch", "/dev/zero", "--map", "liechtenstein"], capsys)
    assert code == 2 and "not a text file" in err


def test_an_edited_bundle_manifest_is_caught(tmp_path: Path) -> None:
    from navchat.errors import MapError
    from navchat.maps.bundle import load_bundle, save_bundle
    from navchat.maps.store import open_map

    d = save_bundle(open_map("monaco", progress=False), tmp_path / "b")
    manifest = json.loads((d / "manifest.json").read_text(encoding="utf-8"))
    lat, lon = manifest["center"]
    manifest["center"] = [lat + 0.3, lon]  # one digit: the default start moves 33 km
    (d / "manifest.json").write_text(json.dumps(manifest), encoding="utf-8")
    with pytest.raises(MapError, match="changed after the bundle was built"):
        load_bundle(d)


def test_stale_temporaries_of_a_killed_save_are_cleaned(tmp_path: Path) -> None:
    import os

    from navchat.maps.bundle import save_bundle
    from navchat.maps.store import open_map

    stale = tmp_path / ".b.abc123.tmp"
    stale.mkdir()
    fresh = tmp_path / ".b.def456.tmp"  # a save running now in another process
    fresh.mkdir()
    old = time.time() - 2 * 3600
    os.utime(stale, (old, old))
    save_bundle(open_map("monaco", progress=False), tmp_path / "b")
    assert not stale.exists() and fresh.exists()


def test_a_damaged_cached_twin_file_is_regenerated(tmp_path: Path) -> None:
    import navchat.maps.twin.generate as generate
    from navchat.maps.store import _ensure_twin_pbf

    pbf = tmp_path / "tiny.osm.pbf"
    _ensure_twin_pbf(generate, pbf, 6.0, False)
    good = pbf.read_bytes()
    data = bytearray(good)
    data[len(data) // 2] ^= 0xFF
    pbf.write_bytes(bytes(data))
    _ensure_twin_pbf(generate, pbf, 6.0, False)
    assert pbf.read_bytes() == good  # same seed, same bytes


def test_approximated_areas_are_in_the_record_and_the_explanation() -> None:
    nav = Navigator.open("monaco")  # Monaco's admin boundaries are cut: all approximated
    city = nav.map.levels["city"]
    assert city.approximated.any()
    name = city.names[int(city.approximated.argmax())]
    plan = nav.plan_ltl("F(a)", {"a": name})
    feature = plan.to_dict()["propositions"]["a"]["features"][0]
    assert feature["approximated"] is True
    assert feature["geometry"]["type"] in ("Polygon", "MultiPolygon")
    assert "area approximated" in plan.explanation


def test_the_api_raises_typed_errors_for_bad_options() -> None:
    nav = Navigator.open("liechtenstein")
    with pytest.raises(BadInputError, match="unknown planner"):
        nav.plan_ltl("F(a)", {"a": "Vaduz"}, planner="fast")
    with pytest.raises(BadInputError, match="similarity threshold"):
        nav.plan("go to Vaduz", threshold=2.0)
    with pytest.raises(TypeError, match="unknown plan option"):
        nav.plan_ltl("F(a)", {"a": "Vaduz"}, plannr="exact")
    # a front-end that catches nav-chat's errors catches these too, and is told what to do
    with pytest.raises(BadInputError, match="did you mean clearance_m"):
        nav.plan_ltl("F(a)", {"a": "Vaduz"}, clearence_m=5.0)
    with pytest.raises(BadInputError, match=r"a \(lat, lon\) pair"):
        nav.plan_ltl("F(a)", {"a": "Vaduz"}, start=(47.1, 9.5, 0.0))
    for bad in (5, [1, 2], None):
        with pytest.raises(BadInputError, match="bind it to a place name"):
            nav.plan_ltl("F(a)", {"a": bad})  # type: ignore[dict-item]
    with pytest.raises(BadInputError, match="options must be PlanOptions"):
        nav.plan_ltl("F(a)", {"a": "Vaduz"}, options=5)  # type: ignore[arg-type]
    # options as a plain mapping are read as the fields they name
    a_s = nav.plan_ltl("F(a)", {"a": "Vaduz"}, options={"planner": "a-s"})  # type: ignore[arg-type]
    assert a_s.planner == "a-s"


_JSON = st.recursive(
    st.none() | st.booleans() | st.floats(allow_nan=True) | st.integers() | st.text(max_size=8),
    lambda kids: (
        st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=6), kids, max_size=4)
    ),
    max_leaves=12,
)
_PLANISH = st.fixed_dictionaries(
    {"status": st.sampled_from(["ok", "error", 3])},
    optional={
        "start": _JSON | st.fixed_dictionaries({"lat": _JSON, "lon": _JSON}),
        "waypoints": _JSON | st.lists(st.fixed_dictionaries({"lat": _JSON, "lon": _JSON})),
        "map": _JSON,
        "utterance": _JSON,
        "accept_radius_m": _JSON,
    },
)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(record=_PLANISH | _JSON, fmt=st.sampled_from(["geojson", "gpx", "kml", "qgc"]))
def test_random_json_never_breaks_export(record: object, fmt: str) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        plan = Path(d) / "plan.json"
        plan.write_text(json.dumps(record), encoding="utf-8")
        code = main(["export", str(plan), "--format", fmt, "-o", str(Path(d) / "out")])
        assert code in (0, 2)
        if code == 0 and fmt in ("geojson", "qgc"):
            json.loads((Path(d) / "out").read_text(encoding="utf-8"), parse_constant=_no_nan)


def _no_nan(name: str) -> None:
    msg = f"{name} in a written file is not JSON"
    raise AssertionError(msg)


@settings(max_examples=15, deadline=None, derandomize=True)
@given(record=_PLANISH)
def test_random_json_never_breaks_render(record: object) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        plan = Path(d) / "plan.json"
        plan.write_text(json.dumps(record), encoding="utf-8")
        code = main(["render", str(plan), "--map", "monaco", "-o", str(Path(d) / "x.png")])
        assert code in (0, 2)


@settings(max_examples=12, deadline=None, derandomize=True)
@given(data=st.binary(max_size=120))
def test_random_bytes_never_break_batch(data: bytes) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        f, out = Path(d) / "in.txt", Path(d) / "out.jsonl"
        f.write_bytes(data)
        code = main(["batch", str(f), "-o", str(out), "--map", "liechtenstein"])
        assert code in (0, 1, 2)
        for line in out.read_text(encoding="utf-8").splitlines() if out.exists() else []:
            record = json.loads(line)
            assert record["status"] in ("ok", "error") and isinstance(record["line"], int)
            if record["status"] == "error":
                assert record["error"]["code"] != "internal_error", record


def test_the_api_refuses_a_picture_into_a_missing_folder(tmp_path: Path) -> None:
    nav = Navigator.open("liechtenstein")
    plan = nav.plan_ltl("F(a)", {"a": "Vaduz"}, start="Schaan")
    with pytest.raises(BadInputError, match="its folder does not exist"):
        nav.render(plan, tmp_path / "no" / "such" / "plan.png")
    assert nav.render(plan, tmp_path / "plan.png").stat().st_size > 1000


def test_visiting_every_place_of_a_kind_is_refused_not_flown_to_one() -> None:
    # "go to all the schools" bound every school and flew to the nearest one
    nav = Navigator.open("liechtenstein")
    for command in ("go to all the schools", "fly over each of the schools"):
        with pytest.raises(BadInputError, match="asks to visit every one of them"):
            nav.plan(command)
    assert nav.plan("go to a school").waypoints  # one of a kind still plans
    assert nav.plan("go to Vaduz and avoid every school").lifted == "F(a) & G(!b)"
