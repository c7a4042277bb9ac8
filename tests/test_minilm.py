"""The hand-written MiniLM against its references (transformers, sentence-transformers)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch
from safetensors.torch import load_file, save_file

from navchat.errors import InternalError
from navchat.minilm.encoder import (
    MiniLM,
    MiniLMTokenizer,
    load_minilm,
    minilm_path,
    sentence_embedding,
)
from navchat.nl.translate import default_model_path

os.environ.setdefault("HF_HUB_OFFLINE", "1")

TEXTS = [
    "go to Boston",
    "Please head over to North Smithfield, but stay clear of Cumberland!",
    "avoid   the\tstate forest until you reach Providence's harbour",
    "Café Olé: a naïve façade near Zürich, then 東京 and ﬁsh (x\u00a0y)",
    "",
    "visit the Blackstone River Bikeway " * 50,  # past 256 word pieces: truncated
]


@pytest.fixture(scope="module")
def reference() -> tuple[Any, Any]:
    from transformers import BertConfig, BertModel, BertTokenizerFast  # type: ignore[attr-defined]

    folder = Path(minilm_path())
    tok = BertTokenizerFast(tokenizer_file=str(folder / "tokenizer.json"))
    model = BertModel(
        BertConfig.from_json_file(str(folder / "config.json")), add_pooling_layer=False
    )
    state = load_file(str(folder / "model.safetensors"))
    model.load_state_dict(
        {k: v for k, v in state.items() if not k.startswith("pooler.")}, strict=False
    )
    return tok, model.eval()


@pytest.mark.parametrize("max_length", [96, 12, 256])
def test_tokenizer_matches_bert_tokenizer_fast(reference: tuple[Any, Any], max_length: int) -> None:
    ref = reference[0](
        TEXTS, return_offsets_mapping=True, truncation=True, max_length=max_length, padding=True,
        return_tensors="pt",
    )  # fmt: skip
    tok, _ = load_minilm()
    got = tok.encode(TEXTS, max_length=max_length)
    assert torch.equal(got.input_ids, ref["input_ids"])
    assert torch.equal(got.attention_mask, ref["attention_mask"])
    assert got.offsets == [[tuple(o) for o in row] for row in ref["offset_mapping"].tolist()]
    # Truncated to max_length, padded to the longest; one text is not padded at all.
    assert got.input_ids.shape[1] == min(max_length, int(got.attention_mask.sum(1).max()))
    one = tok.encode(TEXTS[:1], max_length=max_length)
    assert one.attention_mask.all() and one.offsets[0][0] == (0, 0)


def test_encoder_matches_transformers_bert_model(reference: tuple[Any, Any]) -> None:
    tok, enc = load_minilm()
    batch = tok.encode(TEXTS, max_length=128)
    assert int(batch.attention_mask.sum(1).min()) < batch.input_ids.shape[1]  # padding included
    with torch.inference_mode():
        want = reference[1](input_ids=batch.input_ids, attention_mask=batch.attention_mask)
        got = enc(batch.input_ids, batch.attention_mask)
    assert got.shape == (len(TEXTS), batch.input_ids.shape[1], 384)
    real = batch.attention_mask.bool()
    assert float((got - want.last_hidden_state)[real].abs().max()) < 1e-5
    assert not enc.training and not any(p.requires_grad for p in enc.parameters())


def test_sentence_embedding_matches_sentence_transformers() -> None:
    from sentence_transformers import SentenceTransformer

    from navchat.grounding.encoder import SentenceEncoder

    texts = [f"{t} {i}" for i in range(25) for t in TEXTS]  # several batches
    want = SentenceTransformer(minilm_path(), device="cpu").encode(
        texts, normalize_embeddings=True, show_progress_bar=False
    )
    got = sentence_embedding(texts, tokens_per_batch=32)
    assert got.shape == (len(texts), 384) and got.dtype == np.float32
    assert float(np.abs(got - want).max()) < 1e-5
    np.testing.assert_allclose(np.linalg.norm(got, axis=1), 1.0, atol=1e-6)
    shared = SentenceEncoder.shared().encode(texts[:7])
    assert float(np.abs(shared - want[:7]).max()) < 1e-5


def _tiny_folder(folder: Path) -> dict[str, torch.Tensor]:
    """A 2-layer, 16-wide BERT with random weights, saved as its checkpoint would be."""
    from transformers import BertConfig, BertModel

    cfg: dict[str, Any] = {
        "hidden_size": 16, "num_hidden_layers": 2, "num_attention_heads": 4,
        "intermediate_size": 32, "vocab_size": 30522, "max_position_embeddings": 64,
        "type_vocab_size": 2, "layer_norm_eps": 1e-12, "hidden_act": "gelu",
    }  # fmt: skip
    folder.mkdir()
    (folder / "config.json").write_text(json.dumps(cfg))
    torch.manual_seed(0)
    model = BertModel(BertConfig(**cfg), add_pooling_layer=True)
    state = {f"bert.{k}": v.contiguous() for k, v in model.state_dict().items()}
    save_file(state, str(folder / "model.safetensors"))
    return state


def test_prefixed_checkpoint_loads_and_matches(tmp_path: Path) -> None:
    from transformers import BertConfig, BertModel

    state = _tiny_folder(tmp_path / "tiny")
    ref = BertModel(BertConfig.from_json_file(str(tmp_path / "tiny" / "config.json")))
    ref.load_state_dict({k.removeprefix("bert."): v for k, v in state.items()})
    ids = torch.tensor([[101, 2175, 2000, 3731, 102], [101, 2175, 102, 0, 0]])
    mask = (ids != 0).long()
    with torch.inference_mode():
        want = ref.eval()(input_ids=ids, attention_mask=mask).last_hidden_state
        got = MiniLM.from_folder(tmp_path / "tiny")(ids, mask)
    assert float((got - want)[mask.bool()].abs().max()) < 1e-5


def _broken(tmp_path: Path, change: str) -> Path:
    folder = tmp_path / change
    state = _tiny_folder(folder)
    weights = folder / "model.safetensors"
    if change == "truncated":
        weights.write_bytes(weights.read_bytes()[:5000])
    elif change == "missing":
        del state["bert.encoder.layer.1.output.dense.weight"]
        save_file(state, str(weights))
    elif change == "shape":
        state["bert.embeddings.word_embeddings.weight"] = torch.zeros(100, 16)
        save_file(state, str(weights))
    elif change == "config":
        (folder / "config.json").write_text('{"hidden_size": 16, "hidden_act": "relu"}')
    return folder


@pytest.mark.parametrize(
    ("change", "words"),
    [
        ("truncated", "cannot read the MiniLM weights"),
        ("missing", "missing: encoder.layer.1.output.dense.weight"),
        ("shape", "embeddings.word_embeddings.weight (100, 16)"),
        ("config", "hidden_act 'relu'"),
    ],
)
def test_damaged_model_files_are_internal_errors(tmp_path: Path, change: str, words: str) -> None:
    with pytest.raises(InternalError, match=words.replace("(", r"\(").replace(")", r"\)")):
        MiniLM.from_folder(_broken(tmp_path, change))


def test_damaged_tokenizer_is_an_internal_error(tmp_path: Path) -> None:
    bad = tmp_path / "tokenizer.json"
    bad.write_text('{"model": ')
    with pytest.raises(InternalError, match="MiniLM tokenizer"):
        MiniLMTokenizer(bad)
    shutil.copy(Path(minilm_path()) / "tokenizer.json", tmp_path / "ok.json")
    assert MiniLMTokenizer(tmp_path / "ok.json").encode(["go"], 8).input_ids.tolist() == [
        [101, 2175, 102]
    ]


_RUNTIME = """
import sys
from navchat.nl.translate import Translator
from navchat.grounding.encoder import SentenceEncoder
import navchat.grounding.resolver
import navchat.minilm.npencoder as m
t = Translator.load().translate("go to Boston but avoid the state forest")
assert t.propositions["a"] == "Boston", t
SentenceEncoder.shared().encode(["vaduz castle"])
heavy = sorted(
    n for n in sys.modules
    if n.split(".")[0] in ("torch", "transformers", "sentence_transformers")
)
print(heavy, m._load.cache_info().currsize)
"""


@pytest.mark.skipif(
    not (default_model_path() / "model.safetensors").is_file(), reason="no shipped model"
)
def test_run_time_imports_no_torch_nor_transformers_and_shares_one_minilm() -> None:
    out = subprocess.run(
        [sys.executable, "-c", _RUNTIME], capture_output=True, text=True, check=True, timeout=120
    )
    # Nothing heavy imported, and one numpy MiniLM shared by the translator and grounding.
    assert out.stdout.split() == ["[]", "1"], out.stdout + out.stderr


def test_sentence_embedding_reports_every_text_once_and_keeps_order() -> None:
    texts = ["Boston", "go to Boston and go through the state forest on the way", "Salem", "Boston"]
    seen: list[int] = []
    got = sentence_embedding(texts, tokens_per_batch=8, advance=seen.append)
    assert sum(seen) == len(texts) and len(seen) >= 2  # the long text runs on its own
    assert float(np.abs(got[0] - got[3]).max()) < 1e-6  # the same text in another batch
    alone = sentence_embedding(texts[1:2])
    assert float(np.abs(alone[0] - got[1]).max()) < 1e-6
