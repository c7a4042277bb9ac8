"""Where nav-chat keeps what it builds (maps, automata) and what a session leaves (pictures).

>>> isinstance(cache_dir(), Path) and isinstance(state_dir(), Path)
True
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["cache_dir", "state_dir"]


def cache_dir() -> Path:
    """The directory built things are cached in (``$NAVCHAT_CACHE_DIR`` overrides)."""
    env = os.environ.get("NAVCHAT_CACHE_DIR")
    if env:
        return Path(env).expanduser()
    import platformdirs

    return Path(platformdirs.user_cache_dir("nav-chat"))


def state_dir() -> Path:
    """The directory a user's sessions keep their state in (plan pictures, chat history)."""
    import platformdirs

    return Path(platformdirs.user_state_dir("nav-chat"))
