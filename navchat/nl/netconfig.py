"""The translation network's hyper-parameters, shared by its torch and numpy forms.

Torch-free, so the numpy run time (:mod:`navchat.nl.npnet`) and the torch
model (:mod:`navchat.nl.model`, for training) read one definition.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from navchat.nl.lifting import MAX_MENTIONS, VOCAB

__all__ = ["TAGS", "ModelConfig", "tensor_shapes"]

TAGS = ("O", "B", "I")


@dataclass(frozen=True)
class ModelConfig:
    """Hyper-parameters saved beside the weights (``config.json``)."""

    encoder: str = "minilm"  # or "scratch"
    d_in: int = 384
    d_model: int = 256
    heads: int = 4
    dec_layers: int = 2
    mem_layers: int = 2
    ff: int = 512
    tag_hidden: int = 128
    max_len: int = 48
    scratch_vocab: int = 30522
    scratch_layers: int = 2
    dropout: float = 0.1
    # Decoder memory from a second encoder pass over the lifted utterance
    # (places replaced by stand-in words) rather than from the first pass.
    lifted_pass: bool = False

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return asdict(self)


def tensor_shapes(cfg: ModelConfig) -> dict[str, tuple[int, ...]]:
    """Name and shape of every tensor of a model with ``cfg`` (``NLModel``'s state dict).

    The numpy run time checks a checkpoint against it at load, as
    ``load_state_dict`` does; ``tests/test_nl_numpy.py`` holds it equal to the
    torch model's.
    """
    d, h, v = cfg.d_model, cfg.tag_hidden, len(VOCAB)
    out: dict[str, tuple[int, ...]] = {}

    def dense(name: str, d_out: int, d_in: int) -> None:
        out[f"{name}.weight"], out[f"{name}.bias"] = (d_out, d_in), (d_out,)

    def layer(name: str, width: int, attns: tuple[str, ...], norms: int) -> None:
        for a in attns:
            out[f"{name}.{a}.in_proj_weight"] = (3 * width, width)
            out[f"{name}.{a}.in_proj_bias"] = (3 * width,)
            dense(f"{name}.{a}.out_proj", width, width)
        dense(f"{name}.linear1", cfg.ff, width)
        dense(f"{name}.linear2", width, cfg.ff)
        for i in range(1, norms + 1):
            out[f"{name}.norm{i}.weight"] = out[f"{name}.norm{i}.bias"] = (width,)

    if cfg.encoder == "scratch":
        out["scratch.emb.weight"] = (cfg.scratch_vocab, cfg.d_in)
        out["scratch.pos.weight"] = (128, cfg.d_in)
        for i in range(cfg.scratch_layers):
            layer(f"scratch.layers.layers.{i}", cfg.d_in, ("self_attn",), 2)
    for s in ("", "_reverse"):
        out[f"gru.weight_ih_l0{s}"], out[f"gru.weight_hh_l0{s}"] = (3 * h, cfg.d_in), (3 * h, h)
        out[f"gru.bias_ih_l0{s}"] = out[f"gru.bias_hh_l0{s}"] = (3 * h,)
    dense("tag_out", len(TAGS), 2 * h)
    dense("proj", d, cfg.d_in)
    out["place.weight"] = (MAX_MENTIONS + 1, d)
    dense("span_proj", d, cfg.d_in)
    out["mpos.weight"] = (128, d)
    for i in range(cfg.mem_layers):
        layer(f"mem.layers.{i}", d, ("self_attn",), 2)
    out["tok.weight"], out["tpos.weight"] = (v, d), (cfg.max_len + 2, d)
    for i in range(cfg.dec_layers):
        layer(f"dec.layers.{i}", d, ("self_attn", "multihead_attn"), 3)
    dense("out", v, d)
    for name in ("ptr_q", "ptr_k", "slot_in"):
        dense(name, d, d)
    return out
