"""Lifted targets: canonical order, tokens, the paper's letters, the decoding grammar."""

import random

import pytest

from navchat.errors import BadFormulaError
from navchat.ltl.formula import parse, propositions, to_str
from navchat.nl.features import bio_labels, mention_numbers, spans_from_tags
from navchat.nl.lifting import Grammar, canonical, from_tokens, relabel, to_tokens
from navchat.nl.training.datagen import SPLITS, generate
from navchat.nl.training.datasets import cleanup, lang2ltl, paper_tasks

PAPER = [
    "F(a)",
    "F(a) & G(!b)",
    "F(b & F(a))",
    "!b U a",
    "F(b & F(a)) & G(!c)",
    "(!c U b) & F(b & F(a))",
    "(!c U b) & F(b & F(a)) & G(!d)",
]


@pytest.mark.parametrize("text", PAPER)
def test_relabel_gives_the_papers_letters_whatever_the_mention_order(text: str) -> None:
    f = parse(text)
    for seed in range(5):
        names = list(propositions(f))
        random.Random(seed).shuffle(names)
        renamed = {n: f"p{i + 1}" for i, n in enumerate(names)}
        from navchat.ltl.formula import substitute

        lifted, _ = relabel(substitute(f, renamed))
        assert to_str(lifted) == text


def test_canonical_puts_until_then_eventually_then_always() -> None:
    f = parse("G(!p3) & F(p2 & F(p1)) & (!p4 U p2)")
    assert to_str(canonical(f)) == "(!p4 U p2) & F(p2 & F(p1)) & G(!p3)"


@pytest.mark.parametrize(
    "text", [*PAPER, "G(a -> F(b))", "G(a -> X(G(!b)))", "F((b | a) & F(c))", "G(a <-> X(b))"]
)
def test_tokens_round_trip(text: str) -> None:
    f = parse(text.replace("a", "p1").replace("b", "p2").replace("c", "p3").replace("d", "p4"))
    assert from_tokens(to_tokens(f)) == f


def test_tokens_reject_weak_operators_and_leftovers() -> None:
    with pytest.raises(BadFormulaError):
        to_tokens(parse("a W b"))
    with pytest.raises(BadFormulaError):
        from_tokens(["F", "p1", "p2"])


def test_grammar_only_completes_with_every_mention_used() -> None:
    rng = random.Random(0)
    for _ in range(200):
        n = rng.randint(1, 4)
        g = Grammar(n, max_len=24)
        toks = []
        while not g.done():
            tok = rng.choice(g.allowed())
            g.push(tok)
            toks.append(tok)
        f = from_tokens(toks)
        assert len(toks) <= 24
        assert set(propositions(f)) == {f"p{i}" for i in range(1, n + 1)}
    with pytest.raises(BadFormulaError):
        Grammar(2).push("p3")


def test_generator_is_deterministic_and_spans_point_at_names() -> None:
    a = generate("train", 50, seed=3)
    assert a == generate("train", 50, seed=3)
    assert a != generate("train", 50, seed=4)
    for split in SPLITS:
        for ex in generate(split, 40, seed=1):
            assert ex.spans, ex
            for s, e in ex.spans:
                piece = ex.utterance[s:e]
                assert piece == piece.strip() and piece
            target = parse(ex.target)
            assert len(set(propositions(target))) == max(mention_numbers(ex.utterance, ex.spans))


def test_heldout_names_are_not_training_names() -> None:
    train = {ex.utterance[s:e].lower() for ex in generate("train", 800) for s, e in ex.spans}
    towns = [
        ex.utterance[s:e].lower()
        for ex in generate("val_gen", 300)
        for s, e in ex.spans
        if " " not in ex.utterance[s:e]
    ]
    unseen = [t for t in towns if t not in train]
    assert len(unseen) > 0.8 * len(towns)


def test_converted_datasets_and_the_112_paper_tasks() -> None:
    assert len(paper_tasks()) == 112
    assert len(lang2ltl("train")) > 400 and len(lang2ltl("val")) > 100
    assert len(cleanup("val")) > 50
    train_utts = {e.utterance for e in cleanup("train")}
    assert not train_utts & {e.utterance for e in cleanup("val")}


def test_spans_from_tags_widen_to_words_and_accept_a_stray_inside_tag() -> None:
    text = "go to north smithfield now"
    offsets = [(0, 0), (0, 2), (3, 5), (6, 11), (12, 17), (17, 22), (23, 26), (0, 0)]
    assert spans_from_tags(text, offsets, [0, 0, 0, 1, 2, 0, 0, 0]) == [(6, 22)]
    assert spans_from_tags(text, offsets, [0, 0, 0, 2, 2, 2, 0, 0]) == [(6, 22)]
    assert list(bio_labels(offsets, [(6, 22)])) == [0, 0, 0, 1, 2, 2, 0, 0]
