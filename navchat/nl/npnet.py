"""The translation network in numpy: what :class:`navchat.nl.model.NLModel` computes in eval mode.

The run time reads ``model.safetensors`` with ``safetensors.numpy`` and runs
the same layers as the torch model, so translating never imports torch (a
second per process); torch trains the model. Layer by layer:

* the encoding: the numpy MiniLM (:mod:`navchat.minilm.npencoder`, shared
  with grounding), or the scratch encoder (pre-norm transformer layers);
* the BiGRU tagger and its B/I/O head;
* the placeholder memory and its post-norm transformer layers;
* the decoder (:class:`NumpySteps`): post-norm transformer decoder layers,
  one position per step with cached keys and values, for a batch of prefixes.

Its probabilities equal the torch model's to float rounding
(``tests/test_nl_numpy.py``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from navchat.minilm.npops import F32, attention, layer_norm, linear, relu
from navchat.nl.lifting import MAX_MENTIONS, VOCAB
from navchat.nl.netconfig import ModelConfig, tensor_shapes

__all__ = ["Memory", "NumpyNet", "NumpySteps"]

Array = NDArray[Any]
_EPS = 1e-5  # nn.LayerNorm's default, used by every transformer layer of the model
_FIRST_MENTION = VOCAB.index("p1")


class Memory:
    """The decoder's view of one utterance: memory states, their keep mask, one slot per mention.

    Attributes
    ----------
    mem : ndarray
        ``(L, d)`` memory states.
    keep : ndarray
        ``(L,)`` bool, False at word pieces the decoder does not attend to.
    slots : ndarray
        ``(MAX_MENTIONS, d)``: each mention's memory state, zero for a mention
        the utterance lacks.
    """

    def __init__(self, mem: Array, keep: Array, slots: Array) -> None:
        self.mem, self.keep, self.slots = mem, keep, slots


class NumpyNet:
    """The trained tagger and decoder over numpy weights (``NLModel``'s tensor names).

    Parameters
    ----------
    cfg : ModelConfig
        The hyper-parameters of ``config.json``.
    weights : dict of str to ndarray
        The float32 tensors of ``model.safetensors``.
    minilm : callable, optional
        The numpy MiniLM (ids, mask → states), for ``cfg.encoder == "minilm"``.

    Raises
    ------
    ValueError
        When a tensor is missing, unexpected or misshapen (as ``load_state_dict``).
    """

    def __init__(self, cfg: ModelConfig, weights: dict[str, Array], minilm: Any = None) -> None:
        self.cfg = cfg
        self.w = {k: np.ascontiguousarray(v, dtype=F32) for k, v in weights.items()}
        self.minilm = minilm
        want = tensor_shapes(cfg)
        got = {k: tuple(v.shape) for k, v in self.w.items()}
        if got != want:
            bad = sorted(k for k in set(want) | set(got) if want.get(k) != got.get(k))
            msg = f"the tensors do not fit the config ({', '.join(bad[:3])})"
            raise ValueError(msg)

    def steps(self, memory: Memory) -> NumpySteps:
        """A fresh decoder of the utterance (no prefix fed yet)."""
        return NumpySteps(self, memory)

    def lin(self, x: Array, name: str) -> Array:
        """The linear layer ``name`` (``name.weight``, ``name.bias``) on ``x``."""
        return linear(x, self.w[f"{name}.weight"], self.w[f"{name}.bias"])

    def norm(self, x: Array, name: str) -> Array:
        """The LayerNorm ``name`` on ``x``."""
        return layer_norm(x, self.w[f"{name}.weight"], self.w[f"{name}.bias"], _EPS)

    def self_attend(self, x: Array, name: str, keep: Array, heads: int) -> Array:
        """``nn.MultiheadAttention`` ``name`` of ``x`` ``(L, d)`` over itself."""
        q, k, v = (self.project(x, name, part) for part in range(3))
        return self.lin(attention(q, k, v, heads, keep), f"{name}.out_proj")

    def project(self, x: Array, name: str, part: int) -> Array:
        """The query (0), key (1) or value (2) projection of attention ``name``."""
        w, b = self.w[f"{name}.in_proj_weight"], self.w[f"{name}.in_proj_bias"]
        d = w.shape[1]
        return linear(x, w[part * d : (part + 1) * d], b[part * d : (part + 1) * d])

    def _encoder_layer(
        self, x: Array, name: str, keep: Array, heads: int, norm_first: bool
    ) -> Array:
        """``nn.TransformerEncoderLayer`` (ReLU) ``name``, post-norm or pre-norm."""

        def ff(y: Array) -> Array:
            return self.lin(relu(self.lin(y, f"{name}.linear1")), f"{name}.linear2")

        if norm_first:
            y = self.norm(x, f"{name}.norm1")
            x = x + self.self_attend(y, f"{name}.self_attn", keep, heads)
            return x + ff(self.norm(x, f"{name}.norm2"))
        x = self.norm(x + self.self_attend(x, f"{name}.self_attn", keep, heads), f"{name}.norm1")
        return self.norm(x + ff(x), f"{name}.norm2")

    def encode(self, ids: NDArray[np.int64], mask: NDArray[np.int64]) -> Array:
        """Encoder states ``(L, d_in)`` of one utterance's word-piece ids ``(L,)``."""
        if self.cfg.encoder != "scratch":
            return np.asarray(self.minilm(ids[None], mask[None])[0], dtype=F32)
        pos = np.minimum(np.arange(len(ids)), 127)
        x = self.w["scratch.emb.weight"][ids] + self.w["scratch.pos.weight"][pos]
        keep = np.ones(len(ids), dtype=bool)
        for i in range(self.cfg.scratch_layers):
            # The scratch encoder has 4 heads whatever cfg.heads says (model.Encoder).
            x = self._encoder_layer(x, f"scratch.layers.layers.{i}", keep, 4, norm_first=True)
        return x

    def tag_logits(self, h: Array) -> Array:
        """B/I/O logits ``(L, 3)`` of encoder states ``(L, d_in)``: the BiGRU, then its head."""
        out = [self._gru(h, ""), self._gru(h[::-1], "_reverse")[::-1]]
        return self.lin(np.concatenate(out, -1), "tag_out")

    def _gru(self, x: Array, suffix: str) -> Array:
        """One direction of ``nn.GRU`` (gates r, z, n in torch's order) over ``x`` ``(L, d)``."""
        w = self.w
        gates_x = linear(x, w[f"gru.weight_ih_l0{suffix}"], w[f"gru.bias_ih_l0{suffix}"])
        w_hh, b_hh = w[f"gru.weight_hh_l0{suffix}"], w[f"gru.bias_hh_l0{suffix}"]
        n_hidden = w_hh.shape[1]
        h = np.zeros(n_hidden, dtype=F32)
        out = np.empty((len(x), n_hidden), dtype=F32)
        for t, gx in enumerate(gates_x):
            gh = w_hh @ h + b_hh
            r, z = _sigmoid(gx[: 2 * n_hidden] + gh[: 2 * n_hidden]).reshape(2, n_hidden)
            n = np.tanh(gx[2 * n_hidden :] + r * gh[2 * n_hidden :])
            h = (F32(1.0) - z) * n + z * h
            out[t] = h
        return out

    def memory(self, h: Array, mention: NDArray[np.int64], keep: NDArray[np.bool_]) -> Memory:
        """The decoder memory of encoder states ``(L, d_in)``, as ``NLModel.memory``.

        ``mention[i]`` is the mention number of word piece ``i`` (0 outside
        places); ``keep[i]`` is False at every word piece of a span but its first.
        """
        w = self.w
        pos = w["mpos.weight"][np.minimum(np.arange(len(h)), 127)]
        ctx = self.lin(h, "proj") + w["place.weight"][0]
        slot = w["place.weight"][mention] + self.lin(h, "span_proj")
        x = np.where((mention > 0)[:, None], slot, ctx) + pos
        for i in range(self.cfg.mem_layers):
            x = self._encoder_layer(x, f"mem.layers.{i}", keep, self.cfg.heads, norm_first=False)
        first = (mention[:, None] == np.arange(1, MAX_MENTIONS + 1)) & keep[:, None]  # (L, M)
        share = first / np.maximum(first.sum(0, keepdims=True), 1.0)
        return Memory(x, keep, np.asarray(share.T.astype(F32) @ x, dtype=F32))


def _sigmoid(x: Array) -> Array:
    return np.asarray(F32(1.0) / (F32(1.0) + np.exp(-x)), dtype=F32)


class NumpySteps:
    """Next-token logits one position at a time, for a batch of prefixes of one utterance.

    The decoder is causal, so earlier positions' self-attention keys and
    values never change, and the memory's cross-attention keys and values are
    the same at every step: both are cached and a step computes only the
    newest position of each row, as ``NLModel.decode_logits``'s last position.

    Parameters
    ----------
    net : NumpyNet
        The network.
    memory : Memory
        :meth:`NumpyNet.memory` of the utterance.
    """

    def __init__(self, net: NumpyNet, memory: Memory) -> None:
        self.net = net
        self.layers = [f"dec.layers.{i}" for i in range(net.cfg.dec_layers)]
        self.slots = memory.slots
        self.keep = memory.keep
        self.cross = [
            (net.project(memory.mem, f"{p}.multihead_attn", 1)[None],
             net.project(memory.mem, f"{p}.multihead_attn", 2)[None])
            for p in self.layers
        ]  # fmt: skip
        self.keys: list[Array] = []
        self.values: list[Array] = []
        self.ptr_k = net.lin(self.slots, "ptr_k")
        self.absent = np.abs(self.slots).sum(-1) == 0
        self.scale = F32(float(self.slots.shape[-1]) ** -0.5)
        self.t = 0

    def reorder(self, rows: list[int]) -> None:
        """Keep (and repeat) the cached rows ``rows``, in that order."""
        self.keys = [k[rows] for k in self.keys]
        self.values = [v[rows] for v in self.values]

    def step(self, tokens: list[int]) -> Array:
        """Feed one token per row; the next-token logits ``(B, V)``."""
        net, w, heads = self.net, self.net.w, self.net.cfg.heads
        tok = np.asarray(tokens)
        x = w["tok.weight"][tok] + w["tpos.weight"][self.t]
        is_mention = tok >= _FIRST_MENTION
        slot = self.slots[np.clip(tok - _FIRST_MENTION, 0, len(self.slots) - 1)]
        x = (x + net.lin(slot, "slot_in") * is_mention[:, None])[:, None]  # (B, 1, d)
        for i, (p, (ck, cv)) in enumerate(zip(self.layers, self.cross, strict=True)):
            sa = f"{p}.self_attn"
            k, v = net.project(x, sa, 1), net.project(x, sa, 2)
            if self.t:
                k = np.concatenate([self.keys[i], k], 1)
                v = np.concatenate([self.values[i], v], 1)
                self.keys[i], self.values[i] = k, v
            else:
                self.keys.append(k)
                self.values.append(v)
            h = attention(net.project(x, sa, 0), k, v, heads)
            x = net.norm(x + net.lin(h, f"{sa}.out_proj"), f"{p}.norm1")
            ca = f"{p}.multihead_attn"
            h = attention(net.project(x, ca, 0), ck, cv, heads, self.keep[None])
            x = net.norm(x + net.lin(h, f"{ca}.out_proj"), f"{p}.norm2")
            ff = net.lin(relu(net.lin(x, f"{p}.linear1")), f"{p}.linear2")
            x = net.norm(x + ff, f"{p}.norm3")
        self.t += 1
        y = x[:, 0]
        logits = net.lin(y, "out")[:, :_FIRST_MENTION]
        ptr = (net.lin(y, "ptr_q") @ self.ptr_k.T) * self.scale
        ptr = np.where(self.absent[None], F32(-1e4), ptr)
        return np.concatenate([logits, ptr], -1)
