"""Package discovery and the compiled kernels; everything else is in pyproject.toml.

Every folder of ``navchat/`` is found (no hand list that could drop a new
one from the wheel), plus ``navchat.models``: the trained weights, which stay
at the repository root (``models/``, beside their card).

The planner's kernels are compiled ahead of time by numba
(:mod:`navchat.planner.kernels.aot`) into an optional extension: when that
cannot be built, the install still works and the kernels run under numba's JIT.
"""

import sys
from pathlib import Path

from setuptools import Extension, find_packages, setup


def _kernels() -> list[Extension]:
    sys.path.insert(0, str(Path(__file__).parent))
    try:
        from navchat.planner.kernels.aot import extension

        return [extension()]
    except ImportError:  # no numba (or no numba.pycc) where this builds: the kernels will JIT
        return []


setup(
    packages=[*find_packages(include=["navchat", "navchat.*"]), "navchat.models"],
    package_dir={"navchat.models": "models"},
    ext_modules=_kernels(),
)
