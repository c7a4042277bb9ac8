"""The numpy MiniLM gives the torch MiniLM's vectors, and grounding with it the same answers."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from navchat.errors import NavChatError
from navchat.grounding.evalsets import perturbed_names
from navchat.grounding.resolver import Resolver
from navchat.maps.hmap import HierarchicalMap
from navchat.minilm import encoder as torch_minilm
from navchat.minilm import npencoder
from navchat.nl.training.datasets import checkset, paper_tasks, people


def _commands() -> list[str]:
    """The paper's 112 commands, the people sets, and every place expression in them."""
    examples = paper_tasks() + people("dev") + people("test") + checkset()
    places = sorted({e.utterance[a:b] for e in examples for a, b in e.spans})
    return [e.utterance for e in examples] + places


def test_numpy_vectors_equal_torch_vectors() -> None:
    texts = _commands()
    assert len(texts) > 400
    got = npencoder.sentence_embedding(texts)
    want = torch_minilm.sentence_embedding(texts)
    assert got.shape == want.shape == (len(texts), 384)
    assert float(np.abs(got - want).max()) < 1e-5
    assert np.allclose(np.linalg.norm(got, axis=1), 1.0, atol=1e-6)
    # One query at a time (one BLAS thread) is the same as in a batch.
    assert np.allclose(npencoder.sentence_embedding(texts[:1])[0], got[0], atol=1e-6)


class _TorchEncoder:
    """The torch MiniLM behind the grounding encoder's interface."""

    def __init__(self) -> None:
        self._cache: dict[str, Any] = {}

    def encode(self, texts: list[str]) -> Any:
        missing = sorted({t for t in texts if t not in self._cache})
        if missing:
            for t, v in zip(missing, torch_minilm.sentence_embedding(missing), strict=True):
                self._cache[t] = v
        if not texts:
            return np.zeros((0, 384), np.float32)
        return np.stack([self._cache[t] for t in texts])


def _answers(resolver: Resolver, expressions: list[str]) -> list[Any]:
    out: list[Any] = []
    for e in expressions:
        try:
            out.append(resolver.ground(e).to_dict())
        except NavChatError as err:
            out.append((err.code, err.message))
    return out


@pytest.mark.slow
def test_grounding_with_numpy_equals_grounding_with_torch(
    liechtenstein: HierarchicalMap,
) -> None:
    cases = [c.text for c in perturbed_names(liechtenstein)]
    expressions = [*cases, "the cathedral", "a school in Vaduz", "the castle", "the bridge"]
    expressions += [t for t in _commands() if len(t) < 40][:150]
    numpy_side = Resolver(liechtenstein)  # the shared numpy encoder
    torch_side = Resolver(liechtenstein, encoder=_TorchEncoder())  # type: ignore[arg-type]
    assert _answers(numpy_side, expressions) == _answers(torch_side, expressions)
