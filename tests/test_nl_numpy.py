"""The numpy run time reads as the torch model does: same spans, probabilities, n-best, readings."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from safetensors.numpy import load_file, save_file

from navchat.errors import BadInputError, NavChatError
from navchat.nl.netconfig import ModelConfig, tensor_shapes
from navchat.nl.training.datasets import checkset, paper_tasks, people
from navchat.nl.translate import Translator, default_model_path

torch = pytest.importorskip("torch")

pytestmark = pytest.mark.skipif(
    not (default_model_path() / "model.safetensors").is_file(), reason="no shipped model"
)

# A few dozen fixed commands: the paper's, people's, the check set's, and some that ask or fail.
_UTTERANCES = [
    *(e.utterance for e in paper_tasks()[:: 112 // 12][:12]),
    *(e.utterance for e in people("dev")[:12]),
    *(e.utterance for e in checkset()[:12]),
    "go to Boston and go through the state forest on the way",
    "visit Lincoln or Cumberland",
    "go to Lincoln and never go to Lincoln",
    "go to Scituate, then Warwick, then Cranston, avoiding Johnston and Pawtucket",
    "go there",
    "geh nach Boston und vermeide Cumberland bitte",
]


@pytest.fixture(scope="module")
def pair() -> tuple[Translator, Translator]:
    return Translator.load(), Translator.load(backend="torch")


def _read(tr: Translator, text: str) -> object:
    try:
        p = tr.propose(text, n_best=True)
    except NavChatError as err:
        return err.message
    return p


@pytest.mark.parametrize("text", _UTTERANCES)
def test_numpy_and_torch_propose_the_same(pair: tuple[Translator, Translator], text: str) -> None:
    np_tr, torch_tr = pair
    a, b = _read(np_tr, text), _read(torch_tr, text)
    if isinstance(b, str):
        assert a == b
        return
    assert not isinstance(a, str), a
    assert (a.spans, a.numbers) == (b.spans, b.numbers)  # type: ignore[attr-defined]
    firsts = a.first, b.first  # type: ignore[attr-defined]
    assert firsts[0].tokens == firsts[1].tokens
    assert firsts[0].logp == pytest.approx(firsts[1].logp, abs=1e-4)
    ca, cb = a.cands, b.cands  # type: ignore[attr-defined]
    assert [c.tokens for c in ca] == [c.tokens for c in cb]  # the same n-best, in the same order
    assert [c.logp for c in ca] == pytest.approx([c.logp for c in cb], abs=1e-4)


@pytest.mark.parametrize("text", _UTTERANCES[::3])
def test_numpy_and_torch_settle_the_same(pair: tuple[Translator, Translator], text: str) -> None:
    def settled(tr: Translator) -> object:
        try:
            rec = tr.translate(text).to_dict()
        except NavChatError as err:
            return err.to_dict()
        rec["confidence"] = round(rec["confidence"], 3)
        return rec

    assert settled(pair[0]) == settled(pair[1])


@pytest.mark.parametrize(
    "cfg", [ModelConfig(), ModelConfig(encoder="scratch", ff=64, scratch_vocab=50, heads=2)]
)
def test_tensor_shapes_are_the_torch_models(cfg: ModelConfig) -> None:
    from navchat.nl.model import NLModel

    want = {k: tuple(v.shape) for k, v in NLModel(cfg).state_dict().items()}
    assert tensor_shapes(cfg) == want


def test_a_misshapen_checkpoint_is_refused(tmp_path: Path) -> None:
    folder = tmp_path
    src = default_model_path()
    (folder / "config.json").write_text((src / "config.json").read_text("utf-8"), "utf-8")
    tensors = load_file(str(src / "model.safetensors"))
    tensors["ptr_q.weight"] = np.zeros((3, 3), np.float32)
    save_file(tensors, str(folder / "model.safetensors"))
    with pytest.raises(BadInputError, match=r"ptr_q\.weight"):
        Translator.load(folder)


_NO_TORCH = """
import sys
from navchat.api import Navigator
from navchat.cli import main
assert main(["translate", "go to Boston and go through the state forest on the way"]) == 0
print(sorted(m for m in ("torch", "transformers", "sentence_transformers") if m in sys.modules))
"""


def test_translating_imports_no_torch() -> None:
    done = subprocess.run(
        [sys.executable, "-c", _NO_TORCH], capture_output=True, text=True, check=True, timeout=300
    )
    assert "F(b & F(a))" in done.stdout
    assert done.stdout.strip().splitlines()[-1] == "[]", done.stdout + done.stderr
