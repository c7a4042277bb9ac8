"""Generated benchmark tasks: the paper's seven templates over places drawn at random.

The 112 tasks of ``pvd.csv`` are the paper's; a claim such as "exact's flown
route is never longer than a paper configuration's" that holds on them may
still fail on tasks nobody wrote down. These are more of the same kind: each
template in turn, its propositions bound to distinct places drawn (seeded) from
the places the paper's tasks name.

>>> tasks = generated_tasks(8, seed=1)
>>> [t.template_index for t in tasks]
[1, 2, 3, 4, 5, 6, 7, 1]
>>> tasks == generated_tasks(8, seed=1)
True
"""

from __future__ import annotations

import random

from navchat.planner.suite import PaperTask, load_tasks

__all__ = ["generated_tasks"]


def generated_tasks(n: int, seed: int = 0) -> list[PaperTask]:
    """``n`` tasks: template after template, each proposition a different random place.

    Parameters
    ----------
    n : int
        How many tasks.
    seed : int
        The same seed gives the same tasks.

    Raises
    ------
    ValueError
        When ``n`` is not positive.
    """
    if n < 1:
        msg = f"the number of generated tasks must be at least 1, not {n}"
        raise ValueError(msg)
    paper = load_tasks()
    names = sorted({name for t in paper for name in t.bindings.values()})
    templates = sorted({(t.template_index, t.formula, tuple(sorted(t.bindings))) for t in paper})
    rng = random.Random(seed)
    out = []
    for i in range(n):
        index, formula, props = templates[i % len(templates)]
        out.append(PaperTask(index, formula, dict(zip(props, rng.sample(names, len(props)),
                                                      strict=True)), 0.0))  # fmt: skip
    return out
