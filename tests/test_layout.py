"""The house rules: layers, import arrows, no circles, small modules (docs/contract.md)."""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "navchat"

MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 80
#: Functions allowed to be longer, each with its reason.
LONG_FUNCTIONS: dict[str, str] = {}

#: part -> parts it must never import (any module of them, function-local imports included);
#: the kernels (errors, ltl, minilm) import nothing but kernels, checked below.
FORBIDDEN: dict[str, set[str]] = {
    "maps": {"nl", "grounding", "planner", "output", "faces", "cli", "api"},
    "nl": {"planner", "grounding", "output", "faces", "cli", "api"},
    "grounding": {"nl", "planner", "output", "faces", "cli", "api"},
    "planner": {"nl", "grounding", "output", "faces", "cli", "api"},
    "output": {"nl", "grounding", "faces", "cli", "api"},
    "faces": {"cli"},
    "api": {"cli", "faces"},
    "warmup": {"cli", "faces"},
}
KERNELS = {"errors", "ltl", "minilm", "paths", "textcheck"}


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _imports(path: Path) -> Iterator[str]:
    """Every navchat module a file imports: top-level, function-local, or named as a string
    for importlib (lazy ``__getattr__`` tables), so that no arrow hides."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            names = [node.value] if "." in node.value and node.value in MODULES else []
        for name in names:
            if name in MODULES:
                yield name
            elif name.startswith("typer") or name.startswith("click"):
                yield name.split(".")[0]


def _part(module: str) -> str:
    bits = module.split(".")
    return bits[1] if len(bits) > 1 else "navchat"


GRAPH = {m: set(_imports(p)) - {m} for m, p in MODULES.items()}


@pytest.mark.parametrize("part", sorted(FORBIDDEN))
def test_a_part_imports_only_what_lies_below_it(part: str) -> None:
    banned = FORBIDDEN[part]
    wrong = sorted(
        f"{m} imports {dep}"
        for m, deps in GRAPH.items()
        if _part(m) == part
        for dep in deps
        if dep in MODULES and _part(dep) in banned
    )
    assert wrong == []


def test_only_the_cli_knows_typer() -> None:
    users = sorted(m for m, deps in GRAPH.items() if deps & {"typer", "click"})
    assert users and all(_part(m) == "cli" for m in users), users


def test_kernels_sit_at_the_bottom() -> None:
    wrong = sorted(
        f"{m} imports {d}"
        for m, deps in GRAPH.items()
        if _part(m) in KERNELS
        for d in deps
        if d in MODULES and _part(d) not in KERNELS | {_part(m)}
    )
    assert wrong == []
    assert not [d for d in GRAPH["navchat.errors"] if d in MODULES]
    assert {d for d in GRAPH["navchat.textcheck"] if d in MODULES} <= {"navchat.errors"}


def test_no_import_circle_anywhere() -> None:
    # Tarjan's strongly connected components over the module graph.
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    circles: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in GRAPH.get(v, ()):
            if w not in MODULES:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                circles.append(sorted(comp))

    for v in MODULES:
        if v not in index:
            visit(v)
    assert circles == []


def test_the_graph_sees_function_local_and_lazy_imports() -> None:
    # The test above must not pass because it misses arrows: these are local or lazy.
    assert "navchat.maps.store" in GRAPH["navchat.maps"]
    assert "navchat.api" in GRAPH["navchat.cli.plan"]


def test_no_module_is_over_400_lines() -> None:
    long = {m: n for m, p in MODULES.items() if (n := len(p.read_text().splitlines())) > 400}
    assert long == {}


def test_no_function_is_over_80_lines() -> None:
    long = {}
    for m, p in MODULES.items():
        for node in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                size = (node.end_lineno or node.lineno) - node.lineno + 1
                key = f"{m}.{node.name}"
                if size > MAX_FUNCTION_LINES and key not in LONG_FUNCTIONS:
                    long[key] = size
    assert long == {}


def test_nothing_points_outside_the_repository() -> None:
    # The contract lives in docs/; no file may send a reader (or a test) to a folder beside it.
    outside = ("../" + "shared", "DESIGN" + ".md", "FINDINGS" + ".md", "parents" + "[2]")
    hits = []
    for path in [*ROOT.rglob("*.py"), *ROOT.rglob("*.md"), *ROOT.rglob("*.toml")]:
        rel = path.relative_to(ROOT)
        if rel.parts[0].startswith(".") or rel.parts[0] in ("build", "dist"):
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        hits += [f"{rel}: {word}" for word in outside if word in text]
    assert hits == []
