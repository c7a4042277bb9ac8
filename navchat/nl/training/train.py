"""Training the translation model: data, cached encoder features, loop, saving.

``train(out)`` builds the training rows (generated commands, Lang2LTL rows
with names filled in, and commands that name no place), encodes them once
with the frozen MiniLM (its features are cached in memory, so each epoch only
runs the small heads), trains tagger and decoder jointly and writes
``model.safetensors`` and ``config.json`` to ``out``.
"""

from __future__ import annotations

import json
import math
import random
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import torch
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn
from safetensors.torch import save_file
from torch import Tensor

from navchat.ltl.formula import parse
from navchat.minilm.encoder import Encoded as MiniLMEncoded
from navchat.nl.features import MAX_PIECES, bio_labels, lift_text, mention_ids, mention_numbers
from navchat.nl.lifting import VOCAB, to_tokens
from navchat.nl.model import ModelConfig, NLModel, load_minilm
from navchat.nl.training.datagen import Example, generate, no_place_utterances
from navchat.nl.training.datasets import lang2ltl

__all__ = ["Encoded", "TrainSettings", "encode_examples", "train", "training_rows"]

_TOK = {t: i for i, t in enumerate(VOCAB)}


@dataclass(frozen=True)
class TrainSettings:
    """What to train on and for how long."""

    generated: int = 20000
    lang2ltl_copies: int = 2
    epochs: int = 8
    batch: int = 64
    lr: float = 1e-3
    seed: int = 0
    model: ModelConfig = field(default_factory=lambda: ModelConfig(lifted_pass=True))

    @classmethod
    def smoke(cls) -> TrainSettings:
        """A tiny run for tests and CI (well under a minute)."""
        small = ModelConfig(
            d_model=64, heads=2, ff=128, tag_hidden=32, dec_layers=1, lifted_pass=True
        )
        return cls(generated=300, lang2ltl_copies=0, epochs=2, batch=32, model=small)


@dataclass
class Encoded:
    """One example ready for the network (word pieces, features, labels, target)."""

    ids: np.ndarray
    feats: np.ndarray | None
    tags: np.ndarray
    mention: np.ndarray
    keep: np.ndarray
    target: np.ndarray | None
    dec_ids: np.ndarray | None = None  # the decoder's input when it reads the lifted text
    dec_feats: np.ndarray | None = None


def training_rows(settings: TrainSettings) -> list[Example]:
    """The training rows: generated, Lang2LTL, and no-place negatives."""
    rows = generate("train", settings.generated, settings.seed)
    # The same seed keeps Lang2LTL's train/val split and the held-out names fixed.
    rows += lang2ltl("train", settings.seed, copies=settings.lang2ltl_copies)
    for text in no_place_utterances():
        rows.append(Example(text, (), "", "no_place", "negative"))
    return rows


def _pieces(texts: list[str], with_feats: bool) -> tuple[MiniLMEncoded, Tensor | None]:
    tok, enc = load_minilm()
    batch = tok.encode(texts, max_length=MAX_PIECES)
    feats = None
    if with_feats:
        with torch.inference_mode():
            feats = enc(batch.input_ids, batch.attention_mask)
    return batch, feats


def encode_examples(
    rows: Sequence[Example],
    with_feats: bool = True,
    progress: Progress | None = None,
    lifted_pass: bool = False,
) -> list[Encoded]:
    """Tokenise ``rows`` (and run MiniLM over them when ``with_feats``).

    With ``lifted_pass`` the lifted utterances (places replaced by stand-in
    words) are encoded too, as the decoder's input.
    """
    out: list[Encoded] = []
    task = progress.add_task("encoding with MiniLM", total=len(rows), info="") if progress else None
    for start in range(0, len(rows), 128):
        chunk = rows[start : start + 128]
        batch, feats = _pieces([r.utterance for r in chunk], with_feats)
        numbers = [mention_numbers(r.utterance, r.spans) for r in chunk]
        lifted = [lift_text(r.utterance, r.spans, n) for r, n in zip(chunk, numbers, strict=True)]
        if lifted_pass:
            batch2, feats2 = _pieces([t for t, _ in lifted], with_feats)
        for j, r in enumerate(chunk):
            n = int(batch.attention_mask[j].sum())
            offs = batch.offsets[j][:n]
            ment, keep = mention_ids(offs, r.spans, numbers[j])
            dec_ids = dec_feats = None
            if lifted_pass:
                n2 = int(batch2.attention_mask[j].sum())
                offs2 = batch2.offsets[j][:n2]
                ment, keep = mention_ids(offs2, lifted[j][1], numbers[j])
                dec_ids = batch2.input_ids[j][:n2].numpy().astype(np.int64)
                if feats2 is not None:
                    dec_feats = feats2[j, :n2].numpy().astype(np.float16)
            target = None
            if r.target:
                toks = [_TOK["<s>"], *(_TOK[t] for t in to_tokens(parse(r.target))), _TOK["</s>"]]
                target = np.array(toks, dtype=np.int64)
            out.append(
                Encoded(
                    ids=batch.input_ids[j][:n].numpy().astype(np.int64),
                    feats=None if feats is None else feats[j, :n].numpy().astype(np.float16),
                    tags=bio_labels(offs, r.spans),
                    mention=ment,
                    keep=keep,
                    target=target,
                    dec_ids=dec_ids,
                    dec_feats=dec_feats,
                )
            )
        if progress is not None and task is not None:
            progress.advance(task, len(chunk))
    return out


def _pad(arrays: Sequence[np.ndarray], fill: float, dtype: torch.dtype) -> Tensor:
    length = max(len(a) for a in arrays)
    shape = (len(arrays), length, *arrays[0].shape[1:])
    out = torch.full(shape, fill, dtype=dtype)
    for i, a in enumerate(arrays):
        out[i, : len(a)] = torch.from_numpy(a.astype(np.float32) if a.dtype == np.float16 else a)
    return out


def _collate(items: Sequence[Encoded], d_in: int) -> dict[str, Tensor]:
    lens = torch.tensor([len(e.ids) for e in items])
    out = {
        "ids": _pad([e.ids for e in items], 0, torch.long),
        "tags": _pad([e.tags for e in items], -100, torch.long),
    }
    out["pad"] = torch.arange(out["ids"].shape[1])[None] >= lens[:, None]
    if items[0].feats is not None:
        out["feats"] = _pad([e.feats for e in items if e.feats is not None], 0.0, torch.float32)
    dec = [e for e in items if e.target is not None]
    out["has_tgt"] = torch.tensor([e.target is not None for e in items])
    if dec:
        out["tgt"] = _pad([e.target for e in dec if e.target is not None], 0, torch.long)
        out["ment"] = _pad([e.mention for e in dec], 0, torch.long)
        out["keep"] = _pad([e.keep for e in dec], False, torch.bool)
        if dec[0].dec_ids is not None:
            out["dec_ids"] = _pad([e.dec_ids for e in dec if e.dec_ids is not None], 0, torch.long)
            if dec[0].dec_feats is not None:
                feats = [e.dec_feats for e in dec if e.dec_feats is not None]
                out["dec_feats"] = _pad(feats, 0.0, torch.float32)
    return out


def _loss(model: NLModel, b: dict[str, Tensor]) -> Tensor:
    h = model.encode(b.get("feats"), b["ids"], b["pad"])
    tag_loss = torch.nn.functional.cross_entropy(
        model.tag_logits(h).flatten(0, 1), b["tags"].flatten(), ignore_index=-100
    )
    if "tgt" not in b:
        return tag_loss
    if "dec_ids" in b:
        h = model.encode(b.get("dec_feats"), b["dec_ids"], ~b["keep"])
    else:
        h = h[b["has_tgt"]]
    mem, mem_pad, slots = model.memory(h, b["ment"], b["keep"])
    tgt = b["tgt"]
    logits = model.decode_logits(mem, mem_pad, slots, tgt[:, :-1])
    gold = tgt[:, 1:].masked_fill(tgt[:, 1:] == 0, -100)
    dec_loss = torch.nn.functional.cross_entropy(
        logits.flatten(0, 1), gold.flatten(), ignore_index=-100
    )
    return tag_loss + dec_loss


def progress_bar() -> Progress:
    """The rich progress bar of long NL work (on stderr)."""
    from rich.console import Console

    return Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total}"),
        TextColumn("{task.fields[info]}"),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=Console(stderr=True),
    )


def train(out: str | Path, settings: TrainSettings | None = None) -> dict[str, Any]:
    """Train and save a model to ``out``; returns the summary written to ``config.json``."""
    settings = settings or TrainSettings()
    torch.manual_seed(settings.seed)
    # One thread: the machine is shared, and measured faster than two under load.
    torch.set_num_threads(1)
    rng = random.Random(settings.seed)
    t0 = time.perf_counter()
    cfg = settings.model
    if cfg.encoder == "scratch" and cfg.d_in == 384:
        cfg = replace(cfg, d_in=256)
    rows = training_rows(settings)
    with progress_bar() as prog:
        enc = encode_examples(
            rows, cfg.encoder == "minilm", progress=prog, lifted_pass=cfg.lifted_pass
        )
        model = NLModel(cfg)
        opt = torch.optim.AdamW(model.parameters(), lr=settings.lr, weight_decay=0.01)
        steps = settings.epochs * math.ceil(len(enc) / settings.batch)
        warm = max(1, min(200, steps // 10))
        sched = torch.optim.lr_scheduler.LambdaLR(
            opt,
            lambda s: (
                min(1.0, (s + 1) / warm)
                * max(0.05, 0.5 * (1 + math.cos(math.pi * min(1.0, s / steps))))
            ),
        )
        task = prog.add_task("training", total=steps, info="")
        model.train()
        order = list(range(len(enc)))
        avg = 0.0
        for epoch in range(settings.epochs):
            rng.shuffle(order)
            for start in range(0, len(order), settings.batch):
                b = _collate([enc[i] for i in order[start : start + settings.batch]], cfg.d_in)
                loss = _loss(model, b)
                opt.zero_grad()
                loss.backward()
                torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
                opt.step()
                sched.step()
                value = float(loss.detach())
                avg = 0.98 * avg + 0.02 * value if avg else value
                prog.update(task, advance=1, info=f"epoch {epoch + 1} loss {avg:.4f}")
    model.eval()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    state = {k: v.detach().contiguous() for k, v in model.state_dict().items()}
    save_file(state, str(out / "model.safetensors"))
    summary = {
        "format": "navchat-nl/1",
        "model": cfg.to_dict(),
        "vocab": list(VOCAB),
        "training": {
            "rows": len(rows),
            "generated": settings.generated,
            "lang2ltl_copies": settings.lang2ltl_copies,
            "epochs": settings.epochs,
            "batch": settings.batch,
            "lr": settings.lr,
            "seed": settings.seed,
            "seconds": round(time.perf_counter() - t0, 1),
            "parameters": sum(p.numel() for p in model.parameters()),
        },
    }
    (out / "config.json").write_text(json.dumps(summary, indent=2) + "\n", "utf-8")
    return summary
