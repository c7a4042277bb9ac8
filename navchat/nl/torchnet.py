"""The torch model behind the numpy network's interface: the reference the run time is checked on.

:class:`TorchNet` offers what :class:`navchat.nl.npnet.NumpyNet` offers
(encode, tag, memory, decoder steps, all in and out as numpy arrays), computed
by the training model :class:`navchat.nl.model.NLModel` and the torch MiniLM;
its steps read the whole prefix with ``NLModel.decode_logits`` (the training
form, no cache). ``Translator.load(backend="torch")`` reads with it, so the
tests compare the two backends' probabilities, n-best and readings. The run
time never imports this module.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from numpy.typing import NDArray

from navchat.minilm.encoder import load_minilm
from navchat.nl.model import NLModel
from navchat.nl.netconfig import ModelConfig

__all__ = ["TorchNet", "TorchSteps"]

Array = NDArray[Any]


class _Memory:
    def __init__(self, mem: torch.Tensor, pad: torch.Tensor, slots: torch.Tensor) -> None:
        self.mem, self.pad, self.slots = mem, pad, slots


class TorchNet:
    """``NLModel`` (eval mode) with numpy inputs and outputs.

    Parameters
    ----------
    cfg : ModelConfig
        The hyper-parameters of ``config.json``.
    weights : dict of str to ndarray
        The tensors of ``model.safetensors``.

    Raises
    ------
    RuntimeError
        When the tensors do not fit the model.
    """

    def __init__(self, cfg: ModelConfig, weights: dict[str, Array]) -> None:
        self.cfg = cfg
        self.model = NLModel(cfg)
        self.model.load_state_dict({k: torch.from_numpy(v.copy()) for k, v in weights.items()})
        self.model.eval()
        self.minilm = load_minilm()[1] if cfg.encoder != "scratch" else None

    def encode(self, ids: NDArray[np.int64], mask: NDArray[np.int64]) -> Array:
        """Encoder states ``(L, d_in)`` of one utterance's word-piece ids ``(L,)``."""
        with torch.inference_mode():
            t_ids, t_mask = torch.from_numpy(ids)[None], torch.from_numpy(mask)[None]
            feats = None if self.minilm is None else self.minilm(t_ids, t_mask)
            h = self.model.encode(feats, t_ids, torch.zeros_like(t_ids, dtype=torch.bool))
            return h[0].numpy()

    def tag_logits(self, h: Array) -> Array:
        """B/I/O logits ``(L, 3)``."""
        with torch.inference_mode():
            return self.model.tag_logits(torch.from_numpy(h)[None])[0].numpy()

    def memory(self, h: Array, mention: NDArray[np.int64], keep: NDArray[np.bool_]) -> _Memory:
        """``NLModel.memory`` of one utterance."""
        with torch.inference_mode():
            args = (torch.from_numpy(x)[None] for x in (h, mention, keep))
            return _Memory(*self.model.memory(*args))

    def steps(self, memory: _Memory) -> TorchSteps:
        """A fresh decoder of the utterance."""
        return TorchSteps(self.model, memory)


class TorchSteps:
    """Next-token logits of a batch of prefixes, each step reading the whole prefix."""

    def __init__(self, model: NLModel, memory: _Memory) -> None:
        self.model = model
        self.memory = memory
        self.prefixes: list[list[int]] = [[]]

    def reorder(self, rows: list[int]) -> None:
        """Keep (and repeat) the prefixes ``rows``, in that order."""
        self.prefixes = [list(self.prefixes[r]) for r in rows]

    def step(self, tokens: list[int]) -> Array:
        """Feed one token per prefix; the next-token logits ``(B, V)``."""
        for prefix, token in zip(self.prefixes, tokens, strict=True):
            prefix.append(token)
        b = len(self.prefixes)
        m = self.memory
        with torch.inference_mode():
            out = self.model.decode_logits(
                m.mem.expand(b, -1, -1), m.pad.expand(b, -1), m.slots.expand(b, -1, -1),
                torch.tensor(self.prefixes),
            )  # fmt: skip
            return out[:, -1].numpy()
