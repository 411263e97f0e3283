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

import contextlib
import difflib
import os
import re
import stat
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import tomlkit
from tomlkit.items import AoT, Array, InlineTable, Item, Table

from ..io import atomic_write, temp_beside
from .errors import ModelError
from .load import parse_models
from .model import Model, build_model
from .read import decode_models, read_models_bytes
from .schema import DEFAULTS, EXCLUSIVE, FIELD, Field, parse_pole

__all__ = ["updated_text", "save_models", "new_document", "write_keeping_mode", "Edit",
           "Conflict", "SaveConflict", "Saved", "save_edits", "edited_keys", "remove_leftovers",
           "write_keeping_owner"]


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


# -- saving an app session: only what was edited, into the file as it is now ----------------

#: How a killed save's temporary file is named (``atomic_write``'s: ``.m.toml.<hex>.tmp``).
def _leftover_pattern(path: Path) -> "re.Pattern[str]":
    return re.compile(re.escape(f".{path.name}.") + r"[0-9a-f]{8,32}\.tmp")


@dataclass(frozen=True)
class Edit:
    """One model of an app session, to be saved.

    ``base`` is the model as the file had it when it was loaded (or last saved); None for a
    model the file did not hold.  ``mine`` is the model now.  ``typed`` holds, for a key the
    user typed a value for, the TOML text of that value as typed (``6e5``, ``-1``,
    ``[-2, -1, "-1+1j", "-1-1j"]``): it is written as it stands when it means the value.
    """

    base: Model | None
    mine: Model
    typed: Mapping[str, str] = field(default_factory=dict)

    @property
    def name(self) -> str:
        return self.mine.name


@dataclass(frozen=True)
class Conflict:
    """An edited key that another program changed in the file too since it was loaded."""

    model: str
    key: str
    base: Any
    mine: Any
    theirs: Any


class SaveConflict(Exception):
    """Saving would overwrite changes made to the file since it was loaded: ``conflicts``."""

    def __init__(self, conflicts: Sequence[Conflict]) -> None:
        super().__init__(f"{len(conflicts)} edited value(s) also changed in the file")
        self.conflicts = tuple(conflicts)


@dataclass(frozen=True)
class Saved:
    """What :func:`save_edits` did: the file written, which keys of which models it wrote
    (``written``: (model, keys)), the models appended, and every model the file now holds
    (``models``, by name: the session's new saved copies)."""

    path: Path
    written: tuple[tuple[str, tuple[str, ...]], ...]
    appended: tuple[str, ...]
    models: Mapping[str, Model]
    taken: tuple[tuple[str, str], ...] = ()

    def summary(self) -> str:
        """One line naming what was written: ``III (viscosity, mass); IV (method)``, and the
        values taken from the file instead (``kept the file's I viscosity``)."""
        parts = [f"{name} ({', '.join(keys)})" for name, keys in self.written]
        parts += [f"{name} (new)" for name in self.appended]
        text = "; ".join(parts) if parts else "nothing"
        if self.taken:
            text += "; kept the file's " + ", ".join(f"{m} {k}" for m, k in self.taken)
        return text


def _group_of(key: str) -> tuple[str, ...]:
    for group in EXCLUSIVE:
        if key in group:
            return group
    return (key,)


def _slot(data: Mapping[str, Any], key: str) -> Any:
    """What ``data`` says for ``key``'s exclusive group: (the key used, its value), or None."""
    for k in _group_of(key):
        if k in data:
            return (k, data[k])
    return None


def _key_name(data: Mapping[str, Any], key: str) -> str:
    """The key of ``key``'s group that ``data`` uses (``specs`` for the poles group of a
    model given by specifications), or ``key``."""
    now = _slot(data, key)
    return now[0] if now is not None else key


def edited_keys(base: Model, mine: Model) -> tuple[str, ...]:
    """The model keys (one per exclusive group: ``poles`` for poles/pole_sets/specs) whose
    values differ between ``base`` and ``mine``, in the schema's order."""
    a, b = base.to_dict(), mine.to_dict()
    out: list[str] = []
    for f in FIELD.values():
        key = _group_of(f.key)[0]
        if key in out or f.key != key:
            continue
        if _slot(a, key) != _slot(b, key):
            out.append(key)
    return tuple(out)


def _table_view(table: Any, index: int) -> dict[str, Any]:
    """What a ``[[model]]`` table says, as :meth:`Model.to_dict` would (its plain data when
    it does not validate on its own)."""
    read = _as_read(table, index)
    if read is not None:
        return read
    plain = _plain(table)
    return dict(plain) if isinstance(plain, dict) else {}


def _literal(text: str | None, value: Any) -> Any:
    """The tomlkit item of ``text`` (what the user typed) when it means ``value``, else None."""
    if not text:
        return None
    try:
        item = tomlkit.parse(f"x = {text}\n")["x"]
    except Exception:
        return None
    return item if _same(_plain(item), value) else None


def _update_typed(container: Any, key: Any, new: Any, typed: Any) -> None:
    """``_update``, but a leaf that changes is written as ``typed`` has it (same shape)."""
    old = container.item(key) if isinstance(container, (Table, InlineTable)) else container[key]
    if typed is None:
        _update(container, key, new, FIELD.get(key) if isinstance(key, str) else None)
        return
    if _same(_plain(old), new):
        return
    if isinstance(old, Array) and isinstance(new, list) and isinstance(typed, Array) \
            and len(typed) == len(new):
        for i, value in enumerate(new[: len(old)]):
            _update_typed(old, i, value, typed[i])
        while len(old) > len(new):
            del old[len(old) - 1]
        for i in range(len(old), len(new)):
            old.append(typed[i])
        return
    container[key] = typed
    _keep_comment_column(container, key, old)


def _write_key(table: Any, key: str, mine: dict[str, Any], typed: Mapping[str, str]) -> None:
    """Write ``mine``'s value of ``key`` (its exclusive group) into ``table``."""
    group = _group_of(key)
    now = _slot(mine, key)
    present = [k for k in group if k in table]
    if now is None:                                    # the model leaves it out now
        spec = FIELD.get(key)
        for k in present:
            if spec is not None and spec.kind in ("choice", "bool") and spec.default is not None:
                _update(table, k, spec.default, spec)
            else:
                del table[k]
        return
    k, value = now
    if k == "poles" and "pole_sets" in table:
        k, value = "pole_sets", [value]                # one set, written as the file did
        typed = {**typed, "pole_sets": f"[{typed['poles']}]"} if "poles" in typed else typed
    item = _literal(typed.get(k), value)
    if k in table:
        for other in [o for o in present if o != k]:
            del table[other]
        _update_typed(table, k, value, item)
    elif present:
        _put_in_place_of(table, present[0], k, item if item is not None else _toml_value(value))
        for other in present[1:]:
            del table[other]
    else:
        table[k] = item if item is not None else _toml_value(value)


def _endings(original: str, out: str) -> str:
    """``out`` with the line endings of ``original`` kept: a line that was there keeps its
    own ending (mixed endings stay mixed); a new line gets the ending of the line it
    replaces, else the file's most common one."""
    old_lines = original.splitlines(keepends=True)
    if not any(line.endswith("\r\n") for line in old_lines):
        return out
    crlf = sum(line.endswith("\r\n") for line in old_lines)
    common = "\r\n" if crlf * 2 >= len(old_lines) else "\n"
    bare = [line.rstrip("\r\n") for line in old_lines]
    new_lines = out.splitlines(keepends=True)
    new_bare = [line.rstrip("\r\n") for line in new_lines]

    def ending(line: str, fallback: str) -> str:
        if line.endswith("\r\n"):
            return "\r\n"
        if line.endswith("\n"):
            return fallback if fallback else "\n"
        return ""

    result: list[str] = []
    matcher = difflib.SequenceMatcher(None, bare, new_bare, autojunk=False)
    for op, i1, i2, j1, j2 in matcher.get_opcodes():
        for j in range(j1, j2):
            if op == "equal":
                src = old_lines[i1 + (j - j1)]
                end = src[len(bare[i1 + (j - j1)]):] or common
                if not new_lines[j].endswith(("\n", "\r")):
                    end = ""
            else:
                i = i1 + (j - j1)
                near = old_lines[i] if i < i2 else None
                end = ending(near, "") if near is not None and near.endswith("\n") else common
                if not new_lines[j].endswith(("\n", "\r")):
                    end = ""
            result.append(new_bare[j] + end)
    return "".join(result)


def remove_leftovers(path: str | Path) -> list[Path]:
    """Delete what a killed save left beside ``path`` (``.m.toml.<hex>.tmp``); the paths
    removed."""
    path = Path(os.path.realpath(path))
    pattern = _leftover_pattern(path)
    removed = []
    try:
        entries = list(path.parent.iterdir())
    except OSError:
        return removed
    for entry in entries:
        if pattern.fullmatch(entry.name) and entry.is_file() and not entry.is_symlink():
            with contextlib.suppress(OSError):
                entry.unlink()
                removed.append(entry)
    return removed


def _refuse_unwritable(path: Path) -> None:
    """One line when ``path`` (an existing file) must not be written: read-only by its mode
    (0444 — even for root), or not writable for this user."""
    st = os.stat(path)
    mode = stat.S_IMODE(st.st_mode)
    if not mode & 0o222:
        raise ModelError(f"is read-only (mode {mode:04o}): not written", path=str(path))
    if not os.access(path, os.W_OK):
        raise ModelError("is not writable for this user: not written", path=str(path))


def write_keeping_owner(path: str | Path, data: bytes) -> Path:
    """Replace ``path`` by ``data``, keeping its mode, owner and group.

    Atomic (a temporary file beside it, then a rename) when the folder takes a new file and
    the owner can be kept; otherwise the file is rewritten in place (its inode, so its owner
    and mode, stay).  A symbolic link is followed.  Returns the path written.
    """
    real = Path(os.path.realpath(path))
    try:
        old = os.stat(real)
    except FileNotFoundError:
        old = None
    if old is None:
        atomic_write(real, data, durable=True)
        return real
    can_chown = os.geteuid() == 0 if hasattr(os, "geteuid") else False
    mine = hasattr(os, "geteuid") and old.st_uid == os.geteuid()
    if (mine or can_chown) and os.access(real.parent, os.W_OK | os.X_OK):
        tmp, fd = temp_beside(real)
        try:
            with os.fdopen(fd, "wb") as f:
                os.fchmod(f.fileno(), stat.S_IMODE(old.st_mode))
                with contextlib.suppress(OSError):
                    os.fchown(f.fileno(), old.st_uid if can_chown else -1, old.st_gid)
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, real)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            raise
        return real
    with open(real, "r+b") as f:                        # someone else's file: in place
        f.write(data)
        f.truncate()
        f.flush()
        os.fsync(f.fileno())
    return real


def _parse(text: str, source: Path) -> Any:
    try:
        doc = tomlkit.parse(text)
    except Exception as e:  # tomlkit's ParseError and friends
        raise ModelError(f"TOML syntax error: {e}", path=str(source)) from None
    tables = doc.get("model")
    if tables is not None and not isinstance(tables, AoT):
        raise ModelError("expected [[model]] tables (an array of tables)", path=str(source),
                         field="model")
    return doc


def _model_tables(text: str, source: Path) -> list[Any]:
    return list(_parse(text, source).get("model") or [])


def save_edits(path: str | Path, edits: Sequence[Edit], target: str | Path | None = None,
               resolve: Mapping[tuple[str, str], str] | None = None) -> Saved:
    """Save an app session into the models file ``path`` as it is *now*.

    The file is read again; of each model only the keys edited in the app (``base`` → ``mine``)
    are written into that text, the rest of it (other models, keys changed by another editor,
    comments, spelling, line endings) stays byte for byte.  A key that was edited and that the
    file also changed since it was loaded is a :class:`Conflict`: unless ``resolve`` maps
    (model, key) to ``"mine"`` or ``"theirs"``, :class:`SaveConflict` is raised and nothing is
    written.  ``target`` (another file) gets the same text; ``path`` is left as it is.

    Raises :class:`ModelError` (one line naming the file) when the file cannot be read,
    parsed or written — a read-only file (mode 0444) is refused, never replaced.
    """
    resolve = dict(resolve or {})
    source = Path(path)
    dest = Path(target) if target is not None else source
    if dest.is_dir():
        raise ModelError("is a directory, not a models file", path=str(dest))
    if dest.exists() and not dest.is_file():
        raise ModelError("is not a regular file; nothing was written", path=str(dest))
    if dest.exists():
        _refuse_unwritable(dest)
    if source.exists():
        data = read_models_bytes(source)
        bom = data.startswith(b"\xef\xbb\xbf")
        text = decode_models(data, str(source))
        raw = (data[3:] if bom else data).decode("utf-8")     # its own line endings
    else:
        bom, text, raw = False, "", ""
    names = {str(t.get("name")) for t in _model_tables(text, source)}
    if text and not text.endswith("\n") and any(e.name not in names for e in edits
                                                 if e.base is None or e.base != e.mine):
        # A model will be appended to a file without a final newline: it starts a line of
        # its own (the last line gets the file's line ending).
        text += "\n"
    doc = _parse(text, source)
    tables = doc.get("model")
    if tables is None:
        tables = tomlkit.aot()
        doc["model"] = tables
    by_name = {str(t.get("name")): (i, t) for i, t in enumerate(tables)}
    conflicts: list[Conflict] = []
    taken: list[tuple[str, str]] = []
    plan: list[tuple[Any, dict[str, Any], list[str], Edit]] = []
    appended: list[Edit] = []
    for edit in edits:
        if edit.name not in by_name:
            if edit.base is None or edit.base != edit.mine:
                appended.append(edit)
            continue
        if edit.base is None:
            continue                  # a model of another file, already in this one: kept
        keys = list(edited_keys(edit.base, edit.mine))
        if not keys:
            continue
        index, table = by_name[edit.name]
        theirs = _table_view(table, index)
        base, mine = edit.base.to_dict(), edit.mine.to_dict()
        write = []
        for key in keys:
            t, b, m = _slot(theirs, key), _slot(base, key), _slot(mine, key)
            if t == m:
                continue                                   # the file already says it
            if t != b:
                choice = resolve.get((edit.name, key))
                if choice is None:
                    conflicts.append(Conflict(edit.name, key, b and b[1], m and m[1],
                                              t and t[1]))
                    continue
                if choice == "theirs":
                    taken.append((edit.name, _key_name(theirs, key)))
                    continue
            write.append(key)
        if write:
            plan.append((table, mine, write, edit))
    if conflicts:
        raise SaveConflict(conflicts)
    for table, mine, keys, edit in plan:
        for key in keys:
            _write_key(table, key, mine, edit.typed)
    for edit in appended:
        t = tomlkit.table()
        for key, value in edit.mine.to_dict().items():
            t[key] = _literal(edit.typed.get(key), value) or _toml_value(value)
        tables.append(t)
    out = tomlkit.dumps(doc)
    out = _endings(raw, out) if raw else out
    try:
        loaded = {m.name: m for m in parse_models(out, str(dest))}
    except ModelError as e:
        raise ModelError(f"the written file would not load ({e}); nothing was written",
                         path=str(dest)) from None
    for table, mine, keys, edit in plan:
        back = loaded.get(edit.name)
        want = back is not None and all(_slot(back.to_dict(), k) == _slot(mine, k)
                                        for k in keys)
        if not want:
            raise ModelError("the written file would not load back to the same parameters "
                             "(nothing was written)", path=str(dest), model=edit.name)
    for edit in appended:
        if loaded.get(edit.name) != edit.mine:
            raise ModelError("the written file would not load back to the same parameters "
                             "(nothing was written)", path=str(dest), model=edit.name)
    written = tuple((edit.name, tuple(_key_name(mine, k) for k in keys))
                    for _, mine, keys, edit in plan)
    payload = (b"\xef\xbb\xbf" if bom else b"") + out.encode("utf-8")
    if out != raw or dest != source:
        try:
            real = write_keeping_owner(dest, payload)
        except OSError as e:
            raise ModelError(f"cannot write: {e.strerror or e}", path=str(dest)) from None
    else:
        real = Path(os.path.realpath(dest))
    return Saved(real, written, tuple(e.name for e in appended), loaded, tuple(taken))
