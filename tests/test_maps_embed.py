"""A map's names embed to the same vectors in one process or several (the twin's build uses two)."""

from __future__ import annotations

import csv
from importlib import resources

import numpy as np

from navchat.maps.embed import embed_texts


def _names() -> list[str]:
    # Real town names around Providence, as a map's streets, schools and parks would carry them
    path = resources.files("navchat") / "data" / "places" / "providence_100km_geonames.csv"
    with path.open(encoding="utf-8") as fh:
        towns = [row["name"] for row in csv.DictReader(fh)]
    return [f"{t} {kind}" for kind in ("Street", "School", "Park", "Pond", "") for t in towns]


def test_two_processes_embed_as_one_does() -> None:
    texts = _names()
    assert len(texts) > 2_048  # several chunks for each process
    seen: list[int] = []
    two = embed_texts(texts, seen.append, processes=2)
    one = embed_texts(texts, processes=1)
    assert sum(seen) == len(texts)  # the progress bar hears of every chunk, wherever it ran
    assert np.array_equal(one, two)
    norms = np.linalg.norm(two.astype(np.float32), axis=1)
    assert np.allclose(norms, 1.0, atol=1e-2)  # unit vectors, none left unfilled
