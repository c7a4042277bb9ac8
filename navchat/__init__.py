"""nav-chat: plain-English tasking of outdoor robots with verified LTLf path plans."""

__version__ = "0.1.0"

__all__ = ["__version__"]
