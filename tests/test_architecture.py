"""The import graph of thesis1, every import (module level and inside functions): no cycles, and
each layer imports only the layers below it — the data flows one way, model → System → stages →
results → presenters.  (An ast reading of the sources, like ../shared/tools/import_layers.py.)"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "thesis1"

#: Lower numbers are lower layers; a module may import its own layer (within its own package)
#: or any layer below.
LAYERS = (
    ("thesis1.choices", "thesis1.numbers", "thesis1.specs",    # plain Python: no thesis1 imports
     "thesis1.findings", "thesis1.stage_order", "thesis1.conjugate", "thesis1.run_defaults"),
    ("thesis1.poles", "thesis1.io", "thesis1.printable", "thesis1.output_set",
     "thesis1.step_info"),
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


#: The app's modules without Textual (the menu's rows, what an edit means, how typed text is
#: read and kept as typed, the session, the engine's runner): tested and reused without a
#: terminal, so they import neither Textual nor the app's widgets, screens and App.
APP_PLAIN = ("thesis1.app.menu_rows", "thesis1.app.edit_parse", "thesis1.app.edits",
             "thesis1.app.typed", "thesis1.app.session", "thesis1.app.engine",
             "thesis1.app.hangup")


@pytest.mark.parametrize("module", APP_PLAIN)
def test_the_plain_app_modules_import_no_textual_nor_the_widgets(module):
    edges, external = _graph()
    assert module in edges
    assert not external[module] & (APP_ONLY | {"rich"})
    reached, todo = set(), [module]
    while todo:                              # what it imports, directly or not, in the app
        for t in edges[todo.pop()]:
            if t.startswith("thesis1.app.") and t not in reached:
                reached.add(t)
                todo.append(t)
    assert reached <= set(APP_PLAIN), sorted(reached - set(APP_PLAIN))


@pytest.mark.parametrize("layer", ["thesis1.poles", "thesis1.system", "thesis1.stages",
                                   "thesis1.placement"])
def test_engine_never_reaches_the_presenters_or_the_app(layer):
    edges, _ = _graph()
    bad = [f"{m} -> {t}" for m, ts in edges.items() if _layer(m) == _layer(layer) for t in ts
           if _layer(t) >= _layer("thesis1.present")]
    assert bad == []


@pytest.mark.parametrize("module", ["thesis1.choices", "thesis1.numbers", "thesis1.stage_order",
                                    "thesis1.conjugate", "thesis1.run_defaults"])
def test_the_bottom_modules_import_nothing(module):
    """The choice tuples, the number formatters, the stage names, the conjugate check and the
    RUN defaults are plain Python: the schema, the command line's parser, a models file's
    check and the app's menu and stage bar use them without loading numpy."""
    edges, external = _graph()
    assert edges[module] == set()
    assert external[module] <= {"__future__", "typing", "math", "bisect", "collections"}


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


# -- one settling time (issue 24 §2) --------------------------------------------------------

#: The modules that measure a response's settling, each through thesis1.step_info.
SETTLING_USERS = ("thesis1.stages.run1", "thesis1.stages.run2", "thesis1.stages.eigen",
                  "thesis1.analysis.compare", "thesis1.analysis.measures",
                  "thesis1.present.plots.windows")


def _sources() -> dict[str, ast.Module]:
    return {m: ast.parse(f.read_text(encoding="utf-8"), str(f))
            for m, (f, _) in _modules().items()}


def test_the_settling_time_is_defined_once_and_used_by_all_its_users():
    """step_info alone assigns SETTLING_BAND; every module defining a function about settling
    (``*settl*``) imports thesis1.step_info; each user of the measure imports it."""
    edges, _ = _graph()
    trees = _sources()
    bands = sorted(m for m, tree in trees.items() for node in ast.walk(tree)
                   if isinstance(node, (ast.Assign, ast.AnnAssign))
                   and any(isinstance(t, ast.Name) and t.id == "SETTLING_BAND"
                           for t in (node.targets if isinstance(node, ast.Assign)
                                     else [node.target])))
    assert bands == ["thesis1.step_info"]
    definers = {m for m, tree in trees.items() for node in ast.walk(tree)
                if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
                and "settl" in node.name.lower()}
    assert "thesis1.step_info" in definers and "thesis1.present.plots.windows" in definers
    # (thesis1.specs, the bottom layer, has the design formula t_s = 4/(ζωn): step_info
    # imports its constant)
    assert sorted(m for m in definers - {"thesis1.step_info"}
                  if "thesis1.step_info" not in edges[m]
                  and m not in edges["thesis1.step_info"]) == []
    assert [m for m in SETTLING_USERS if "thesis1.step_info" not in edges[m]] == []


# -- findings are data (issue 24 §1) -------------------------------------------------------

#: Names whose text no consumer may take apart: the run's error and the findings.
_FINDING_NAMES = ("error", "warning", "note", "verdict")
_PARSING = {"split", "rsplit", "partition", "rpartition", "startswith", "endswith"}


def _outside_present(m: str) -> bool:
    return not (m == "thesis1.present" or m.startswith("thesis1.present."))


def _parses_a_finding(tree: ast.AST) -> list[str]:
    """``x.error.split(…)``, ``w.startswith(…)`` on a name or attribute that speaks of an error,
    a warning, a note or a verdict, and ``… in run.error`` / ``… in str(w)`` — reading words."""
    def named(node: ast.AST) -> bool:
        while isinstance(node, (ast.Call, ast.Subscript)):
            if isinstance(node, ast.Subscript):
                node = node.value
            elif isinstance(node.func, ast.Name) and node.func.id == "str" and node.args:
                node = node.args[0]
            else:
                break
        name = node.attr if isinstance(node, ast.Attribute) else \
            node.id if isinstance(node, ast.Name) else ""
        return any(k in name.lower() for k in _FINDING_NAMES)

    # a loop or comprehension variable over the findings speaks of them too (``for n in notes``)
    bound = {n.target.id for n in ast.walk(tree)
             if isinstance(n, (ast.comprehension, ast.For)) and isinstance(n.target, ast.Name)
             and named(n.iter)}

    def speaks(node: ast.AST) -> bool:
        return named(node) or (isinstance(node, ast.Name) and node.id in bound)

    bad = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
                and node.func.attr in _PARSING and speaks(node.func.value):
            bad.append(f"line {node.lineno}: .{node.func.attr}() on {ast.unparse(node.func.value)}")
        elif isinstance(node, ast.Compare) and any(isinstance(o, (ast.In, ast.NotIn))
                                                   for o in node.ops) \
                and isinstance(node.left, ast.Constant) and isinstance(node.left.value, str) \
                and any(speaks(c) for c in node.comparators):
            bad.append(f"line {node.lineno}: {ast.unparse(node)}")
    return bad


def test_no_consumer_outside_the_presenters_formats_or_parses_a_finding():
    """Outside present/, nothing imports finding_text (the words are the presenters'), and
    nothing splits, partitions or prefix-matches an error, warning, note or verdict, nor looks
    for words in one: readers test ``f.stage``, ``f.code`` and ``f.values``."""
    names = _imported_names()
    trees = _sources()
    words = sorted(m for m, ns in names.items() if _outside_present(m)
                   and any(n.endswith(".finding_text") for n in ns))
    assert words == []
    parsing = sorted(f"{m} {b}" for m, tree in trees.items() if _outside_present(m)
                     for b in _parses_a_finding(tree))
    assert parsing == []


def test_the_finding_check_sees_what_it_looks_for():
    """The check above can fail: it flags the banner's old ``run.error.split(":", 1)``,
    compare's old ``n.startswith("K by ")`` and ``"do NOT match" in coe.verdict``."""
    for src in ('head = run.error.split(":", 1)[0]',
                'notes = [n for n in g.notes if not n.startswith("K by ")]',
                'ok = "do NOT match" in coe.verdict',
                'ok = "x" in str(r.warnings[0])'):
        assert _parses_a_finding(ast.parse(src)), src
    assert _parses_a_finding(ast.parse('f.code == "overflow" and f.stage == "RUN1"')) == []


def test_the_analysis_layer_speaks_no_command_line_flags():
    """A flag name ("--steps") is the CLI's word: analysis/ and the engine raise typed errors
    with the field (analysis.sweep.SweepRangeError) and cli/ words them (review 3, §1.1)."""
    trees = _sources()
    flags = []
    for m, tree in trees.items():
        if not m.startswith(("thesis1.analysis", "thesis1.stages", "thesis1.step_info",
                             "thesis1.findings", "thesis1.poles")):
            continue
        docs = {id(n.value) for n in ast.walk(tree) if isinstance(n, ast.Expr)}
        flags += [f"{m}:{node.lineno} {node.value!r}" for node in ast.walk(tree)
                  if isinstance(node, ast.Constant) and isinstance(node.value, str)
                  and id(node) not in docs and re.search(r"(^|\s)--[a-z]", node.value)]
    assert flags == []
