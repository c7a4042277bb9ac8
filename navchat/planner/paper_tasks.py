"""The benchmark's tasks: the paper's 112 of ``pvd.csv``, and generated ones like them.

The 112 tasks are the paper's (section IV-B); a claim such as "exact's flown
route is never longer than a paper configuration's" that holds on them may
still fail on tasks nobody wrote down. :func:`generated_tasks` makes more of
the same kind: each template in turn, its propositions bound to distinct
places drawn (seeded) from the places the paper's tasks name.

>>> tasks = generated_tasks(8, seed=1)
>>> [t.template_index for t in tasks]
[1, 2, 3, 4, 5, 6, 7, 1]
>>> tasks == generated_tasks(8, seed=1)
True
"""

from __future__ import annotations

import ast
import csv
import random
from dataclasses import dataclass
from importlib import resources

__all__ = ["PaperTask", "generated_tasks", "load_tasks"]


@dataclass(frozen=True)
class PaperTask:
    """One row-and-template cell of ``pvd.csv``."""

    template_index: int  # 1-based, in the CSV's column order
    formula: str
    bindings: dict[str, str]
    distance_km: float

    @property
    def goal(self) -> str:
        """The goal place (proposition ``a``)."""
        return self.bindings["a"]


def load_tasks() -> list[PaperTask]:
    """The 112 tasks, template by template."""
    text = resources.files("navchat.planner").joinpath("data/pvd.csv").read_text(encoding="utf-8")
    rows = list(csv.reader(text.splitlines()))
    header, body = rows[0], rows[1:]
    tasks = []
    for col in range(1, len(header)):
        for row in body:
            formula, binds = ast.literal_eval(row[col])  # literal tuples only: safe
            tasks.append(PaperTask(col, str(formula), dict(binds), float(row[0])))
    return tasks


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
