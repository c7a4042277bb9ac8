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

from navchat.errors import BadInputError, InternalError
from navchat.ltl.formula import parse, substitute, to_str
from navchat.nl.beam import Candidate, beam_decode, greedy_decode
from navchat.nl.features import (
    MAX_PIECES,
    lift_text,
    mention_ids,
    mention_numbers,
    spans_from_tags,
)
from navchat.nl.inputs import MAX_CHARS, check_english, check_no_times, check_utterance
from navchat.nl.lifting import VOCAB
from navchat.nl.netconfig import ModelConfig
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
    """The trained translation model; load once, translate many.

    The network runs in numpy (:class:`navchat.nl.npnet.NumpyNet`): reading a
    command never imports torch. ``backend="torch"`` runs the training model
    instead (:class:`navchat.nl.torchnet.TorchNet`), the reference the tests
    hold the numpy network to.
    """

    def __init__(self, net: Any, tokenizer: Any, config: dict[str, Any], path: Path) -> None:
        self.net = net
        self.tokenizer = tokenizer
        self.config = config
        self.path = path
        self.load_seconds = 0.0  # weights and MiniLM, after imports
        # False reads as before the safety net (the decoder's best, never asking):
        # only for measuring what the net is worth (``nav-chat eval nl --unchecked``).
        self.check_roles = True
        self.beam = BEAM  # 1 is greedy decoding
        self.import_seconds = 0.0  # MiniLM's libraries (tokenizers, safetensors), once per process

    @classmethod
    def load(cls, path: str | Path | None = None, backend: str = "numpy") -> Translator:
        """Load weights and config from ``path`` (default: :func:`default_model_path`).

        Parameters
        ----------
        path : str or Path, optional
            The model folder (``config.json``, ``model.safetensors``).
        backend : {"numpy", "torch"}
            What runs the network: numpy (the run time), or torch (the reference).

        Raises
        ------
        BadInputError
            When an explicit ``path`` holds no valid model.
        InternalError
            When the shipped model is missing or damaged.
        """
        t_imp = time.perf_counter()
        from safetensors.numpy import load_file

        from navchat.minilm.npencoder import load_numpy_minilm
        from navchat.nl.npnet import NumpyNet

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
            cfg = ModelConfig(**config["model"])
            tensors = load_file(str(weights))
            tokenizer, minilm = load_numpy_minilm()
            if backend == "torch":
                from navchat.nl.torchnet import TorchNet

                net: Any = TorchNet(cfg, tensors)
            else:
                net = NumpyNet(cfg, tensors, minilm)
        except (ValueError, KeyError, TypeError, RuntimeError, OSError) as ex:
            msg = f"cannot load the translation model in {folder}: {ex}"
            raise err(msg) from ex
        tr = cls(net, tokenizer, config, folder)
        tr.load_seconds = time.perf_counter() - t0
        tr.import_seconds = t0 - t_imp
        return tr

    def translate(self, utterance: str) -> Translation:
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
        from navchat.minilm.npops import blas_threads

        # One utterance is a small job: extra BLAS threads only contend (measured
        # 55 ms of CPU on one thread against 750 ms on two on a busy 2-core machine).
        with blas_threads(1):
            return self._propose(utterance, n_best)

    def _propose(self, utterance: str, n_best: bool) -> Proposal:
        text = check_utterance(utterance)
        net = self.net
        ids, mask, offsets = self._pieces(text)
        h = net.encode(ids, mask)
        tags = net.tag_logits(h).argmax(-1).tolist()
        spans = [
            (s, e)
            for s, e in tidy_spans(text, spans_from_tags(text, offsets, tags))
            if " ".join(text[s:e].lower().split()) not in _DEICTIC
        ]
        if not spans:
            msg = "no place is named in the utterance: say where, e.g. 'go to Boston'"
            raise BadInputError(msg)
        check_english(text, spans)
        check_no_times(text, spans)
        numbers = mention_numbers(text, spans)
        n = max(numbers)
        if n > 6:
            msg = f"the utterance names {n} places: nav-chat reads at most 6 per command"
            raise BadInputError(msg)
        if net.cfg.lifted_pass:
            lifted, spans_there = lift_text(text, spans, numbers)
            ids, mask, offsets = self._pieces(lifted)
            h = net.encode(ids, mask)
        else:
            spans_there = spans
        memory = net.memory(h, *mention_ids(offsets, spans_there, numbers))
        max_len = net.cfg.max_len
        first = greedy_decode(net.steps(memory), n, max_len)
        cands: tuple[Candidate, ...] = ()
        if self.beam > 1 and self.check_roles:
            pre = Proposal(utterance, text, tuple(spans), tuple(numbers), first)
            roles, order = pre.cues()
            if n_best or sure_alone(first, roles, text, order) is None:
                cands = tuple(beam_decode(net.steps(memory), n, max_len, self.beam))
        return Proposal(utterance, text, tuple(spans), tuple(numbers), first, cands)

    def _pieces(self, text: str) -> tuple[Any, Any, list[tuple[int, int]]]:
        """Word-piece ids ``(L,)``, attention mask ``(L,)`` and character offsets of ``text``."""
        ids, mask, offsets = self.tokenizer.encode_arrays([text], max_length=MAX_PIECES)
        return ids[0], mask[0], offsets[0]


@cache
def default_translator() -> Translator:
    """The shipped model, loaded once per process."""
    return Translator.load()


def ground_lifted(t: Translation) -> str:
    """The formula with each letter replaced by its expression's identifier (for comparing)."""
    names = {k: re.sub(r"\W+", "_", v.lower()).strip("_") or k for k, v in t.propositions.items()}
    return to_str(substitute(parse(t.lifted), names))
