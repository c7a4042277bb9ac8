"""N-best constrained decoding: a beam over the grammar-allowed formulas.

Greedy decoding returns one reading and no sense of how sure it is. Here the
decoder keeps the ``width`` most probable prefixes at every step (each one a
row of a batch, so a step costs about what one greedy step costs), with the
decoding grammar applied to every row: every finished candidate is a
well-formed formula over every mention. A candidate's score is its
log-probability under the grammar-constrained distribution (at each step the
softmax over the tokens the grammar allows), so the scores of different
candidates compare. The cached keys and values are those of
:class:`navchat.nl.decode.IncrementalDecoder`, batched.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import Tensor
from torch.nn import functional as F  # noqa: N812

from navchat.nl.decode import cross_memory
from navchat.nl.lifting import EOS, VOCAB, Grammar
from navchat.nl.model import NLModel

__all__ = ["RANGE", "Candidate", "beam_decode"]

_TOK = {t: i for i, t in enumerate(VOCAB)}
RANGE = 4.0  # natural-log range kept below the best finished candidate (a factor of ~55)


@dataclass(frozen=True)
class Candidate:
    """One decoded formula: prefix tokens over mentions and its log-probability."""

    tokens: tuple[str, ...]
    logp: float


class _Batch:
    """The decoder's cached state for ``B`` prefixes of one utterance."""

    def __init__(self, model: NLModel, mem: Tensor, mem_pad: Tensor, slots: Tensor) -> None:
        self.model = model
        self.layers = list(model.dec.layers)
        self.h = self.layers[0].self_attn.num_heads
        self.slots = slots[0]
        self.cross = [(k[None], v[None]) for k, v in cross_memory(self.layers, mem[0], self.h)]
        self.mem_mask = ~mem_pad[0][None, None, None, :]  # True where attended
        self.keys: list[Tensor | None] = [None] * len(self.layers)
        self.values: list[Tensor | None] = [None] * len(self.layers)
        self.ptr_k = model.ptr_k(self.slots)
        self.absent = self.slots.abs().sum(-1) == 0
        self.scale = float(self.slots.shape[-1]) ** -0.5
        self.t = 0

    def reorder(self, rows: list[int]) -> None:
        """Keep (and repeat) the cached rows ``rows``, in that order."""
        idx = torch.tensor(rows)
        self.keys = [None if k is None else k[idx] for k in self.keys]
        self.values = [None if v is None else v[idx] for v in self.values]

    def step(self, tokens: list[int]) -> Tensor:
        """Feed one token per row; the next-token logits ``(B, V)``."""
        m = self.model
        tok = torch.tensor(tokens)
        x = m.tok.weight[tok] + m.tpos.weight[self.t]
        is_mention = tok >= m.first_mention
        slot = self.slots[(tok - m.first_mention).clamp(0, self.slots.shape[0] - 1)]
        x = x + m.slot_in(slot) * is_mention[:, None]
        b = x.shape[0]
        for i, (layer, (ck, cv)) in enumerate(zip(self.layers, self.cross, strict=True)):
            sa = layer.self_attn
            q, k, v = F.linear(x, sa.in_proj_weight, sa.in_proj_bias).chunk(3, dim=-1)
            q, k, v = (z.view(b, self.h, 1, -1) for z in (q, k, v))
            prev_k, prev_v = self.keys[i], self.values[i]
            keys = k if prev_k is None else torch.cat([prev_k, k], 2)
            values = v if prev_v is None else torch.cat([prev_v, v], 2)
            self.keys[i], self.values[i] = keys, values
            att = F.scaled_dot_product_attention(q, keys, values).reshape(b, -1)
            x = layer.norm1(x + sa.out_proj(att))
            ca = layer.multihead_attn
            d = x.shape[-1]
            q = F.linear(x, ca.in_proj_weight[:d], ca.in_proj_bias[:d]).view(b, self.h, 1, -1)
            att = F.scaled_dot_product_attention(
                q, ck.expand(b, -1, -1, -1), cv.expand(b, -1, -1, -1), attn_mask=self.mem_mask
            ).reshape(b, -1)
            x = layer.norm2(x + ca.out_proj(att))
            x = layer.norm3(x + layer.linear2(layer.activation(layer.linear1(x))))
        self.t += 1
        logits = m.out(x)
        ptr = (m.ptr_q(x) @ self.ptr_k.T) * self.scale
        ptr = ptr.masked_fill(self.absent[None], -1e4)
        return torch.cat([logits[:, : m.first_mention], ptr], dim=-1)


def beam_decode(
    model: NLModel, mem: Tensor, mem_pad: Tensor, slots: Tensor, n: int, width: int = 5
) -> list[Candidate]:
    """The ``width`` most probable grammar-allowed formulas, best first.

    Parameters
    ----------
    model : NLModel
        The trained model, in eval mode.
    mem, mem_pad, slots : Tensor
        :meth:`NLModel.memory`'s outputs for a batch of one.
    n : int
        Number of mentions (every candidate uses each of them).
    width : int
        Prefixes kept per step, and candidates returned at most.
    """
    batch = _Batch(model, mem, mem_pad, slots)
    alive: list[tuple[list[str], float, Grammar]] = [([], 0.0, Grammar(n, model.cfg.max_len))]
    logits = batch.step([_TOK["<s>"]])
    done: list[Candidate] = []
    v = logits.shape[-1]
    while alive:
        # Grammar-constrained log-probabilities of every row at once.
        allowed = [[t for t in g.allowed() if t != EOS] for _, _, g in alive]
        mask = torch.full((len(alive), v), float("-inf"))
        for row, toks in enumerate(allowed):
            mask[row, [_TOK[t] for t in toks]] = 0.0
        scores = torch.log_softmax(logits + mask, -1)
        scores += torch.tensor([lp for _, lp, _ in alive])[:, None]
        k = min(2 * width, int(torch.isfinite(scores).sum()))
        top = torch.topk(scores.flatten(), k)
        rows: list[int] = []
        nxt: list[tuple[list[str], float, Grammar]] = []
        for score, flat in zip(top.values.tolist(), top.indices.tolist(), strict=True):
            if score <= _floor(done, width):
                break  # scores only fall: nothing left can enter the n-best
            row, token = divmod(flat, v)
            tokens, _, grammar = alive[row]
            g = _clone(grammar)
            g.push(VOCAB[token])
            if g.done():
                done.append(Candidate((*tokens, VOCAB[token]), score))
                done.sort(key=lambda c: -c.logp)
                del done[width:]
            elif len(nxt) < width:
                rows.append(row)
                nxt.append(([*tokens, VOCAB[token]], score, g))
        if not nxt:
            break
        batch.reorder(rows)
        alive = nxt
        logits = batch.step([_TOK[t[-1]] for t, _, _ in nxt])
    return done


def _floor(done: list[Candidate], width: int) -> float:
    """The score a prefix must beat to matter.

    It must be able to enter the n-best, and be within a factor of
    :data:`RANGE` of the best finished candidate: a reading fifty times less
    probable than another can never make the choice between them a close call.
    """
    worst = done[-1].logp if len(done) >= width else float("-inf")
    return max(worst, done[0].logp - RANGE) if done else worst


def _clone(g: Grammar) -> Grammar:
    return Grammar(g.n, g.max_len, g.need, g.length, set(g.used))
