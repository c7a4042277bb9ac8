"""Generated English navigation commands with their lifted LTLf and place spans.

Commands are built from the phrasing vocabulary in ``data/phrases.json``:
one entry per pattern (the paper's seven templates and Lang2LTL's pattern
types), each a list of sentence templates whose ``<macros>`` expand to verbs,
connectors and clauses, and whose ``{slots}`` take place names from
:class:`navchat.nl.training.name_sampler.NameSampler`. Reading conventions follow
docs/contract.md (section 3) and README "How a command is read": an avoidance holds
for the whole task (``G(!b)``) unless the sentence gives it an explicit limit
("on the way to a", "until a", "before a": ``!b U a``); a list of avoided
places avoids every one; "stay inside b" is ``G(b)``; a place named twice is
one proposition visited twice. Training rows may end in a return to the start
("and come back"), which the formula leaves out: the translator adds the
visit of the start point by rule (:mod:`navchat.nl.roles`).

Splits hold out whole things, never random rows (seeded, deterministic):

* ``train``: training templates, macro items and names;
* ``val_gen``: the same phrasing families with held-out names;
* ``val_family``: exactly one held-out phrasing unit per row (a sentence
  template or a macro item, i.e. a phrasing family never seen in training),
  held-out names;
* ``val_pattern``: a pattern never trained on, from any source (future
  avoidance: "once you have been to a, never go to b"; rare in robot
  commands, so the common "visit a and b but never c" can be trained).
"""

from __future__ import annotations

import random
import re
import zlib
from dataclasses import dataclass
from typing import Any

from navchat.ltl.formula import parse, substitute, to_str
from navchat.nl.lifting import canonical, mention, to_tokens
from navchat.nl.training.name_sampler import NameSampler
from navchat.nl.vocabulary import phrases

__all__ = ["Example", "Generator", "generate", "no_place_utterances", "phrases"]

_PIECE = re.compile(r"<(\w+)(?::([\w+]+))?>|\{(\w+)(?::(\w+))?\}")
# An explicit time limit on an avoidance: only these keep "!b U a".
_LIMIT = re.compile(
    r"<until|<on_the_way|on the way|on your way|\buntil\b|\btill\b|\bbefore\b|get there|"
    r"prior to|along the way|en route|you arrive"
)
SPLITS = ("train", "val_gen", "val_family", "val_pattern")


@dataclass(frozen=True)
class Example:
    """One command: text, place spans (character offsets) and target formula.

    ``target`` is the canonical formula over mention placeholders ``p1``…
    numbered by first appearance of each distinct (case-insensitive) span.
    """

    utterance: str
    spans: tuple[tuple[int, int], ...]
    target: str
    pattern: str
    source: str = "generated"

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {
            "utterance": self.utterance,
            "spans": [list(s) for s in self.spans],
            "target": self.target,
            "pattern": self.pattern,
            "source": self.source,
        }


def no_place_utterances() -> list[str]:
    """Commands that name no place (tagger negatives)."""
    return list(phrases()["no_place"])


def _heldout(items: list[str], key: str, frac: float, seed: int) -> set[str]:
    # The phrasings people use most are never held out: the shipped model must know them.
    keep = set(phrases().get("never_holdout", []))
    items = [x for x in items if x not in keep]
    if len(items) < 4:
        return set()
    rng = random.Random(zlib.crc32(f"{seed}:{key}".encode()))
    k = max(1, round(len(items) * frac))
    return set(rng.sample(items, k))


def _list_formula(kind: str, roles: list[str]) -> str:
    if kind == "all_visit":
        return " & ".join(f"F({r})" for r in roles)
    if kind == "global":
        return " & ".join(f"G(!{r})" for r in roles)
    if kind == "patrol":
        return " & ".join(f"G(F({r}))" for r in roles)
    if kind == "sequence":
        out = f"F({roles[-1]})"
        for r in reversed(roles[:-1]):
            out = f"F({r} & {out})"
        return out
    if kind == "ordered":
        parts = [f"(!{roles[i + 1]} U {roles[i]})" for i in range(len(roles) - 1)]
        return " & ".join([*parts, f"F({roles[-1]})"])
    return kind


class Generator:
    """Seeded generator of :class:`Example` rows for one split."""

    def __init__(self, split: str = "train", seed: int = 0) -> None:
        if split not in SPLITS:
            msg = f"unknown split {split!r}: use one of {', '.join(SPLITS)}"
            raise ValueError(msg)
        self.split = split
        self.rng = random.Random(zlib.crc32(f"{seed}:{split}".encode()))
        self.names = NameSampler(self.rng, heldout=split != "train", seed=seed)
        self.data = phrases()
        self.macro_out = {k: _heldout(v, k, 0.15, seed) for k, v in self.data["macros"].items()}
        self.tmpl_out = {
            k: _heldout(v.get("templates", []), k, 0.2, seed)
            for k, v in self.data["patterns"].items()
        }
        self._used_heldout = False

    # -- choosing phrasing ------------------------------------------------
    def _pick(self, items: list[str], out: set[str]) -> str:
        # A held-out-family row has exactly one held-out phrasing unit (a sentence
        # template or one macro item); everything else is phrased as in training.
        pool = [x for x in items if x not in out]
        fresh = self.split == "val_family" and not self._used_heldout and out
        if fresh and self.rng.random() < 0.5:
            pool = sorted(out)
        choice = self.rng.choice(pool or items)
        if choice in out:
            self._used_heldout = True
        return choice

    def _expand(self, template: str, args: dict[str, str], segs: list[tuple[str, str]]) -> None:
        pos = 0
        for m in _PIECE.finditer(template):
            if m.start() > pos:
                segs.append(("t", template[pos : m.start()]))
            pos = m.end()
            macro, arg, slot, listkind = m.groups()
            if macro is not None:
                item = self._pick(self.data["macros"][macro], self.macro_out[macro])
                sub = dict(args)
                if arg is not None:
                    sub["x"] = args.get(arg, arg)
                self._expand(item, sub, segs)
            elif listkind is not None:
                self._list(listkind, args, segs)
            else:
                self._slot(args.get(slot, slot), segs)
        if pos < len(template):
            segs.append(("t", template[pos:]))

    def _slot(self, value: str, segs: list[tuple[str, str]]) -> None:
        """One place, or a list of places ("b+c": "Newport and Portsmouth")."""
        roles = value.split("+")
        last = self.rng.choice([" and ", ", and ", " or ", " and "])
        for i, r in enumerate(roles):
            if i:
                segs.append(("t", last if i == len(roles) - 1 else ", "))
            segs.append(("s", r))

    def _list(self, kind: str, args: dict[str, str], segs: list[tuple[str, str]]) -> None:
        roles = sorted(r for r in args.values() if re.fullmatch(r"p\d", r))
        c = self.rng.choice
        joiner = {
            "and": [" and ", ", and "],
            "or": [" or ", ", or "],
            "then": [", then ", " then ", ", and then ", ", after that "],
            "comma_then": [", then "],
            "arrow": [" -> ", " > ", " to "],
        }[kind]
        sep = c([", ", ", ", " "]) if kind in ("and", "or") else None
        last = c(joiner)
        for i, r in enumerate(roles):
            if i > 0:
                if i == len(roles) - 1:
                    segs.append(("t", last))
                elif sep is not None:
                    segs.append(("t", sep if sep != " " else c(joiner)))
                else:
                    segs.append(("t", c(joiner)))
            segs.append(("s", r))

    def _templates(self, name: str, n: int | None) -> tuple[list[str], set[str]]:
        spec = self.data["patterns"][name]
        items = list(spec.get("templates", []))
        if n is not None:
            items += spec.get("fixed", {}).get(str(n), [])
        return items, self.tmpl_out[name]

    def _sentence(self, name: str, n: int | None) -> tuple[list[tuple[str, str]], bool, str]:
        """Segments, verb-initial flag and formula (over roles) of one pattern."""
        spec = self.data["patterns"][name]
        if "compose" in spec:
            main, glob = spec["compose"]
            main_name, _, main_n = main.partition(":")
            segs, verb, formula = self._sentence(main_name, int(main_n) if main_n else None)
            role = glob.split(":")[1]
            formula = f"{formula} & G(!{role})"
            part: list[tuple[str, str]] = []
            if self.rng.random() < 0.65:
                if self.rng.random() < 0.5:
                    self._expand(" <without_g:x>", {"x": role}, part)
                    return segs + part, verb, formula
                self._expand("<and_join><avoid_g:x>", {"x": role}, part)
                return segs + part, verb, formula
            self._expand("<avoid_g:x><and_join>", {"x": role}, part)
            return part + segs, False, formula
        items, out = self._templates(name, n)
        template = self._pick(items, out)
        verb = template.startswith("V:")
        template = template.removeprefix("V:")
        kind = spec["formula"]
        if "unlimited_formula" in spec and not _LIMIT.search(template):
            kind = spec["unlimited_formula"]  # no explicit limit: avoided throughout
        if n is not None:
            roles = [f"p{i}" for i in range(1, n + 1)]
            formula = _list_formula(kind, roles)
        else:
            roles = sorted(set(re.findall(r"\b[a-d]\b", kind)))
            formula = kind
        body: list[tuple[str, str]] = []
        self._expand(template, {r: r for r in roles}, body)
        return body, verb, formula

    # -- one example ------------------------------------------------------
    def _pattern(self) -> tuple[str, int | None]:
        pats = self.data["patterns"]
        if self.split == "val_pattern":
            name = next(k for k, v in pats.items() if v.get("heldout_pattern"))
        else:
            names = [k for k, v in pats.items() if not v.get("heldout_pattern")]
            low = set(self.data.get("low_weight", []))
            weights = [
                1 if k in low else 4 if k.startswith(("visit", "via", "avoid")) else 2
                for k in names
            ]
            name = self.rng.choices(names, weights)[0]
        ns = pats[name].get("n")
        return name, (self.rng.choice(ns) if ns else None)

    def example(self) -> Example:
        """Draw one example of this split."""
        while True:
            self._used_heldout = False
            name, n = self._pattern()
            segs, verb, formula = self._sentence(name, n)
            if self.split == "val_family" and not self._used_heldout:
                continue
            if self.split in ("train", "val_gen") and self._used_heldout:
                continue
            # "... and come back": the formula stays; the translator adds the
            # start point by rule. Only trained, so held-out scores stay comparable.
            returns = name in self.data.get("return_patterns", [])
            if self.split == "train" and returns and self.rng.random() < 0.1:
                segs = [*segs, ("t", self.rng.choice(self.data["return_phrases"]))]
            return self._assemble(name, segs, verb, formula)

    def _assemble(
        self, name: str, segs: list[tuple[str, str]], verb: bool, formula: str
    ) -> Example:
        rng, data = self.rng, self.data
        fills: dict[str, str] = {}
        for kind, role in segs:
            if kind == "s" and role not in fills:
                while True:
                    cand = self.names.sample()
                    if cand.lower() not in {v.lower() for v in fills.values()}:
                        break
                fills[role] = cand
        if rng.random() < 0.35:
            pool = data["prefix_verb"] + data["prefix_any"] if verb else data["prefix_any"]
            segs = [("t", rng.choice(pool)), *segs]
        if rng.random() < 0.35:
            segs = [*segs, ("t", rng.choice(data["suffix"]))]
        drop_commas = rng.random() < 0.2
        contract = rng.random()
        text, spans, order = "", [], []
        for i, (kind, val) in enumerate(segs):
            if kind == "t":
                val = re.sub(r"\s+", " ", val)
                if not text or text.endswith(" "):
                    val = val.lstrip()
                # A comma between two names is all that tells "Manchester, Stafford
                # Springs" from one place; people keep it, so the data does too.
                between = 0 < i < len(segs) - 1 and segs[i - 1][0] == segs[i + 1][0] == "s"
                if drop_commas and not (between and not val.replace(",", "").strip()):
                    val = val.replace(",", "")
                if contract < 0.2:
                    val = val.replace("do not ", "don't ").replace("you have ", "you've ")
                elif contract < 0.3:
                    val = val.replace("don't ", "do not ").replace("you've ", "you have ")
                text += val
            else:
                spans.append((len(text), len(text) + len(fills[val])))
                text += fills[val]
                if val not in order:
                    order.append(val)
        text = text.rstrip()
        if rng.random() < 0.5 and text[:1].islower() and not (spans and spans[0][0] == 0):
            text = text[0].upper() + text[1:]
        mapping = {r: mention(i + 1) for i, r in enumerate(order)}
        target = canonical(substitute(parse(formula), mapping))
        to_tokens(target)  # the target must be expressible by the model
        return Example(text, tuple(spans), to_str(target), name)


def generate(split: str, count: int, seed: int = 0) -> list[Example]:
    """``count`` examples of ``split`` (see the module docstring), deterministic."""
    gen = Generator(split, seed)
    return [gen.example() for _ in range(count)]
