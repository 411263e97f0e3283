"""thesis1 (its code, its tests and its benchmarks) uses Textual, Rich, plotext and tomlkit
through their public API only.

How it is checked, precisely (a grep for ``._`` would flag thesis1's own helpers and miss an
override):

1. An AST walk over every module of ``thesis1/``, ``tests/`` and ``benchmarks/``: an
   attribute access ``x._name`` (not a dunder) is resolved where it can be — on ``self`` or
   ``cls`` it must be defined by a class of the same module or by thesis1; on a thesis1
   module, by thesis1; on anything else (``widget._width``, ``app._notifications``) it is
   another library's private member, even when thesis1 happens to define a name like it.
   The few known exceptions are listed with their reason (:data:`KNOWN_EXCEPTIONS`).
2. No import of a private module or name (``textual.widgets._toast``, ``_character_to_key``).
3. No class of the app defines (overrides) a private member that a base class outside thesis1
   has (``_watch__list_visible``), nor assigns one in ``__init__`` (``self._width`` on a
   widget whose Textual base has ``_width``).
"""

from __future__ import annotations

import ast
import functools
import importlib
import inspect
import pkgutil
import textwrap
from pathlib import Path

import pytest

import thesis1

ROOT = Path(thesis1.__file__).parent
CHECKED = sorted(ROOT.rglob("*.py")) + sorted((ROOT.parent / "tests").rglob("*.py")) + \
    sorted((ROOT.parent / "benchmarks").glob("*.py"))
KNOWN_EXCEPTIONS = {
    # tomlkit has no public way to put a key at a given place in a table; toml_edit.py falls
    # back to appending when this private call is not there (see put_in_place_of).
    ("toml_edit.py", "_insert_at"),
    # plotext has no public independent figure (subplots share the global master's size);
    # new_figure makes one the way textual-plotext does, pinned to plotext < 5.4 and tested
    # by test_plot_figure.py (type(plotext.main())() is the fallback, limited to the
    # terminal's size)
    ("figure.py", "plotext._figure"), ("figure.py", "_figure_class"),
    ("figure.py", "_limit_size"),
    ("test_plot_figure.py", "plotext._figure"), ("test_plot_figure.py", "_figure_class"),
    ("test_plot_figure.py", "_global"),
}
#: Private-looking names that are a library's documented API.
PUBLIC = {("os", "_exit"), ("sys", "_getframe")}
#: Modules of the repository's own folders (benchmarks/_common.py).
#: ``tests`` itself too: its folders are packages (``from tests.pilot_helpers import …``).
LOCAL_MODULES = {p.stem for folder in ("tests", "benchmarks")
                 for p in (ROOT.parent / folder).rglob("*.py")} | {"tests"}


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


@functools.lru_cache(maxsize=None)
def _tree(path: Path) -> ast.Module:
    """The parsed module at ``path`` (each file is read and parsed once per test process)."""
    return ast.parse(path.read_text(encoding="utf-8"))


@functools.lru_cache(maxsize=1)
def _own_names() -> frozenset[str]:
    """Every private name thesis1 defines anywhere: defs, classes, assigned attributes."""
    names: set[str] = set()
    for path in ROOT.rglob("*.py"):
        tree = _tree(path)
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                names.add(node.name)
            elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
                names.add(node.attr)
            elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
                names.add(node.id)
            elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                names.add(node.target.id)
    return frozenset(n for n in names if _private(n))


def _own_module(module: str, level: int) -> bool:
    return level > 0 or module == "thesis1" or module.startswith("thesis1.") or \
        module.split(".")[0] in LOCAL_MODULES


def _class_names(cls: ast.ClassDef) -> set[str]:
    """What a class defines: its defs, its class-level names, what it assigns to self/cls."""
    names = {n.name for n in cls.body if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef,
                                                          ast.ClassDef))}
    names |= {t.id for n in cls.body if isinstance(n, ast.Assign) for t in n.targets
              if isinstance(t, ast.Name)}
    names |= {n.target.id for n in cls.body if isinstance(n, ast.AnnAssign)
              and isinstance(n.target, ast.Name)}
    names |= {n.attr for n in ast.walk(cls) if isinstance(n, ast.Attribute)
              and isinstance(n.ctx, ast.Store) and isinstance(n.value, ast.Name)
              and n.value.id in ("self", "cls")}
    return names


def _uses(path: Path, own: set[str] | None = None):
    """(line, name) of each private name ``path`` uses that may be another library's.

    ``x._name`` is resolved where it can be: on ``self``/``cls`` it must be defined by a
    class of the same module (a private name of Textual's that thesis1 happens to define
    elsewhere — ``_width`` — no longer passes); on a thesis1 module imported by name, by
    thesis1 (``own``); on anything else (``widget._width``, ``app._notifications``) it is
    flagged.  Imports: a private module or name of another package is flagged; thesis1's own
    private helpers imported by its tests are not."""
    own = own or set()
    tree = _tree(path)
    in_module = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ClassDef):
            in_module |= _class_names(node)
    own_modules = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and _own_module(node.module or "", node.level):
            own_modules |= {a.asname or a.name for a in node.names}
        elif isinstance(node, ast.Import):
            own_modules |= {(a.asname or a.name).split(".")[0] for a in node.names
                            if a.name.split(".")[0] in ("thesis1", *LOCAL_MODULES)}
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and _private(node.attr):
            base = node.value
            if isinstance(base, ast.Name) and (base.id, node.attr) in PUBLIC:
                continue
            if isinstance(base, ast.Name) and base.id in ("self", "cls"):
                if node.attr not in in_module and node.attr not in own:
                    yield node.lineno, node.attr
            elif isinstance(base, ast.Name) and base.id in own_modules:
                if node.attr not in own:
                    yield node.lineno, node.attr
            elif isinstance(base, ast.Attribute) and isinstance(base.value, ast.Name) and \
                    base.value.id in own_modules and node.attr in own:
                continue                            # thesis1.app.engine._child
            else:
                yield node.lineno, node.attr
        elif isinstance(node, ast.ImportFrom):
            module = node.module or ""
            if _own_module(module, node.level):
                continue
            if any(_private(part) for part in module.split(".")):
                yield node.lineno, module
            for alias in node.names:
                if _private(alias.name):
                    yield node.lineno, alias.name
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if any(_private(part) for part in alias.name.split(".")) and \
                        not alias.name.startswith("thesis1."):
                    yield node.lineno, alias.name


def test_no_private_member_of_another_library_is_used():
    own = _own_names()
    found = [f"{p.relative_to(ROOT.parent)}:{line}: {name}" for p in CHECKED
             for line, name in _uses(p, own)
             if (p.name, name) not in KNOWN_EXCEPTIONS]
    assert found == []


def test_the_check_would_catch_what_the_app_used_to_do(tmp_path):
    """The walk flags the kinds of use the app and its tests had (so the test above can
    fail), a private name of Textual's that thesis1 also defines (``_width``) included; a
    ``self._x`` only thesis1 defines, ``os._exit`` and thesis1's own helpers pass."""
    bad = tmp_path / "bad.py"
    bad.write_text("from textual.keys import _character_to_key\n"
                   "from textual.widgets._toast import ToastRack\n"
                   "def f(app, menu, widget):\n"
                   "    app._begin_batch()\n"
                   "    widget._width\n"
                   "    app._notifications\n"
                   "    return menu._bindings.key_to_bindings\n"
                   "class W:\n"
                   "    def g(self):\n"
                   "        os._exit(0)\n"
                   "        self._own = 1\n"
                   "        return self._compositor, self._own\n")
    names = [n for _, n in _uses(bad, _own_names())]
    assert sorted(names) == sorted(["_character_to_key", "textual.widgets._toast",
                                    "_begin_batch", "_width", "_notifications", "_bindings",
                                    "_compositor"])


def _app_classes():
    pytest.importorskip("textual")
    import thesis1.app as app

    for info in pkgutil.iter_modules(app.__path__):
        module = importlib.import_module(f"thesis1.app.{info.name}")
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if cls.__module__ == module.__name__:
                yield cls


def test_no_app_class_overrides_or_shadows_a_private_member_of_its_bases():
    clashes = []
    for cls in _app_classes():
        foreign = [b for b in cls.__mro__[1:] if not b.__module__.startswith("thesis1")]
        try:
            tree = ast.parse(textwrap.dedent(inspect.getsource(cls)))
        except (OSError, TypeError):
            continue
        body = tree.body[0].body
        mine = {n.name for n in body if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))}
        mine |= {t.id for n in body if isinstance(n, ast.Assign) for t in n.targets
                 if isinstance(t, ast.Name)}
        mine |= {n.target.id for n in body if isinstance(n, ast.AnnAssign)
                 and isinstance(n.target, ast.Name)}
        mine |= {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)
                 and isinstance(n.ctx, ast.Store) and isinstance(n.value, ast.Name)
                 and n.value.id == "self"}
        for name in sorted(n for n in mine if _private(n)):
            for base in foreign:
                if name in vars(base) or name in _assigned(base):
                    clashes.append(f"{cls.__name__}.{name} (in {base.__module__}."
                                   f"{base.__name__})")
    assert clashes == []


@functools.lru_cache(maxsize=None)
def _assigned(base: type) -> frozenset[str]:
    """The ``self.<name>`` that ``base``'s own source assigns."""
    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(base)))
    except (OSError, TypeError, SyntaxError):
        return frozenset()
    return frozenset(n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)
                     and isinstance(n.ctx, ast.Store) and isinstance(n.value, ast.Name)
                     and n.value.id == "self")
