"""``python -m navchat.cli``: the ``nav-chat`` command without its console script.

A source checkout run with ``PYTHONPATH`` (no ``pip install``) has no
``nav-chat`` on its PATH; this is the same :func:`navchat.cli.main`.
"""

from navchat.cli import main

__all__: list[str] = []

if __name__ == "__main__":
    main()
