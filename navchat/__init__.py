"""nav-chat: plain-English tasking of outdoor robots with verified LTLf path plans."""

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

__all__ = ["Navigator", "__version__"]

if TYPE_CHECKING:
    from navchat.api import Navigator


def __getattr__(name: str) -> Any:
    # Imported lazily so that `import navchat` (and the CLI's start) stays light.
    if name == "Navigator":
        from navchat.api import Navigator

        return Navigator
    msg = f"module 'navchat' has no attribute {name!r}"
    raise AttributeError(msg)
