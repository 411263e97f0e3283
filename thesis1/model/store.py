"""Models back to TOML: the edited ``[[model]]`` tables updated in place, comments kept.

The app edits a model through :meth:`thesis1.model.Model.with_values`; saving writes the new
values into the file the models came from (or into a new file), changing only the values that
differ.  Everything else in the file stays as it was: comments, blank lines, key order, the
other models, and the way each unchanged value was written (``1e-3`` stays ``1e-3``, ``6`` for
numerical output stays ``6``, a pole list keeps its order).  A value is unchanged when the
table as the file holds it validates to the same thing.  New numbers are written in their
shortest form (``-1.1``, never ``-1.1000000000000001``).  This is tomlkit's job: it parses
TOML into a document that remembers its layout.

The text is checked before it is written: it must load back through
:func:`thesis1.model.parse_models` to exactly the models being saved, or nothing is written.
The file is replaced atomically, keeping its permissions (a new file gets what ``open()``
would give under the umask), its UTF-8 BOM and its line endings if it had them; a symbolic
link stays a link and its target is updated.

Plain module: no Textual import.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Sequence

import tomlkit
from tomlkit.items import AoT, Array, InlineTable, Item, Table

from ..io import atomic_write
from .errors import ModelError
from .load import parse_models
from .model import Model, build_model
from .read import decode_models, read_models_bytes
from .schema import DEFAULTS, EXCLUSIVE, FIELD, Field, parse_pole

__all__ = ["updated_text", "save_models", "new_document", "write_keeping_mode"]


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


def _shift_comment(item: Any, grow: int) -> None:
    """After ``item`` grew by ``grow`` characters in place, keep its end-of-line comment where
    it was (at least one space before it)."""
    if not isinstance(item, Item) or not item.trivia.comment or not grow:
        return
    ws = item.trivia.comment_ws
    item.trivia.comment_ws = " " * max(1, len(ws) - grow) if grow > 0 else ws + " " * -grow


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


def _is_default_text(spec: Field | None, value: Any) -> bool:
    """Whether ``value`` (as the file holds it) is what leaving the key out means."""
    return spec is not None and spec.default is not None and _same(_plain(value), spec.default)


def _update(container: Any, key: Any, new: Any, spec: Field | None = None) -> None:
    """Set ``container[key]`` to ``new``, touching only the parts that differ.

    Arrays are updated element by element (grown or shortened at the end), tables key by key
    (a key the new value leaves out goes, unless it spells the default); whatever already
    means the new value keeps its text.
    """
    old = container.item(key) if isinstance(container, (Table, InlineTable)) else container[key]
    if _same(_plain(old), new):
        return
    if isinstance(old, Array) and isinstance(new, list):
        for i, value in enumerate(new[: len(old)]):
            _update(old, i, value)
        while len(old) > len(new):
            del old[len(old) - 1]
        for value in new[len(old):]:
            old.append(_toml_value(value))
        return
    if isinstance(old, (InlineTable, Table)) and isinstance(new, dict):
        subs = {f.key: f for f in spec.keys} if spec is not None else {}
        gone = [k for k in old.keys() if k not in new and not _is_default_text(subs.get(k),
                                                                                old[k])]
        added = [k for k in new if k not in old]
        for k, value in new.items():
            if k in old:
                _update(old, k, value, subs.get(k))
        if isinstance(old, InlineTable) and (gone or added):
            # Rebuilt from the items' own text (unchanged ones keep their spelling): adding to
            # or deleting from an inline table in place leaves stray spaces and commas.
            pairs = [(k, old.item(k).as_string().strip()) for k in old.keys() if k not in gone]
            pairs += [(k, _text(new[k])) for k in added]
            container[key] = _inline(pairs, padded=old.as_string().startswith("{ "))
            _keep_comment_column(container, key, old)
            return
        width = len(old.as_string())
        for k in gone:
            del old[k]
        for k in added:
            old[k] = _toml_value(new[k])
        _shift_comment(old, len(old.as_string()) - width)
        return
    container[key] = _toml_value(new)
    _keep_comment_column(container, key, old)


def _inline(pairs: Sequence[tuple[str, str]], padded: bool = True) -> InlineTable:
    """An inline table from (key, TOML text) pairs: ``{ a = 1, b = 2 }`` (padded) or
    ``{a = 1, b = 2}``."""
    pad = " " if padded and pairs else ""
    body = ", ".join(f"{k} = {v}" for k, v in pairs)
    return tomlkit.parse(f"x = {{{pad}{body}{pad}}}\n")["x"]


def _text(value: Any) -> str:
    """Plain data as TOML text (numbers in their shortest form)."""
    item = _toml_value(value)
    return (item if isinstance(item, Item) else tomlkit.item(item)).as_string().strip()


def _toml_value(value: Any) -> Any:
    """Plain data as tomlkit wants it: nested lists of rows stay on one line, as in the file;
    tables inline, ``{ a = 1, b = 2 }``."""
    if isinstance(value, dict):
        return _inline([(k, _text(v)) for k, v in value.items()])
    if isinstance(value, (list, tuple)):
        a = tomlkit.array()
        for v in value:
            a.append(_toml_value(v))
        return a
    return value


def _is_default(key: str, value: Any) -> bool:
    """Whether leaving ``key`` out of a table means ``value`` (the schema's defaults): such
    values are not added to a table."""
    return key in DEFAULTS and value == DEFAULTS[key]


def _as_pole_sets(data: dict[str, Any]) -> dict[str, Any]:
    """``poles = [...]`` written as ``pole_sets = [[...]]`` (the file's way), order kept."""
    if "poles" not in data:
        return data
    return {("pole_sets" if k == "poles" else k): ([v] if k == "poles" else v)
            for k, v in data.items()}


def _as_read(table: Any, index: int) -> dict[str, Any] | None:
    """What the table says as it stands (``to_dict`` of its model), or None if it is not valid
    on its own."""
    try:
        return build_model(_plain(table), index).to_dict()
    except (ModelError, TypeError, ValueError, ArithmeticError):
        return None


def _put_in_place_of(table: Any, old_key: str, new_key: str, value: Any) -> None:
    """Replace ``old_key`` by ``new_key`` = ``value`` at the same line, its comment kept."""
    old_item = table.item(old_key)
    body = getattr(getattr(table, "value", None), "body", None)
    at = next((i for i, (k, _) in enumerate(body or ()) if k is not None and k.key == old_key),
              None)
    del table[old_key]
    try:
        table.value._insert_at(at, new_key, value)     # tomlkit's Container (no public insert)
    except (AttributeError, TypeError, ValueError, IndexError):
        table[new_key] = value
    _keep_comment_column(table, new_key, old_item)


def _update_table(table: Any, model: Model, index: int = 0) -> None:
    """Write ``model`` into its ``[[model]]`` table in place."""
    data = model.to_dict()
    before = _as_read(table, index)
    if "pole_sets" in table:
        # One pole set written as a list of sets, as the file did.
        data = _as_pole_sets(data)
        before = None if before is None else _as_pole_sets(before)
    # A model holds one key of each exclusive group (poles, pole_sets, specs; the observer's):
    # the one it now uses takes the place (and the comment) of the one it no longer uses.
    for group in EXCLUSIVE:
        now = next((k for k in group if k in data), None)
        if now is None:
            continue
        for key in [k for k in group if k in table and k != now]:
            if now not in table:
                _put_in_place_of(table, key, now, _toml_value(data[now]))
            else:
                del table[key]
    for key, value in data.items():
        if key in table:
            if before is not None and before.get(key) == value:
                continue                       # unchanged: keep it as the file spells it
            _update(table, key, value, FIELD.get(key))
        elif not _is_default(key, value):
            table[key] = _toml_value(value)
    # Keys the model now leaves out hold their default.  One the file set to something else
    # was changed back: a choice or a switch is written as its default (its comment stays),
    # anything else (a table, C, a description) is removed.
    if before is None:
        return
    for key in [k for k in table.keys() if k in FIELD and k not in data and k in before]:
        spec = FIELD[key]
        if spec.kind in ("choice", "bool") and spec.default is not None:
            _update(table, key, spec.default, spec)
        else:
            del table[key]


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
    except Exception as e:  # tomlkit's ParseError and friends (RecursionError too)
        raise ModelError(f"TOML syntax error: {e}", path=path) from None
    tables = doc.get("model")
    if tables is None:
        tables = tomlkit.aot()
        doc["model"] = tables
    if not isinstance(tables, AoT):
        raise ModelError("expected [[model]] tables (an array of tables)", path=path,
                         field="model")
    by_name = {str(t.get("name")): (i, t) for i, t in enumerate(tables)}
    for m in models:
        if m.name in by_name:
            index, table = by_name[m.name]
            _update_table(table, m, index)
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


def write_keeping_mode(path: str | Path, text: str) -> Path:
    """Replace the file ``path`` by ``text`` atomically, keeping what it was.

    A temporary file beside it, then a rename: the file is either the old one or the new one,
    whole.  An existing file keeps its permission bits (and its group, where allowed); a new
    one is created as ``open()`` creates files (0666 less the umask: 0644 under umask 022).
    A symbolic link is followed: its target is replaced and the link kept.  Returns the path
    of the file written.  Raises OSError.
    """
    real = Path(os.path.realpath(path))
    atomic_write(real, text, durable=True)
    return real


def save_models(source: str | Path | None, models: Sequence[Model],
                target: str | Path | None = None) -> Path:
    """Write ``models`` into the file ``source`` (or into ``target``, a copy of ``source`` with
    the models updated) atomically; returns the path written.

    ``source`` may be None (no file yet): then ``target`` gets a fresh document.  Raises
    :class:`ModelError` naming the file when it cannot be read, parsed or written.
    """
    dest = Path(target if target is not None else source)
    bom, crlf = False, False
    if source is not None and Path(source).exists():
        data = read_models_bytes(source)
        bom = data.startswith(b"\xef\xbb\xbf")
        crlf = b"\r\n" in data
        text = decode_models(data, str(source))
        out = updated_text(text, models, str(dest))
    else:
        out = new_document(models)
        _check_round_trip(out, models, str(dest))
    if dest.is_dir():
        raise ModelError("is a directory, not a models file", path=str(dest))
    if dest.exists() and not dest.is_file():
        raise ModelError("is not a regular file; nothing was written", path=str(dest))
    if crlf:
        out = out.replace("\r\n", "\n").replace("\n", "\r\n")
    if bom:
        out = "\ufeff" + out
    try:
        write_keeping_mode(dest, out)
    except OSError as e:
        raise ModelError(f"cannot write: {e.strerror or e}", path=str(dest)) from None
    return dest
