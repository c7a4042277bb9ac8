"""Incremental greedy decoding with cached keys and values.

:meth:`navchat.nl.model.NLModel.decode_logits` reads the whole prefix at every
step (the training form). At inference a step only needs the newest position:
the decoder is causal, so the self-attention keys and values of earlier
positions never change, and the memory's cross-attention keys and values are
the same at every step. :class:`IncrementalDecoder` caches both and computes
one position per step, with the weights of the trained
``nn.TransformerDecoder`` (post-norm layers, ReLU, eval mode), giving the same
logits to float rounding (``tests/test_nl_decode.py``).
"""

from __future__ import annotations

from typing import Any

import torch
from torch import Tensor
from torch.nn import functional as F  # noqa: N812

from navchat.nl.model import NLModel

__all__ = ["IncrementalDecoder"]


def _heads(x: Tensor, n: int) -> Tensor:
    """``(T, d)`` → ``(n, T, d / n)``."""
    return x.view(x.shape[0], n, -1).transpose(0, 1)


def cross_memory(layers: list[Any], mem: Tensor, n_heads: int) -> list[tuple[Tensor, Tensor]]:
    """Each decoder layer's cross-attention keys and values of ``mem`` (``(T, d)``), per head.

    They depend on the utterance only, so they are computed once per utterance.
    """
    out = []
    for layer in layers:
        w, b = layer.multihead_attn.in_proj_weight, layer.multihead_attn.in_proj_bias
        d = w.shape[1]
        k = F.linear(mem, w[d : 2 * d], b[d : 2 * d])
        v = F.linear(mem, w[2 * d :], b[2 * d :])
        out.append((_heads(k, n_heads), _heads(v, n_heads)))
    return out


class IncrementalDecoder:
    """Next-token logits one position at a time, for one utterance.

    Parameters
    ----------
    model : NLModel
        The trained model, in eval mode.
    mem, mem_pad, slots : Tensor
        :meth:`NLModel.memory`'s outputs for a batch of one.
    """

    def __init__(self, model: NLModel, mem: Tensor, mem_pad: Tensor, slots: Tensor) -> None:
        self.model = model
        self.layers = list(model.dec.layers)
        self.n_heads = self.layers[0].self_attn.num_heads
        self.slots = slots[0]
        self.cross = cross_memory(self.layers, mem[0], self.n_heads)
        self.mem_mask = mem_pad[0][None, None, :]  # True at padding
        self.self_kv: list[tuple[list[Tensor], list[Tensor]]] = [([], []) for _ in self.layers]
        self.ptr_k = model.ptr_k(self.slots)
        self.absent = self.slots.abs().sum(-1) == 0
        self.scale = float(self.slots.shape[-1]) ** -0.5
        self.t = 0

    def _embed(self, token: int) -> Tensor:
        m = self.model
        x = m.tok.weight[token] + m.tpos.weight[self.t]
        if token >= m.first_mention:
            x = x + m.slot_in(self.slots[token - m.first_mention])
        return x[None]  # (1, d)

    def _attend(self, q: Tensor, k: Tensor, v: Tensor, mask: Tensor | None) -> Tensor:
        out = F.scaled_dot_product_attention(
            _heads(q, self.n_heads)[None], k[None], v[None],
            attn_mask=None if mask is None else ~mask,
        )  # fmt: skip
        return out[0].transpose(0, 1).reshape(1, -1)

    def step(self, token: int) -> Tensor:
        """Feed ``token`` at the next position; the logits ``(V,)`` for the one after it."""
        x = self._embed(token)
        for layer, (ck, cv), (keys, values) in zip(
            self.layers, self.cross, self.self_kv, strict=True
        ):
            sa = layer.self_attn
            q, k, v = F.linear(x, sa.in_proj_weight, sa.in_proj_bias).chunk(3, dim=-1)
            keys.append(_heads(k, self.n_heads))
            values.append(_heads(v, self.n_heads))
            h = self._attend(q, torch.cat(keys, 1), torch.cat(values, 1), None)
            x = layer.norm1(x + sa.out_proj(h))
            ca = layer.multihead_attn
            d = x.shape[-1]
            q = F.linear(x, ca.in_proj_weight[:d], ca.in_proj_bias[:d])
            h = self._attend(q, ck, cv, self.mem_mask)
            x = layer.norm2(x + ca.out_proj(h))
            x = layer.norm3(x + layer.linear2(layer.activation(layer.linear1(x))))
        self.t += 1
        m = self.model
        logits = m.out(x)[0]
        ptr = (m.ptr_q(x)[0] @ self.ptr_k.T) * self.scale
        ptr = ptr.masked_fill(self.absent, -1e4)
        return torch.cat([logits[: m.first_mention], ptr])
