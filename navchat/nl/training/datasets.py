"""Published command datasets converted to :class:`~navchat.nl.training.datagen.Example` rows.

* ``lang2ltl``: Lang2LTL's lifted ``symbolic_batch12_noperm.csv`` (MIT, Liu et
  al. 2023; Spot prefix formulas). Its placeholder letters are replaced by
  sampled place names so the span tagger learns from them too. Patterns whose
  formulas need weak operators or grow past the decoder's length (the
  restricted-avoidance counts) are left out.
* ``cleanup``: Gopalan et al. 2018 CleanUp commands as cleaned by Lang2LTL
  (MIT): the room mentions ("the blue room", "the green one") are the spans.
* ``paper``: the paper's 112 tasks read from LongRangeLTLTasks' README
  readings with the real place names.

Each source splits into ``train`` and ``val`` by a seeded hash of the lifted
utterance, so no phrasing is in both.
"""

from __future__ import annotations

import ast
import csv
import json
import random
import re
import zlib
from importlib import resources

from navchat.errors import BadFormulaError
from navchat.ltl.formula import Formula, parse, parse_prefix, propositions, substitute, to_str
from navchat.nl.lifting import canonical, mention, to_tokens
from navchat.nl.training.datagen import Example
from navchat.nl.training.name_sampler import NameSampler

__all__ = ["HELD_OUT_PATTERN", "START", "checkset", "cleanup", "lang2ltl", "paper_tasks", "people"]

# Lang2LTL's name for the pattern the generator holds out (``future_avoid``).
HELD_OUT_PATTERN = "future_avoidance"
_SKIP = {
    "upper_restricted_avoidance",
    "lower_restricted_avoidance",
    "exact_restricted_avoidance",
}
_MAX_TOKENS = 40
# The gold proposition of the start point ("and come back"): it has no span.
START = "start_point"


def _read(name: str) -> str:
    return resources.files("navchat.nl").joinpath(f"data/{name}").read_text("utf-8")


def _split_of(key: str, seed: int) -> str:
    return "val" if zlib.crc32(f"{seed}:{key}".encode()) % 5 == 0 else "train"


def _example(
    text: str, spans: list[tuple[int, int]], keys: list[str], f: Formula, pattern: str, src: str
) -> Example | None:
    """Number mentions by first appearance; ``keys[i]`` is span ``i``'s proposition."""
    mapping: dict[str, str] = {}
    for k in keys:
        mapping.setdefault(k, mention(len(mapping) + 1))
    if len(mapping) > 6:
        return None
    target = canonical(substitute(f, mapping))
    try:
        if len(to_tokens(target)) > _MAX_TOKENS:
            return None
    except BadFormulaError:
        return None
    names = set(propositions(target)) - {START}
    if not names <= set(mapping.values()) or len(names) != len(mapping):
        return None
    return Example(text, tuple(spans), to_str(target), pattern, src)


def lang2ltl(split: str, seed: int = 0, copies: int = 1) -> list[Example]:
    """Lang2LTL rows of ``split`` (``train`` or ``val``), letters filled with names."""
    rows = list(csv.DictReader(_read("lang2ltl_symbolic_batch12_noperm.csv").splitlines()))
    rng = random.Random(zlib.crc32(f"{seed}:lang2ltl:{split}".encode()))
    names = NameSampler(rng, heldout=split != "train", seed=seed)
    out: list[Example] = []
    for row in rows:
        if row["pattern_type"] in _SKIP:
            continue
        if split == "train" and row["pattern_type"] == HELD_OUT_PATTERN:
            continue  # the generator's held-out pattern is never trained, from any source
        utt = " ".join(row["utterance"].split())
        if _split_of(utt, seed) != split:
            continue
        letters = set(ast.literal_eval(row["props"]))
        f = parse_prefix(row["ltl_formula"])
        for _ in range(copies):
            fills: dict[str, str] = {}
            for letter in sorted(letters):
                while True:
                    cand = names.sample()
                    if cand.lower() not in {v.lower() for v in fills.values()}:
                        break
                fills[letter] = cand
            text, pos = "", 0
            spans: list[tuple[int, int]] = []
            keys: list[str] = []
            for m in re.finditer(r"\b[a-z]\b", utt):
                if m.group() not in letters:
                    continue
                gap = utt[pos : m.start()]
                # Lang2LTL has no punctuation; a list of names reads as people
                # type it ("Boston, Cranston and Warwick"), not run together.
                text += ", " if keys and not gap.strip() else gap
                spans.append((len(text), len(text) + len(fills[m.group()])))
                keys.append(m.group())
                text += fills[m.group()]
                pos = m.end()
            text += utt[pos:]
            ex = _example(text, spans, keys, f, row["pattern_type"], "lang2ltl")
            if ex is not None:
                out.append(ex)
    return out


_ROOM = re.compile(
    r"\b(?:the\s+)?(blue|green|red|yellow)(?:\s+(?:rectangular|square|big|small|large))?"
    r"(?:\s+(?:room|one|area|box|rectangle))?\b"
)
_COLOR = {"blue": "b", "green": "c", "red": "d", "yellow": "y"}


def cleanup(split: str, seed: int = 0) -> list[Example]:
    """CleanUp rows of ``split`` whose room mentions align with the formula."""
    rows = list(csv.reader(_read("cleanup_gopalan_cleaned.csv").splitlines()))[1:]
    out: list[Example] = []
    for utt, formula in rows:
        utt = " ".join(utt.split())
        if _split_of(utt, seed) != split:
            continue
        spans, keys = [], []
        for m in _ROOM.finditer(utt):
            spans.append((m.start(), m.end()))
            keys.append(_COLOR[m.group(1)])
        f = parse_prefix(formula)
        ex = _example(utt, spans, keys, f, "cleanup", "cleanup")
        if ex is not None:
            out.append(ex)
    return out


def paper_tasks() -> list[Example]:
    """The paper's 112 tasks as README readings with the real place names."""
    data = json.loads(_read("paper_tasks.json"))
    out: list[Example] = []
    for task in data["tasks"]:
        reading = data["readings"][task["formula"]]
        text, spans, keys, pos = "", [], [], 0
        for m in re.finditer(r"\{(\w)\}", reading):
            text += reading[pos : m.start()]
            name = task["mapping"][m.group(1)]
            spans.append((len(text), len(text) + len(name)))
            keys.append(m.group(1))
            text += name
            pos = m.end()
        text += reading[pos:]
        ex = _example(text, spans, keys, parse(task["formula"]), task["formula"], "paper")
        if ex is None:
            msg = f"paper task {task} could not be converted"
            raise ValueError(msg)
        out.append(ex)
    return out


_MARK = re.compile(r"\{(\w):([^{}]+)\}")


def people(split: str = "dev") -> list[Example]:
    """Commands the team wrote as people would: ``dev`` (error analysis) or ``test``.

    ``data/people_dev.tsv`` guided the generator's phrasing;
    ``data/people_test.tsv`` was written before the shipped model was trained
    and has never been used to change it.
    """
    if split not in ("dev", "test"):
        msg = f"unknown people split {split!r}: use dev or test"
        raise ValueError(msg)
    return _marked(f"people_{split}.tsv")


def checkset() -> list[Example]:
    """Issue 10's held-out check set (``data/people_check.tsv``): never trained or tuned on.

    A letter ``s`` with no span in a formula is the start point (:data:`START`).
    """
    return _marked("people_check.tsv")


def _marked(name: str) -> list[Example]:
    out: list[Example] = []
    for line in _read(name).splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        marked, formula = line.split("\t")
        text, spans, keys, pos = "", [], [], 0
        for m in _MARK.finditer(marked):
            text += marked[pos : m.start()]
            spans.append((len(text), len(text) + len(m.group(2))))
            keys.append(m.group(1))
            text += m.group(2)
            pos = m.end()
        text += marked[pos:]
        f = parse(formula)
        if "s" in propositions(f) and "s" not in keys:
            f = substitute(f, {"s": START})
        ex = _example(text, spans, keys, f, "people", "people")
        if ex is None:
            msg = f"{name} line cannot be converted: {line!r}"
            raise ValueError(msg)
        out.append(ex)
    return out
