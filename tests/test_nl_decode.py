"""The numpy decoder's cached steps give the torch training decoder's logits, step by step."""

from __future__ import annotations

import numpy as np
import pytest

from navchat.nl.features import lift_text, mention_ids, mention_numbers
from navchat.nl.lifting import VOCAB
from navchat.nl.translate import Translator, default_model_path

torch = pytest.importorskip("torch")

pytestmark = pytest.mark.skipif(
    not (default_model_path() / "model.safetensors").is_file(), reason="no shipped model"
)


@pytest.mark.parametrize(
    ("text", "places"),
    [
        ("go to Boston and go through the state forest on the way", ["Boston", "the state forest"]),
        ("avoid Pawtucket on the way to Cumberland, then go to Warren, never enter Lincoln",
         ["Pawtucket", "Cumberland", "Warren", "Lincoln"]),
    ],
)  # fmt: skip
def test_cached_steps_equal_full_prefix_decoding(text: str, places: list[str]) -> None:
    tr = Translator.load()
    model = Translator.load(backend="torch").net.model
    spans = [(text.index(p), text.index(p) + len(p)) for p in places]
    numbers = mention_numbers(text, spans)
    lifted, pseudo = lift_text(text, spans, numbers)
    ids, mask, offsets = tr._pieces(lifted)
    h = tr.net.encode(ids, mask)
    ment, keep = mention_ids(offsets, pseudo, numbers)
    steps = tr.net.steps(tr.net.memory(h, ment, keep))
    with torch.inference_mode():
        mem, pad, slots = model.memory(
            torch.from_numpy(h)[None], torch.from_numpy(ment)[None], torch.from_numpy(keep)[None]
        )
        # Any prefix will do: the two forms must agree on every position.
        prefix = [VOCAB.index(t) for t in ("<s>", "&", "F", "p1", "U", "!", "p2", "p1")]
        for t, token in enumerate(prefix):
            full = model.decode_logits(mem, pad, slots, torch.tensor([prefix[: t + 1]]))
            np.testing.assert_allclose(steps.step([token])[0], full[0, -1].numpy(), atol=1e-4)


def test_steps_reorder_rows_as_separate_decoders() -> None:
    tr = Translator.load()
    text = "go to Warwick through Cranston"
    ids, mask, offsets = tr._pieces(text)
    h = tr.net.encode(ids, mask)
    spans = [(6, 13), (22, 30)]
    memory = tr.net.memory(h, *mention_ids(offsets, spans, [1, 2]))
    batch, one = tr.net.steps(memory), tr.net.steps(memory)
    tok = VOCAB.index
    batch.step([tok("<s>")])
    batch.reorder([0, 0])
    batch.step([tok("F"), tok("&")])
    batch.reorder([1])  # keep the row that read "&"
    got = batch.step([tok("p1")])[0]
    one.step([tok("<s>")])
    one.step([tok("&")])
    np.testing.assert_allclose(got, one.step([tok("p1")])[0], atol=1e-5)
