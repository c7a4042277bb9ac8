"""What a user gets from `pip install .`: a wheel that carries the data and the weights."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_the_wheel_carries_the_translation_model_and_the_maps(tmp_path: Path) -> None:
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "--no-build-isolation",
         "-q", "-w", str(tmp_path)],
        check=True,
    )  # fmt: skip
    (wheel,) = tmp_path.glob("nav_chat-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for path in (
        "navchat/models/nl/model.safetensors",
        "navchat/models/nl/config.json",
        "navchat/models/README.md",
        "navchat/nl/data/phrases.json",
        "navchat/data/places/providence_100km_geonames.csv",
    ):
        assert path in names, path
    assert any(n.startswith("navchat/data/osm/") and n.endswith(".pbf") for n in names)
    # Every module of the source tree is in the wheel: no subpackage is left behind.
    source = {p.relative_to(ROOT).as_posix() for p in (ROOT / "navchat").rglob("*.py")}
    assert source - names == set()
    target = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target),
         str(wheel)],
        check=True,
    )  # fmt: skip
    code = "from navchat.nl.translate import default_model_path as p; print(p())"
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True, text=True, check=True, cwd=tmp_path, env={"PYTHONPATH": str(target)},
    )  # fmt: skip
    assert Path(out.stdout.strip()) == target / "navchat" / "models" / "nl"
