"""Language: utterances to lifted LTLf formulas and their referring expressions.

Inference only (:mod:`navchat.nl.translate`); the generator, datasets, training
and evaluation live in :mod:`navchat.nl.training`. Formulas themselves are
:mod:`navchat.ltl`'s.
"""
