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
    ("thesis1.choices", "thesis1.numbers", "thesis1.specs",    # plain Python: no thesis1 imports
     "thesis1.findings"),
    ("thesis1.poles", "thesis1.io", "thesis1.printable"),
    ("thesis1.bearing", "thesis1.simulate", "thesis1.canonical", "thesis1.frequency"),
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


def _imported_names() -> dict[str, set[str]]:
    """Module → every ``package.module.name`` it imports by name (``from ..stages import run``
    gives ``thesis1.stages.run``), module level and inside functions, and every attribute it
    reads of a module it imports whole (``from .. import stages`` … ``stages.run``)."""
    mods = _modules()
    out: dict[str, set[str]] = {m: set() for m in mods}
    for m, (f, is_pkg) in mods.items():
        base = m if is_pkg else m.rpartition(".")[0]
        tree = ast.parse(f.read_text(encoding="utf-8"), str(f))
        aliases: dict[str, str] = {}
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                mod = node.module or ""
                if node.level:
                    b = base
                    for _ in range(node.level - 1):
                        b = b.rpartition(".")[0]
                    mod = f"{b}.{mod}" if node.module else b
                for a in node.names:
                    out[m].add(f"{mod}.{a.name}")
                    aliases[a.asname or a.name] = f"{mod}.{a.name}"
            elif isinstance(node, ast.Import):
                for a in node.names:
                    out[m].add(a.name)
                    aliases[a.asname or a.name.split(".")[0]] = a.name if a.asname else \
                        a.name.split(".")[0]
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                    and node.value.id in aliases:
                out[m].add(f"{aliases[node.value.id]}.{node.attr}")
    return out


#: What only the engine's callers (the CLI, the app's worker, analysis) may use: the runner,
#: and the building of a model's System.
STAGE_RUNNER = {"thesis1.stages.run", "thesis1.stages.run_all", "thesis1.stages.PIPELINE",
                "thesis1.stages.system_of", "thesis1.system.System.from_model"}
#: The model validators: reading and checking a models file is the CLI's and the app's.
MODEL_VALIDATORS = ("thesis1.model.load", "thesis1.model.validate", "thesis1.model.validators",
                    "thesis1.models.load_models", "thesis1.models.parse_models",
                    "thesis1.model.load_models", "thesis1.model.parse_models",
                    "thesis1.model.ModelError", "thesis1.model.errors",
                    "thesis1.models.ModelError")


def test_presenters_never_run_the_engine_nor_validate_models():
    """Issue 16: presenters are handed runs and limits — no module under present/ imports the
    stage runner or the model validators (nor raises the model's bad-input error)."""
    names = _imported_names()
    bad = sorted(f"{m} uses {n}" for m, ns in names.items()
                 if m == "thesis1.present" or m.startswith("thesis1.present.")
                 for n in ns
                 if n in STAGE_RUNNER or any(n == v or n.startswith(v + ".")
                                             for v in MODEL_VALIDATORS))
    assert bad == []


def test_the_check_above_sees_what_it_looks_for():
    """The name scan finds a runner import and a module attribute (so the test above can
    fail): cli/run.py imports ``run`` from the stages."""
    names = _imported_names()
    assert "thesis1.stages.run" in names["thesis1.cli.run"]
    assert "thesis1.model.errors.ModelError" in names["thesis1.cli.limits"]


@pytest.mark.parametrize("layer", ["thesis1.stages", "thesis1.placement", "thesis1.specs"])
def test_the_engine_imports_nothing_from_the_presenters(layer):
    edges, _ = _graph()
    bad = sorted(f"{m} -> {t}" for m, ts in edges.items()
                 if m == layer or m.startswith(layer + ".") for t in ts
                 if t == "thesis1.present" or t.startswith("thesis1.present."))
    assert bad == []


def test_the_specs_formulas_sit_in_the_bottom_layer_and_are_shared():
    """thesis1.specs imports nothing of thesis1 (nor numpy); the model and the stages both use
    it, and neither DEIG nor RUN2 reaches into model/ for a formula."""
    edges, external = _graph()
    assert _layer("thesis1.specs") == 0
    assert edges["thesis1.specs"] == set() and external["thesis1.specs"] <= {"math", "typing",
                                                                             "__future__"}
    assert "thesis1.specs" in edges["thesis1.model.schema"]
    assert "thesis1.specs" in edges["thesis1.stages.run2"]
    for stage in ("thesis1.stages.deig", "thesis1.stages.run2"):
        assert not any(t.startswith("thesis1.model") for t in edges[stage]), stage
