"""Models back to TOML: the edited ``[[model]]`` tables updated in place, comments kept.

The app edits a model through :meth:`thesis1.models.Model.with_values`; saving writes the new
values into the file the models came from (or into a new file), changing only the values that
differ.  Everything else in the file — comments, blank lines, key order, the way a number was
written, the other models — stays as it was.  This is tomlkit's job: it parses TOML into a
document that remembers its layout.

The text is checked before it is written: it must load back through
:func:`thesis1.models.parse_models` to exactly the models being saved, or nothing is written.
The file is replaced atomically (:func:`thesis1.report.atomic_write`).

Plain module: no Textual import.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

import tomlkit
from tomlkit.items import AoT, Array, InlineTable, Item, Table

from .models import Model, ModelError, parse_models, parse_pole
from .report import atomic_write

__all__ = ["updated_text", "save_models", "new_document"]


def _same(old: Any, new: Any) -> bool:
    """Whether a value in the file already means ``new`` (so it must not be rewritten)."""
    if isinstance(new, (list, tuple)) and len(new) == 1 and isinstance(old, (int, float)):
        return _same(old, new[0])  # `reference = 1.0` is read as [1.0]
    if isinstance(old, bool) or isinstance(new, bool):
        return type(old) is type(new) and old == new
    if isinstance(old, (int, float)) and isinstance(new, (int, float)):
        return float(old) == float(new)
    if isinstance(old, (str, int, float)) and isinstance(new, (str, int, float)):
        # Poles: "-1+0.5j" and -1.25 are written either way; compare what they mean.
        if isinstance(old, str) and isinstance(new, str) and old == new:
            return True
        try:
            return parse_pole(old) == parse_pole(new)
        except ValueError:
            return False
    if isinstance(old, (list, tuple)) and isinstance(new, (list, tuple)):
        return len(old) == len(new) and all(_same(a, b) for a, b in zip(old, new))
    if isinstance(old, dict) and isinstance(new, dict):
        return old.keys() == new.keys() and all(_same(old[k], new[k]) for k in old)
    return old == new


def _plain(value: Any) -> Any:
    """A tomlkit item as plain Python data."""
    return value.unwrap() if isinstance(value, Item) else value


def _keep_comment_column(container: Any, key: Any, old_item: Any) -> None:
    """After replacing ``container[key]``, keep its end-of-line comment where it was."""
    if not isinstance(container, (Table, InlineTable)):
        return
    new_item = container.item(key)
    if not isinstance(old_item, Item) or not isinstance(new_item, Item):
        return
    if not old_item.trivia.comment:
        return
    grow = len(new_item.as_string()) - len(old_item.as_string())
    ws = old_item.trivia.comment_ws
    if grow > 0:
        ws = " " * max(1, len(ws) - grow)
    elif grow < 0:
        ws = ws + " " * (-grow)
    new_item.trivia.comment = old_item.trivia.comment
    new_item.trivia.comment_ws = ws


def _update(container: Any, key: Any, new: Any) -> None:
    """Set ``container[key]`` to ``new``, touching only the parts that differ."""
    old = container.item(key) if isinstance(container, (Table, InlineTable)) else container[key]
    if _same(_plain(old), new):
        return
    if isinstance(old, Array) and isinstance(new, list) and len(old) == len(new):
        for i, value in enumerate(new):
            _update(old, i, value)
        return
    if isinstance(old, (InlineTable, Table)) and isinstance(new, dict) \
            and set(old.keys()) == set(new.keys()):
        for k, value in new.items():
            _update(old, k, value)
        return
    container[key] = _toml_value(new)
    _keep_comment_column(container, key, old)


def _toml_value(value: Any) -> Any:
    """Plain data as tomlkit wants it: nested lists of rows stay on one line, as in the file."""
    if isinstance(value, dict):
        t = tomlkit.inline_table()
        for k, v in value.items():
            t[k] = _toml_value(v)
        return t
    if isinstance(value, (list, tuple)):
        a = tomlkit.array()
        for v in value:
            a.append(_toml_value(v))
        return a
    return value


_DEFAULTS = {"numerical_output": True, "graphical_output": True, "plotter_output": False,
             "angle_unit": "deg"}


def _is_default(key: str, value: Any) -> bool:
    """Whether leaving ``key`` out of a table means ``value`` (models.py's defaults)."""
    return key in _DEFAULTS and value == _DEFAULTS[key]


def _update_table(table: Any, model: Model) -> None:
    """Write ``model`` into its ``[[model]]`` table in place."""
    data = model.to_dict()
    if "poles" in data and "pole_sets" in table:
        # One pole set written as a list of sets, as the file did.
        data = {("pole_sets" if k == "poles" else k): ([v] if k == "poles" else v)
                for k, v in data.items()}
    # One model holds either `poles` or `pole_sets`; drop the one it no longer uses.
    for key in ("poles", "pole_sets"):
        if key in table and key not in data:
            del table[key]
    for key, value in data.items():
        if key in table:
            _update(table, key, value)
        elif not _is_default(key, value):
            table[key] = _toml_value(value)
    # Keys that to_dict() leaves out hold their default (selection = "rows", film = "pi", …):
    # the model was read from this table and the app edits none of them, so they stay.


def new_document(models: Sequence[Model]) -> str:
    """A fresh models file holding ``models`` (for models that come from nowhere)."""
    doc = tomlkit.document()
    aot = tomlkit.aot()
    for m in models:
        t = tomlkit.table()
        for key, value in m.to_dict().items():
            t[key] = _toml_value(value)
        aot.append(t)
    doc["model"] = aot
    return tomlkit.dumps(doc)


def updated_text(text: str, models: Sequence[Model], path: str | None = None) -> str:
    """The TOML ``text`` with the ``[[model]]`` tables of ``models`` (found by name) updated.

    Models not in the text are appended as new tables.  Raises :class:`ModelError` when the
    text is not a models file, or when the result would not load back to ``models``.
    """
    try:
        doc = tomlkit.parse(text)
    except Exception as e:  # tomlkit's ParseError and friends
        raise ModelError(f"TOML syntax error: {e}", path=path) from None
    tables = doc.get("model")
    if tables is None:
        tables = tomlkit.aot()
        doc["model"] = tables
    if not isinstance(tables, AoT):
        raise ModelError("expected [[model]] tables (an array of tables)", path=path,
                         field="model")
    by_name = {str(t.get("name")): t for t in tables}
    for m in models:
        if m.name in by_name:
            _update_table(by_name[m.name], m)
        else:
            t = tomlkit.table()
            for key, value in m.to_dict().items():
                t[key] = _toml_value(value)
            tables.append(t)
    out = tomlkit.dumps(doc)
    _check_round_trip(out, models, path)
    return out


def _check_round_trip(text: str, models: Sequence[Model], path: str | None) -> None:
    loaded = {m.name: m for m in parse_models(text, path)}
    for m in models:
        back = loaded.get(m.name)
        if back != m:
            raise ModelError("the written file would not load back to the same parameters "
                             "(nothing was written)", path=path, model=m.name)


def save_models(source: str | Path | None, models: Sequence[Model],
                target: str | Path | None = None) -> Path:
    """Write ``models`` into the file ``source`` (or into ``target``, a copy of ``source`` with
    the models updated) atomically; returns the path written.

    ``source`` may be None (no file yet): then ``target`` gets a fresh document.  Raises
    :class:`ModelError` naming the file when it cannot be read, parsed or written.
    """
    dest = Path(target if target is not None else source)
    if source is not None and Path(source).exists():
        try:
            text = Path(source).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            raise ModelError(f"cannot read: {getattr(e, 'strerror', None) or e}",
                             path=str(source)) from None
        out = updated_text(text, models, str(dest))
    else:
        out = new_document(models)
        _check_round_trip(out, models, str(dest))
    if dest.is_dir():
        raise ModelError("is a directory, not a models file", path=str(dest))
    try:
        atomic_write(dest, out)
    except OSError as e:
        raise ModelError(f"cannot write: {e.strerror or e}", path=str(dest)) from None
    return dest
