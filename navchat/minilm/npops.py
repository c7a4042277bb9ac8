"""Numpy forms of the torch layers the encoders and the translator run, float32 throughout.

Shared by the numpy MiniLM (:mod:`navchat.minilm.npencoder`) and the numpy
translation network (:mod:`navchat.nl.npnet`), so torch is needed only to
train. Each function computes what its torch namesake computes in eval mode
(``F.linear``, ``F.layer_norm``, the exact GELU, ``nn.MultiheadAttention``'s
scaled dot-product attention), equal to float rounding.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "F32",
    "attention",
    "blas_threads",
    "gelu",
    "layer_norm",
    "linear",
    "log_softmax",
    "relu",
]

F32 = np.float32
Array = NDArray[Any]
# Abramowitz & Stegun 7.1.26: |error| < 1.5e-7, below float32's resolution near 1.
_P = 0.3275911
_A = (0.254829592, -0.284496736, 1.421413741, -1.453152027, 1.061405429)


def _erf(x: Array) -> Array:
    z = np.abs(x)
    t = F32(1.0) / (F32(1.0) + F32(_P) * z)
    a0, a1, a2, a3, a4 = (F32(a) for a in _A)
    poly = t * (a0 + t * (a1 + t * (a2 + t * (a3 + t * a4))))
    return np.asarray(np.sign(x) * (F32(1.0) - poly * np.exp(-z * z)), dtype=F32)


def gelu(x: Array) -> Array:
    """The exact (erf) GELU, BERT's ``"gelu"``."""
    return np.asarray(0.5 * x * (1.0 + _erf(x / np.sqrt(2.0).astype(F32))), dtype=F32)


def relu(x: Array) -> Array:
    """``max(x, 0)``."""
    return np.maximum(x, F32(0.0))


def layer_norm(x: Array, w: Array, b: Array, eps: float) -> Array:
    """LayerNorm over the last axis."""
    mu = x.mean(-1, keepdims=True)
    var = np.square(x - mu).mean(-1, keepdims=True)
    return np.asarray((x - mu) / np.sqrt(var + F32(eps)) * w + b, dtype=F32)


def linear(x: Array, w: Array, b: Array | None = None) -> Array:
    """``x @ w.T + b`` over the last axis of ``x`` (any leading shape)."""
    # One 2-D product for the whole batch: a stack of small ones is far slower.
    flat = x.reshape(-1, x.shape[-1]) @ w.T
    if b is not None:
        flat += b
    return np.asarray(flat.reshape(*x.shape[:-1], w.shape[0]), dtype=F32)


def log_softmax(x: Array) -> Array:
    """Log-softmax over the last axis (``-inf`` entries stay ``-inf``)."""
    top = np.max(x, -1, keepdims=True)
    shifted = x - np.where(np.isfinite(top), top, 0.0)
    return np.asarray(shifted - np.log(np.exp(shifted).sum(-1, keepdims=True)))


def attention(q: Array, k: Array, v: Array, heads: int, keep: Array | None = None) -> Array:
    """Multi-head scaled dot-product attention of ``q`` ``(..., n, d)`` over ``k``, ``v``.

    ``k`` and ``v`` are ``(..., m, d)``, their leading axes broadcast against
    ``q``'s; ``keep`` ``(..., m)`` is False at keys never attended to
    (padding). The heads are the ``heads`` equal slices of ``d``; the result
    is ``(..., n, d)``, the heads side by side again.
    """
    d = q.shape[-1]

    def split(t: Array) -> Array:
        return t.reshape(*t.shape[:-1], heads, d // heads).swapaxes(-2, -3)

    scores = (split(q) @ split(k).swapaxes(-1, -2)) * F32(1.0 / np.sqrt(d // heads))
    if keep is not None:
        scores = np.where(keep[..., None, None, :], scores, F32(-np.inf))
    scores = np.exp(scores - scores.max(-1, keepdims=True))
    out = ((scores / scores.sum(-1, keepdims=True)) @ split(v)).swapaxes(-2, -3)
    return np.asarray(out.reshape(*out.shape[:-2], d), dtype=F32)


@cache
def _controller() -> Any:
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


@contextmanager
def blas_threads(n: int | None) -> Iterator[None]:
    """Run the block with at most ``n`` BLAS threads (``None``: as many as BLAS likes).

    A small job (a query, an utterance) runs on one: on a busy 2-core machine
    more threads spin on each other (18 ms on one against 450 ms of CPU on
    all). The controller is made once per process: ``threadpool_limits``
    looks up the loaded libraries anew on every call (3 ms a call, measured).
    """
    if n is None:
        yield
        return
    with _controller().limit(limits=n, user_api="blas"):
        yield
