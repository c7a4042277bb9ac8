"""Kernels that run compiled ahead of time, or under numba's JIT when that is stale or missing.

:func:`kernel` marks a numba-compatible function. Calling the :class:`Kernel`
runs the function compiled into ``navchat.planner.kernels._compiled`` (built
at install by numba's ahead-of-time compiler, :mod:`navchat.planner.kernels.aot`)
when that extension was built from these very sources, and numba's JIT
otherwise. The choice is made once per process, at the first call, and
:func:`backend` says which and why.

Why both: the compiled extension imports no numba, which saves a fresh
process about 1.2 s of numba's own start-up (its import, its type registries
and scipy's BLAS, which it looks for), while the JIT keeps an edited kernel
runnable, and debuggable, before the next install.
"""

from __future__ import annotations

import hashlib
import importlib
import os
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any, ClassVar

__all__ = ["Backend", "Kernel", "backend", "jit_all", "kernel", "source_stamp"]

PACKAGE = "navchat.planner.kernels"
# The modules whose sources the compiled extension must match (and this one, which names
# the exports).
MODULES = ("greatcircle", "segments", "search", "staged", "semantic", "corners", "visibility")
ENV = "NAVCHAT_KERNELS"  # "jit": run numba's JIT even when the extension is current


class Kernel:
    """A numba-compatible function: called, it runs compiled ahead of time or under the JIT.

    Parameters
    ----------
    py_func : callable
        The function, in the subset of Python that numba compiles.
    signature : str or None
        numba's signature (``"f8(f8, f8)"``). Kernels with one are exported by
        the extension and may be called from Python; the others are only
        called by kernels.
    inline : bool
        Inline the kernel into its callers (numba's ``inline="always"``).
    """

    # every kernel, in the order defined
    registry: ClassVar[list[Kernel]] = []

    def __init__(self, py_func: Callable[..., Any], signature: str | None, inline: bool) -> None:
        self.py_func = py_func
        self.signature = signature
        self.inline = inline
        self.module = py_func.__module__.rsplit(".", 1)[-1]
        self.export_name = f"{self.module}__{py_func.__name__}"
        self.jitted: Any = None
        self._impl: Callable[..., Any] | None = None
        self.__doc__ = py_func.__doc__
        Kernel.registry.append(self)

    def __repr__(self) -> str:
        return f"<kernel {self.module}.{self.py_func.__name__}>"

    def __call__(self, *args: Any) -> Any:
        impl = self._impl
        if impl is None:
            impl = self._impl = _resolve(self)
        return impl(*args)


def kernel(
    signature: str | None = None, *, inline: bool = False
) -> Callable[[Callable[..., Any]], Kernel]:
    """Mark a numba-compatible function as a kernel (see :class:`Kernel`)."""

    def mark(fn: Callable[..., Any]) -> Kernel:
        return Kernel(fn, signature, inline)

    return mark


@dataclass(frozen=True)
class Backend:
    """How this process runs the kernels: ``"compiled"`` or ``"jit"``, and why."""

    name: str
    reason: str


_chosen: list[Backend] = []  # this process's choice, made at the first call of a kernel


def source_stamp() -> int:
    """A 63-bit digest of the kernels' sources: the compiled extension carries its own."""
    here = Path(__file__).parent
    digest = hashlib.sha256()
    for name in (*MODULES, "compiled"):
        digest.update((here / f"{name}.py").read_bytes())
    return int.from_bytes(digest.digest()[:8], "big") >> 1


def backend() -> Backend:
    """Which kernels this process runs (choosing, as the first call of a kernel does)."""
    if not _chosen:
        _chosen.append(_choose())
    return _chosen[0]


def _choose() -> Backend:
    if os.environ.get(ENV, "").lower() == "jit":
        return Backend("jit", f"{ENV}=jit")
    try:
        ext = importlib.import_module(f"{PACKAGE}._compiled")
    except ImportError:
        return Backend("jit", "no compiled kernels (build them: pip install -e .)")
    if ext.source_stamp() != source_stamp():
        return Backend(
            "jit", "the compiled kernels are older than their sources (pip install -e .)"
        )
    return Backend("compiled", f"compiled ahead of time ({Path(ext.__file__ or '').name})")


def _resolve(k: Kernel) -> Callable[..., Any]:
    if backend().name == "compiled":
        if k.signature is None:
            msg = f"{k!r} has no signature, so it is compiled only into the kernels that call it"
            raise TypeError(msg)
        fn: Callable[..., Any] = getattr(sys.modules[f"{PACKAGE}._compiled"], k.export_name)
        return fn
    jit_all(eager=True)
    jitted: Callable[..., Any] = k.jitted
    return jitted


def jit_all(*, eager: bool) -> None:
    """Give every kernel its numba dispatcher, and let kernels call their callees' dispatchers.

    Parameters
    ----------
    eager : bool
        Compile (or read from numba's disk cache) every kernel with a
        signature now, for exactly its signature, as the compiled extension
        would take it; otherwise numba compiles on the first call.
    """
    import numba

    for mod in MODULES:
        importlib.import_module(f"{PACKAGE}.{mod}")
    fresh = [k for k in Kernel.registry if k.jitted is None]
    for k in fresh:
        options: dict[str, Any] = {"cache": True}
        if k.inline:
            options["inline"] = "always"
        k.jitted = numba.njit(**options)(k.py_func)
        # numba reads a kernel's callees from its module's globals when it compiles it
        for module in _kernel_modules():
            for attr, value in list(vars(module).items()):
                if value is k:
                    setattr(module, attr, k.jitted)
    if eager:
        # only now, with every callee a dispatcher, whatever the order they were defined in;
        # then no other types, as the compiled extension takes none
        for k in fresh:
            if k.signature is not None:
                k.jitted.compile(k.signature)
                k.jitted.disable_compile()


def _kernel_modules() -> list[ModuleType]:
    return [m for n, m in list(sys.modules.items()) if n.startswith(f"{PACKAGE}.") and m]
