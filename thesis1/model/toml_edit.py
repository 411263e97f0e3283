"""tomlkit editing of a models file: a value written into a ``[[model]]`` table in place, its
comment, its neighbours and the spelling of everything unchanged kept.

A value is rewritten only when what the file holds does not already mean it (:func:`same`:
``1e-3`` stays ``1e-3``, ``6`` for numerical output stays ``6``, ``"-1+0.5j"`` and
``complex(-1, 0.5)`` are one pole); arrays are updated element by element, tables key by key;
an end-of-line comment keeps its column.  New numbers are written in their shortest form
(``-1.1``, never ``-1.1000000000000001``), a value the user typed as they typed it
(:func:`literal`: ``6e5``).  The three-way merge that decides *what* to write is
:mod:`thesis1.model.merge`; reading and writing the file, :mod:`thesis1.model.store`.

Plain module: no Textual import.
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import tomlkit
from tomlkit.items import AoT, Array, InlineTable, Item, Table

from .errors import ModelError
from .model import Model
from .schema import DEFAULTS, EXCLUSIVE, FIELD, Field, parse_pole

__all__ = ["same", "plain", "toml_value", "is_default", "literal", "write_key", "group_of",
           "slot", "key_name", "put_in_place_of", "parse_document", "new_table"]


def same(old: Any, new: Any) -> bool:
    """Whether a value in the file already means ``new`` (so it must not be rewritten)."""
    if isinstance(new, (list, tuple)) and len(new) == 1 and isinstance(old, (int, float)):
        return same(old, new[0])  # `reference = 1.0` is read as [1.0]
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
        return len(old) == len(new) and all(same(a, b) for a, b in zip(old, new))
    if isinstance(old, dict) and isinstance(new, dict):
        return old.keys() == new.keys() and all(same(old[k], new[k]) for k in old)
    return old == new


def plain(value: Any) -> Any:
    """A tomlkit item as plain Python data."""
    return value.unwrap() if isinstance(value, Item) else value


def _comment_ws(ws: str, grow: int) -> str:
    """The space before an end-of-line comment once the value before it grew by ``grow``
    characters (shrank, if negative): the comment stays in its column (at least one space)."""
    if grow > 0:
        return " " * max(1, len(ws) - grow)
    return ws + " " * -grow


def _shift_comment(item: Any, grow: int) -> None:
    """After ``item`` grew by ``grow`` characters in place, keep its end-of-line comment where
    it was."""
    if isinstance(item, Item) and item.trivia.comment and grow:
        item.trivia.comment_ws = _comment_ws(item.trivia.comment_ws, grow)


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
    new_item.trivia.comment = old_item.trivia.comment
    new_item.trivia.comment_ws = _comment_ws(old_item.trivia.comment_ws, grow)


def _is_default_text(spec: Field | None, value: Any) -> bool:
    """Whether ``value`` (as the file holds it) is what leaving the key out means."""
    return spec is not None and spec.default is not None and same(plain(value), spec.default)


def _update(container: Any, key: Any, new: Any, spec: Field | None = None) -> None:
    """Set ``container[key]`` to ``new``, touching only the parts that differ.

    Arrays are updated element by element (grown or shortened at the end), tables key by key
    (a key the new value leaves out goes, unless it spells the default); whatever already
    means the new value keeps its text.
    """
    old = container.item(key) if isinstance(container, (Table, InlineTable)) else container[key]
    if same(plain(old), new):
        return
    if isinstance(old, Array) and isinstance(new, list):
        for i, value in enumerate(new[: len(old)]):
            _update(old, i, value)
        while len(old) > len(new):
            del old[len(old) - 1]
        for value in new[len(old):]:
            old.append(toml_value(value))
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
            old[k] = toml_value(new[k])
        _shift_comment(old, len(old.as_string()) - width)
        return
    container[key] = toml_value(new)
    _keep_comment_column(container, key, old)


def _inline(pairs: Sequence[tuple[str, str]], padded: bool = True) -> InlineTable:
    """An inline table from (key, TOML text) pairs: ``{ a = 1, b = 2 }`` (padded) or
    ``{a = 1, b = 2}``."""
    pad = " " if padded and pairs else ""
    body = ", ".join(f"{k} = {v}" for k, v in pairs)
    return tomlkit.parse(f"x = {{{pad}{body}{pad}}}\n")["x"]


def _text(value: Any) -> str:
    """Plain data as TOML text (numbers in their shortest form)."""
    item = toml_value(value)
    return (item if isinstance(item, Item) else tomlkit.item(item)).as_string().strip()


def toml_value(value: Any) -> Any:
    """Plain data as tomlkit wants it: nested lists of rows stay on one line, as in the file;
    tables inline, ``{ a = 1, b = 2 }``."""
    if isinstance(value, dict):
        return _inline([(k, _text(v)) for k, v in value.items()])
    if isinstance(value, (list, tuple)):
        a = tomlkit.array()
        for v in value:
            a.append(toml_value(v))
        return a
    return value


def is_default(key: str, value: Any) -> bool:
    """Whether leaving ``key`` out of a table means ``value`` (the schema's defaults): such
    values are not added to a table."""
    return key in DEFAULTS and value == DEFAULTS[key]



def put_in_place_of(table: Any, old_key: str, new_key: str, value: Any) -> None:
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



def group_of(key: str) -> tuple[str, ...]:
    for group in EXCLUSIVE:
        if key in group:
            return group
    return (key,)


def slot(data: Mapping[str, Any], key: str) -> Any:
    """What ``data`` says for ``key``'s exclusive group: (the key used, its value), or None."""
    for k in group_of(key):
        if k in data:
            return (k, data[k])
    return None


def key_name(data: Mapping[str, Any], key: str) -> str:
    """The key of ``key``'s group that ``data`` uses (``specs`` for the poles group of a
    model given by specifications), or ``key``."""
    now = slot(data, key)
    return now[0] if now is not None else key



def literal(text: str | None, value: Any) -> Any:
    """The tomlkit item of ``text`` (what the user typed) when it means ``value``, else None."""
    if not text:
        return None
    try:
        item = tomlkit.parse(f"x = {text}\n")["x"]
    except Exception:
        return None
    return item if same(plain(item), value) else None


def _update_typed(container: Any, key: Any, new: Any, typed: Any) -> None:
    """``_update``, but a leaf that changes is written as ``typed`` has it (same shape)."""
    old = container.item(key) if isinstance(container, (Table, InlineTable)) else container[key]
    if typed is None:
        _update(container, key, new, FIELD.get(key) if isinstance(key, str) else None)
        return
    if same(plain(old), new):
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


def write_key(table: Any, key: str, mine: dict[str, Any], typed: Mapping[str, str]) -> None:
    """Write ``mine``'s value of ``key`` (its exclusive group) into ``table``."""
    group = group_of(key)
    now = slot(mine, key)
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
    item = literal(typed.get(k), value)
    if k in table:
        for other in [o for o in present if o != k]:
            del table[other]
        _update_typed(table, k, value, item)
    elif present:
        put_in_place_of(table, present[0], k, item if item is not None else toml_value(value))
        for other in present[1:]:
            del table[other]
    elif not is_default(k, value):                    # absent already means the default
        table[k] = item if item is not None else toml_value(value)


def parse_document(text: str, path: str | None = None) -> Any:
    """``text`` as a tomlkit document whose ``model`` (if any) is an array of tables; a
    :class:`ModelError` naming ``path`` otherwise."""
    try:
        doc = tomlkit.parse(text)
    except Exception as e:  # tomlkit's ParseError and friends (RecursionError too)
        raise ModelError(f"TOML syntax error: {e}", path=path) from None
    tables = doc.get("model")
    if tables is not None and not isinstance(tables, AoT):
        raise ModelError("expected [[model]] tables (an array of tables)", path=path,
                         field="model")
    return doc


def new_table(model: Model, typed: Mapping[str, str] | None = None) -> Table:
    """A fresh ``[[model]]`` table holding ``model`` (its keys in the schema's order, values
    as typed where ``typed`` has them)."""
    typed = typed or {}
    t = tomlkit.table()
    for key, value in model.to_dict().items():
        item = literal(typed.get(key), value)
        t[key] = item if item is not None else toml_value(value)
    return t
