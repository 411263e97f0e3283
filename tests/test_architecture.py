"""The import graph of thesis1, every import (module level and inside functions): no cycles, and
each layer imports only the layers below it — the data flows one way, model → System → stages →
results → presenters.  (An ast reading of the sources, like ../shared/tools/import_layers.py.)"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "thesis1"

#: Lower numbers are lower layers; a module may import its own layer (within its own package)
#: or any layer below.
LAYERS = (
    ("thesis1.choices", "thesis1.numbers"),       # plain Python, no imports of thesis1
    ("thesis1.poles", "thesis1.io", "thesis1.printable"),
    ("thesis1.bearing", "thesis1.simulate", "thesis1.canonical"),
    ("thesis1.system",),
    ("thesis1.model",),
    ("thesis1.placement",),
    ("thesis1.stages",),
    ("thesis1.analysis",),
    ("thesis1.present",),
    ("thesis1.app",),
    ("thesis1.cli",),
)
#: Third-party packages only the terminal layers may import.
APP_ONLY = {"textual", "textual_plotext"}


def _modules() -> dict[str, tuple[Path, bool]]:
    mods = {}
    for f in sorted(PACKAGE.rglob("*.py")):
        parts = list(f.relative_to(PACKAGE.parent).with_suffix("").parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        mods[".".join(parts)] = (f, is_pkg)
    return mods


def _graph() -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    mods = _modules()

    def resolve(name: str) -> str | None:
        while name and name not in mods:
            name = name.rpartition(".")[0]
        return name or None

    edges: dict[str, set[str]] = {m: set() for m in mods}
    external: dict[str, set[str]] = {m: set() for m in mods}
    for m, (f, is_pkg) in mods.items():
        base = m if is_pkg else m.rpartition(".")[0]
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"), str(f))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    b = base
                    for _ in range(node.level - 1):
                        b = b.rpartition(".")[0]
                    mod = f"{b}.{node.module}" if node.module else b
                else:
                    mod = node.module or ""
                targets = [f"{mod}.{a.name}" for a in node.names] + [mod]
            else:
                continue
            for t in targets:
                if t.split(".")[0] != "thesis1":
                    external[m].add(t.split(".")[0])
                    continue
                r = resolve(t)
                # a package's __init__ re-exporting its own submodules is not a dependency
                # (``from .. import canonical`` names thesis1.canonical, not the root package)
                if r and r not in (m, "thesis1") and not (is_pkg and r.startswith(m + ".")):
                    edges[m].add(r)
    return edges, external


def _layer(module: str) -> int | None:
    for i, group in enumerate(LAYERS):
        if any(module == g or module.startswith(g + ".") for g in group):
            return i
    return None


def test_every_module_has_a_layer():
    edges, _ = _graph()
    unplaced = [m for m in edges if m != "thesis1" and _layer(m) is None]
    assert unplaced == []


def test_no_import_cycles():
    edges, _ = _graph()
    cycles, state = [], {}

    def visit(m: str, stack: list[str]) -> None:
        state[m] = 1
        for t in sorted(edges[m]):
            if state.get(t) == 1:
                cycles.append(stack[stack.index(t):] + [t])
            elif t not in state:
                visit(t, stack + [t])
        state[m] = 2

    for m in sorted(edges):
        if m not in state:
            visit(m, [m])
    assert cycles == []


def test_layers_import_only_downwards():
    edges, _ = _graph()
    breaches = [f"{m} -> {t}" for m, ts in edges.items() for t in ts
                if m != "thesis1" and t != "thesis1" and _layer(t) > _layer(m)]
    assert breaches == []


def test_only_the_app_and_the_cli_import_textual():
    _, external = _graph()
    breaches = [f"{m} imports {x}" for m, xs in external.items() for x in xs & APP_ONLY
                if _layer(m) < _layer("thesis1.app")]
    assert breaches == []


@pytest.mark.parametrize("layer", ["thesis1.poles", "thesis1.system", "thesis1.stages",
                                   "thesis1.placement"])
def test_engine_never_reaches_the_presenters_or_the_app(layer):
    edges, _ = _graph()
    bad = [f"{m} -> {t}" for m, ts in edges.items() if _layer(m) == _layer(layer) for t in ts
           if _layer(t) >= _layer("thesis1.present")]
    assert bad == []


@pytest.mark.parametrize("module", ["thesis1.choices", "thesis1.numbers"])
def test_the_bottom_modules_import_nothing(module):
    """The choice tuples and the number formatters are plain Python: the schema, the command
    line's parser and the app's menu use them without loading numpy."""
    edges, external = _graph()
    assert edges[module] == set()
    assert external[module] <= {"__future__", "typing"}
