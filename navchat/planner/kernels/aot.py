"""Compile the kernels ahead of time into ``navchat.planner.kernels._compiled``.

``setup.py`` calls :func:`extension` at install (``pip install -e .`` or
``pip install .``), so every install carries kernels built from its own
sources; the extension exports every kernel that has a signature, and
``source_stamp()``, the digest of the sources it was built from
(:func:`navchat.planner.kernels.compiled.source_stamp`). It needs numba and a
C compiler at build time, and neither at run time.

After editing a kernel, rebuild in place (or reinstall)::

    python -m navchat.planner.kernels.aot

Until then the kernels run under numba's JIT: the extension's stamp no
longer matches.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from navchat.planner.kernels.compiled import PACKAGE, Kernel, jit_all, source_stamp

__all__ = ["compiler", "extension"]

NAME = "_compiled"


def compiler() -> Any:
    """numba's ahead-of-time compiler, with every kernel that has a signature exported.

    Raises
    ------
    ImportError
        When numba is not installed.
    """
    from numba.pycc import CC

    jit_all(eager=False)  # kernels call their callees' dispatchers, which pycc compiles in
    # target_cpu left at numba's default, the platform's baseline, not this machine's CPU:
    # a wheel may be installed on another machine of the same platform
    cc = CC(NAME, source_module=f"{PACKAGE}.compiled")  # names the package
    cc.output_dir = str(Path(__file__).parent)
    for k in Kernel.registry:
        if k.signature is not None:
            cc.export(k.export_name, k.signature)(k.py_func)
    cc.export("source_stamp", "i8()")(_constant(source_stamp()))
    return cc


def extension() -> Any:
    """The extension for ``setup.py``'s ``ext_modules`` (optional: a failed build keeps the JIT)."""
    return compiler().distutils_extension(optional=True)


def _constant(value: int) -> Any:
    def source_stamp() -> int:
        return value

    return source_stamp


def main() -> int:
    """Build the extension beside the sources (``python -m navchat.planner.kernels.aot``)."""
    cc = compiler()
    cc.compile()
    print(f"compiled {sum(k.signature is not None for k in Kernel.registry)} kernels "
          f"into {Path(cc.output_dir) / cc.output_file}")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
