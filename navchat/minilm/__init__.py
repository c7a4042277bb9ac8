"""The MiniLM sentence encoder and its word-piece tokenizer, shared by nl and grounding.

The heavy module (torch) is imported lazily: ``import navchat.minilm`` is cheap.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__all__ = ["MiniLM", "MiniLMTokenizer", "load_minilm", "minilm_path", "sentence_embedding"]

if TYPE_CHECKING:
    from navchat.minilm.encoder import (
        MiniLM,
        MiniLMTokenizer,
        load_minilm,
        minilm_path,
        sentence_embedding,
    )


def __getattr__(name: str) -> Any:
    if name in __all__:
        from navchat.minilm import encoder

        return getattr(encoder, name)
    msg = f"module 'navchat.minilm' has no attribute {name!r}"
    raise AttributeError(msg)
