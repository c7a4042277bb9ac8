"""Utterance → lifted LTLf and the referring expressions in it.

>>> tr = Translator.load()                                    # doctest: +SKIP
>>> t = tr.translate("go to Boston through the state forest")  # doctest: +SKIP
>>> t.lifted, dict(t.propositions)                             # doctest: +SKIP
('F(b & F(a))', {'a': 'Boston', 'b': 'the state forest'})
"""

from __future__ import annotations

import json
import os
import re
import time
from functools import cache
from pathlib import Path
from typing import Any

import torch
from safetensors.torch import load_file

from navchat.errors import BadInputError, InternalError
from navchat.ltl.formula import parse, substitute, to_str
from navchat.nl.beam import Candidate, beam_decode
from navchat.nl.decode import IncrementalDecoder
from navchat.nl.features import (
    MAX_PIECES,
    lift_text,
    mention_ids,
    mention_numbers,
    spans_from_tags,
)
from navchat.nl.inputs import MAX_CHARS, check_english, check_utterance
from navchat.nl.lifting import EOS, VOCAB, Grammar
from navchat.nl.model import ModelConfig, NLModel, import_minilm_code, load_minilm
from navchat.nl.reading import sure_alone
from navchat.nl.spans import tidy_spans
from navchat.nl.translation import START_EXPRESSION, Proposal, Translation, settle

__all__ = [
    "BEAM",
    "MAX_CHARS",
    "START_EXPRESSION",
    "Proposal",
    "Translation",
    "Translator",
    "check_utterance",
    "default_model_path",
    "default_translator",
    "settle",
]

_TOK = {t: i for i, t in enumerate(VOCAB)}
BEAM = 5  # readings the decoder proposes per utterance
_DEICTIC = {
    "there", "here", "it", "that", "this", "them", "home", "somewhere", "anywhere", "everywhere",
    "that place", "this place", "the place", "there and back", "over there", "it at all times",
}  # fmt: skip


def default_model_path() -> Path:
    """Where the shipped model lives.

    ``$NAVCHAT_NL_MODEL`` when set; else ``navchat/models/nl`` of an installed
    wheel; else ``models/nl`` of the source checkout this package runs from.
    """
    env = os.environ.get("NAVCHAT_NL_MODEL")
    if env:
        return Path(env)
    package = Path(__file__).resolve().parents[1]
    installed = package / "models" / "nl"
    return installed if installed.is_dir() else package.parent / "models" / "nl"


class Translator:
    """The trained translation model; load once, translate many."""

    def __init__(self, model: NLModel, config: dict[str, Any], path: Path) -> None:
        self.model = model.eval()
        self.config = config
        self.path = path
        self.tokenizer, self.encoder = load_minilm()
        self.load_seconds = 0.0  # weights and MiniLM, after imports
        # False reads as before the safety net (the decoder's best, never asking):
        # only for measuring what the net is worth (``nav-chat eval nl --unchecked``).
        self.check_roles = True
        self.beam = BEAM  # 1 is greedy decoding
        self.import_seconds = 0.0  # MiniLM's libraries (tokenizers, safetensors), once per process

    @classmethod
    def load(cls, path: str | Path | None = None) -> Translator:
        """Load weights and config from ``path`` (default: :func:`default_model_path`).

        Raises
        ------
        BadInputError
            When an explicit ``path`` holds no valid model.
        InternalError
            When the shipped model is missing or damaged.
        """
        t_imp = time.perf_counter()
        import_minilm_code()
        t0 = time.perf_counter()
        folder = Path(path) if path is not None else default_model_path()
        err = BadInputError if path is not None else InternalError
        cfg_file, weights = folder / "config.json", folder / "model.safetensors"
        if not cfg_file.is_file() or not weights.is_file():
            msg = f"no translation model in {folder}: expected config.json and model.safetensors"
            raise err(msg)
        try:
            config = json.loads(cfg_file.read_text("utf-8"))
            if config.get("format") != "navchat-nl/1" or config.get("vocab") != list(VOCAB):
                msg = f"{cfg_file} is not a nav-chat translation model of this version"
                raise err(msg)
            if weights.stat().st_size > 200_000_000:
                msg = f"{weights} is implausibly large for a translation model"
                raise err(msg)
            model = NLModel(ModelConfig(**config["model"]))
            model.load_state_dict(load_file(str(weights)))
        except (ValueError, KeyError, TypeError, RuntimeError, OSError) as ex:
            msg = f"cannot load the translation model in {folder}: {ex}"
            raise err(msg) from ex
        tr = cls(model, config, folder)
        tr.load_seconds = time.perf_counter() - t0
        tr.import_seconds = t0 - t_imp
        return tr

    def translate(self, utterance: str) -> Translation:
        """Read one command.

        Raises
        ------
        BadInputError
            When the utterance is unusable (see :func:`check_utterance`), names
            no place, or is not English.
        """
        # One utterance is a small job: extra threads only contend (measured
        # 40 ms on one thread against 2 s on two on a busy 2-core machine).
        threads = torch.get_num_threads()
        torch.set_num_threads(1)
        try:
            with torch.inference_mode():
                return self._translate(utterance)
        finally:
            torch.set_num_threads(threads)

    def _translate(self, utterance: str) -> Translation:
        """Read one command: the model proposes, the words decide (:func:`settle`).

        Raises
        ------
        BadInputError
            When the utterance is unusable (see :func:`check_utterance`), names
            no place, or is not English.
        """
        return settle(self.propose(utterance), self.check_roles)

    def propose(self, utterance: str, n_best: bool = False) -> Proposal:
        """The model's part of a reading: the places, their roles and its reading(s).

        Parameters
        ----------
        utterance : str
            The command.
        n_best : bool
            Always decode the n-best (else only when the greedy reading is not
            sure on its own, see :func:`navchat.nl.reading.sure_alone`).

        Raises
        ------
        BadInputError
            As :meth:`translate`.
        """
        text = check_utterance(utterance)
        enc = self.tokenizer.encode([text], max_length=MAX_PIECES)
        ids = enc.input_ids
        pad = torch.zeros_like(ids, dtype=torch.bool)
        feats = None
        if self.model.scratch is None:
            feats = self.encoder(ids, enc.attention_mask)
        h = self.model.encode(feats, ids, pad)
        tags = self.model.tag_logits(h)[0].argmax(-1).tolist()
        offsets = enc.offsets[0]
        spans = [
            (s, e)
            for s, e in tidy_spans(text, spans_from_tags(text, offsets, tags))
            if " ".join(text[s:e].lower().split()) not in _DEICTIC
        ]
        if not spans:
            msg = "no place is named in the utterance: say where, e.g. 'go to Boston'"
            raise BadInputError(msg)
        check_english(text, spans)
        numbers = mention_numbers(text, spans)
        n = max(numbers)
        if n > 6:
            msg = f"the utterance names {n} places: nav-chat reads at most 6 per command"
            raise BadInputError(msg)
        ment, keep = mention_ids(offsets, spans, numbers)
        if self.model.cfg.lifted_pass:
            h, ment, keep = self._lifted(text, spans, numbers)
        mem, mem_pad, slots = self.model.memory(
            h, torch.from_numpy(ment)[None], torch.from_numpy(keep)[None]
        )
        first = self._decode(mem, mem_pad, slots, n)
        cands: tuple[Candidate, ...] = ()
        if self.beam > 1 and self.check_roles:
            pre = Proposal(utterance, text, tuple(spans), tuple(numbers), first)
            roles, order = pre.cues()
            if n_best or sure_alone(first, roles, text, order) is None:
                cands = tuple(beam_decode(self.model, mem, mem_pad, slots, n, self.beam))
        return Proposal(utterance, text, tuple(spans), tuple(numbers), first, cands)

    def _lifted(
        self, text: str, spans: list[tuple[int, int]], numbers: list[int]
    ) -> tuple[torch.Tensor, Any, Any]:
        """Encoder states of the lifted utterance and its mention numbers."""
        lifted, pseudo = lift_text(text, spans, numbers)
        enc = self.tokenizer.encode([lifted], max_length=MAX_PIECES)
        ids = enc.input_ids
        feats = None
        if self.model.scratch is None:
            feats = self.encoder(ids, enc.attention_mask)
        h = self.model.encode(feats, ids, torch.zeros_like(ids, dtype=torch.bool))
        offsets = enc.offsets[0]
        ment, keep = mention_ids(offsets, pseudo, numbers)
        return h, ment, keep

    def _decode(
        self, mem: torch.Tensor, mem_pad: torch.Tensor, slots: torch.Tensor, n: int
    ) -> Candidate:
        """The greedy reading and its log-probability under the grammar-constrained softmax."""
        grammar = Grammar(n, max_len=self.model.cfg.max_len)
        decoder = IncrementalDecoder(self.model, mem, mem_pad, slots)
        logits = decoder.step(_TOK["<s>"])
        out: list[str] = []
        logp = 0.0
        while not grammar.done():
            allowed = [t for t in grammar.allowed() if t != EOS]
            scores = torch.log_softmax(logits[[_TOK[t] for t in allowed]], -1)
            i = int(scores.argmax())
            best = allowed[i]
            logp += float(scores[i])
            grammar.push(best)
            out.append(best)
            if not grammar.done():
                logits = decoder.step(_TOK[best])
        return Candidate(tuple(out), logp)


@cache
def default_translator() -> Translator:
    """The shipped model, loaded once per process."""
    return Translator.load()


def ground_lifted(t: Translation) -> str:
    """The formula with each letter replaced by its expression's identifier (for comparing)."""
    names = {k: re.sub(r"\W+", "_", v.lower()).strip("_") or k for k, v in t.propositions.items()}
    return to_str(substitute(parse(t.lifted), names))
