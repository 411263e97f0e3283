"""The app uses Textual (and Rich, tomlkit) through their public API only.

How it is checked, precisely (a grep for ``._`` would flag the app's own helpers and miss an
override):

1. An AST walk over every module of ``thesis1/app/`` (and the save pipeline's
   ``thesis1/model/store.py``, ``merge.py``, ``toml_edit.py``, which use tomlkit): every attribute access ``x._name`` (not a dunder) must name something
   thesis1 itself defines — a function, method or class, or an attribute it assigns
   (``self._name = …``, a class-level ``_name = …``) somewhere in ``thesis1/``.  Anything
   else is another library's private member (``_bindings``, ``_unnotify``, ``_begin_batch``…).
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
CHECKED = sorted((ROOT / "app").glob("*.py")) + [ROOT / "model" / f"{m}.py" for m in
                                                  ("store", "merge", "toml_edit")]
KNOWN_EXCEPTIONS = {
    # tomlkit has no public way to put a key at a given place in a table; toml_edit.py falls
    # back to appending when this private call is not there (see put_in_place_of).
    ("toml_edit.py", "_insert_at"),
}


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _own_names() -> set[str]:
    """Every private name thesis1 defines anywhere: defs, classes, assigned attributes."""
    names: set[str] = set()
    for path in ROOT.rglob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                names.add(node.name)
            elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
                names.add(node.attr)
            elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
                names.add(node.id)
            elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                names.add(node.target.id)
    return {n for n in names if _private(n)}


def _uses(path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and _private(node.attr):
            yield node.lineno, node.attr
        elif isinstance(node, ast.ImportFrom):
            module = node.module or ""
            if any(_private(part) for part in module.split(".")):
                yield node.lineno, module
            for alias in node.names:
                if _private(alias.name) and node.level == 0:
                    yield node.lineno, alias.name
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if any(_private(part) for part in alias.name.split(".")):
                    yield node.lineno, alias.name


def test_no_private_member_of_another_library_is_used():
    own = _own_names()
    found = [f"{p.relative_to(ROOT)}:{line}: {name}" for p in CHECKED
             for line, name in _uses(p)
             if name not in own and (p.name, name) not in KNOWN_EXCEPTIONS]
    assert found == []


def test_the_check_would_catch_what_the_app_used_to_do(tmp_path):
    """The walk flags the kinds of use the app had (so the test above can fail)."""
    bad = tmp_path / "bad.py"
    bad.write_text("from textual.keys import _character_to_key\n"
                   "from textual.widgets._toast import ToastRack\n"
                   "def f(app, menu):\n"
                   "    app._begin_batch()\n"
                   "    return menu._bindings.key_to_bindings\n")
    own = _own_names()
    names = [n for _, n in _uses(bad) if n not in own]
    assert names == ["_character_to_key", "textual.widgets._toast", "_begin_batch",
                     "_bindings"] or sorted(names) == sorted(
        ["_character_to_key", "textual.widgets._toast", "_begin_batch", "_bindings"])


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
