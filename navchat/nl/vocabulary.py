"""The phrasing vocabulary shipped with the language part (``data/phrases.json``).

Read by inference (which words are English) and by the training generator
(which sentences to write); it lives here so that inference never imports
training code.
"""

from __future__ import annotations

import json
from functools import cache
from importlib import resources
from typing import Any

__all__ = ["phrases"]


@cache
def phrases() -> dict[str, Any]:
    """The phrasing vocabulary (``data/phrases.json``)."""
    text = resources.files("navchat.nl").joinpath("data/phrases.json").read_text("utf-8")
    data: dict[str, Any] = json.loads(text)
    return data
