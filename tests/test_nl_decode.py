"""The cached decoder gives the training decoder's logits, step by step."""

from __future__ import annotations

import pytest
import torch

from navchat.nl.decode import IncrementalDecoder
from navchat.nl.features import mention_numbers
from navchat.nl.lifting import VOCAB
from navchat.nl.translate import Translator, default_model_path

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
    spans = [(text.index(p), text.index(p) + len(p)) for p in places]
    numbers = mention_numbers(text, spans)
    with torch.inference_mode():
        h, ment, keep = tr._lifted(text, spans, numbers)
        mem, pad, slots = tr.model.memory(
            h, torch.from_numpy(ment)[None], torch.from_numpy(keep)[None]
        )
        inc = IncrementalDecoder(tr.model, mem, pad, slots)
        # Any prefix will do: the two forms must agree on every position.
        prefix = [
            VOCAB.index("<s>"),
            VOCAB.index("&"),
            VOCAB.index("F"),
            VOCAB.index("p1"),
            VOCAB.index("U"),
            VOCAB.index("!"),
            VOCAB.index("p2"),
            VOCAB.index("p1"),
        ]
        for t, token in enumerate(prefix):
            full = tr.model.decode_logits(mem, pad, slots, torch.tensor([prefix[: t + 1]]))
            assert torch.allclose(inc.step(token), full[0, -1], atol=1e-4), t
