"""The three-way merge of a save: the models as loaded (base), as edited (mine) and as the file
holds them now (theirs) give the text to write and the questions to ask.

Of each model only the keys edited (base → mine) are written into the file's text as it is
now; the rest of it (other models, keys another editor changed, comments, spelling) stays
byte for byte.  A key that was edited and that the file also changed is a :class:`Conflict`:
unless ``resolve`` maps (model, key) to ``"mine"`` or ``"theirs"``, :class:`SaveConflict` is
raised.  A file that holds no model any more (deleted, emptied) is *recreated*: every model
given is written.  The result is checked: it must load back through
:func:`thesis1.model.parse_models` to what was asked.  Text in, text out: reading and writing
the file is :mod:`thesis1.model.store`'s, the tomlkit editing :mod:`thesis1.model.toml_edit`'s.

Plain module: no Textual import.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import tomlkit

from .errors import ModelError
from .load import parse_models
from .model import Model, build_model
from .schema import FIELD
from .toml_edit import group_of, key_name, new_table, parse_document, plain, slot, write_key

__all__ = ["Edit", "Conflict", "SaveConflict", "Saved", "Merged", "merge", "check",
           "edited_keys", "table_view"]

@dataclass(frozen=True)
class Edit:
    """One model to be saved.

    ``base`` is the model as the file had it when it was loaded (or last saved), or that
    table's :meth:`Model.to_dict` form; None for a model the file did not hold.  ``mine`` is
    the model now.  ``typed`` holds, for a key the user typed a value for, the TOML text of
    that value as typed (``6e5``, ``-1``, ``[-2, -1, "-1+1j", "-1-1j"]``): it is written as it
    stands when it means the value.
    """

    base: Model | Mapping[str, Any] | None
    mine: Model
    typed: Mapping[str, str] = field(default_factory=dict)

    @property
    def name(self) -> str:
        return self.mine.name

    def base_dict(self) -> dict[str, Any] | None:
        if self.base is None:
            return None
        return self.base.to_dict() if isinstance(self.base, Model) else dict(self.base)

    @property
    def changed(self) -> bool:
        """Whether ``mine`` differs from ``base`` (a model new to the file always does)."""
        return self.base is None or self.base_dict() != self.mine.to_dict()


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
    """What a save did: the file written, which keys of which models it wrote (``written``:
    (model, keys)), the models appended, every model the file now holds (``models``, by name:
    the session's new saved copies), the values taken from the file instead (``taken``), and
    whether the file held no model any more and was written whole again (``recreated``)."""

    path: Path
    written: tuple[tuple[str, tuple[str, ...]], ...]
    appended: tuple[str, ...]
    models: Mapping[str, Model]
    taken: tuple[tuple[str, str], ...] = ()
    recreated: bool = False

    def summary(self) -> str:
        """One line naming what was written: ``III (viscosity, mass); IV (method)``, and the
        values taken from the file instead (``kept the file's I viscosity``)."""
        if self.recreated:
            text = f"all {len(self.appended)} models (the file was recreated)"
        else:
            parts = [f"{name} ({', '.join(keys)})" for name, keys in self.written]
            parts += [f"{name} (new)" for name in self.appended]
            text = "; ".join(parts) if parts else "nothing"
        if self.taken:
            text += "; kept the file's " + ", ".join(f"{m} {k}" for m, k in self.taken)
        return text


@dataclass(frozen=True)
class Merged:
    """The text a save would write, and what it holds: ``plan`` the (edit, keys) written into
    existing tables, ``appended`` the edits added as new tables."""

    text: str
    plan: tuple[tuple[Edit, tuple[str, ...]], ...]
    appended: tuple[Edit, ...]
    taken: tuple[tuple[str, str], ...]
    recreated: bool


def edited_keys(base: Model | Mapping[str, Any], mine: Model) -> tuple[str, ...]:
    """The model keys (one per exclusive group: ``poles`` for poles/pole_sets/specs) whose
    values differ between ``base`` and ``mine``, in the schema's order."""
    a = base.to_dict() if isinstance(base, Model) else base
    b = mine.to_dict()
    out: list[str] = []
    for f in FIELD.values():
        key = group_of(f.key)[0]
        if key in out or f.key != key:
            continue
        if slot(a, key) != slot(b, key):
            out.append(key)
    return tuple(out)


def table_view(table: Any, index: int) -> dict[str, Any]:
    """What a ``[[model]]`` table says, as :meth:`Model.to_dict` would (its plain data when
    it does not validate on its own)."""
    try:
        return build_model(plain(table), index).to_dict()
    except (ModelError, TypeError, ValueError, ArithmeticError):
        data = plain(table)
        return dict(data) if isinstance(data, dict) else {}


def merge(text: str, edits: Sequence[Edit], resolve: Mapping[tuple[str, str], str] | None = None,
          path: str | None = None) -> Merged:
    """The models file ``text`` (LF line endings) with ``edits`` written into it (see the
    module).  Raises :class:`SaveConflict`, or :class:`ModelError` naming ``path`` when the
    text is not a models file."""
    resolve = dict(resolve or {})
    doc = parse_document(text, path)
    tables = doc.get("model")
    names = {str(t.get("name")) for t in tables or ()}
    recreated = not names and any(e.base is not None for e in edits)
    new = [e for e in edits if e.name not in names and (recreated or e.changed)]
    if new and text and not text.endswith("\n"):
        # A model appended to a file without a final newline starts a line of its own.
        doc = parse_document(text + "\n", path)
        tables = doc.get("model")
    if tables is None:
        tables = tomlkit.aot()
        doc["model"] = tables
    by_name = {str(t.get("name")): (i, t) for i, t in enumerate(tables)}
    conflicts: list[Conflict] = []
    taken: list[tuple[str, str]] = []
    plan: list[tuple[Edit, tuple[str, ...], Any, dict[str, Any]]] = []
    for edit in edits:
        base = edit.base_dict()
        if edit.name not in by_name or base is None:
            continue              # new to this file (appended), or of another file: kept
        keys = edited_keys(base, edit.mine)
        if not keys:
            continue
        index, table = by_name[edit.name]
        theirs = table_view(table, index)
        mine = edit.mine.to_dict()
        write = []
        for key in keys:
            t, b, m = slot(theirs, key), slot(base, key), slot(mine, key)
            if t == m:
                continue                                   # the file already says it
            if t != b:
                choice = resolve.get((edit.name, key))
                if choice is None:
                    conflicts.append(Conflict(edit.name, key, b and b[1], m and m[1],
                                              t and t[1]))
                    continue
                if choice == "theirs":
                    taken.append((edit.name, key_name(theirs, key)))
                    continue
            write.append(key)
        if write:
            plan.append((edit, tuple(write), table, mine))
    if conflicts:
        raise SaveConflict(conflicts)
    for edit, keys, table, mine in plan:
        for key in keys:
            write_key(table, key, mine, edit.typed)
    for edit in new:
        tables.append(new_table(edit.mine, edit.typed))
    return Merged(tomlkit.dumps(doc), tuple((e, k) for e, k, _, _ in plan), tuple(new),
                  tuple(taken), recreated)


def check(text: str, merged: Merged, path: str | None = None) -> dict[str, Model]:
    """Every model ``text`` (what will be written) holds, by name — after checking that it
    loads and that each key written and each model appended reads back as asked.  Raises
    :class:`ModelError` naming ``path`` (nothing is to be written)."""
    try:
        loaded = {m.name: m for m in parse_models(text, path)}
    except ModelError as e:
        raise ModelError(f"the written file would not load ({e}); nothing was written",
                         path=path) from None
    for edit, keys in merged.plan:
        back = loaded.get(edit.name)
        mine = edit.mine.to_dict()
        if back is None or any(slot(back.to_dict(), k) != slot(mine, k) for k in keys):
            raise ModelError("the written file would not load back to the same parameters "
                             "(nothing was written)", path=path, model=edit.name)
    for edit in merged.appended:
        if loaded.get(edit.name) != edit.mine:
            raise ModelError("the written file would not load back to the same parameters "
                             "(nothing was written)", path=path, model=edit.name)
    return loaded
