"""What an app session holds, without Textual: the models, their saved copies, undo and redo,
the pole set of each model, the file paths, and the highlighted menu row by identity.

The screen keeps one :class:`Session` and shows it; every change of the session goes through
a method here, so that it can be tested without a terminal (``tests/app/test_session.py``
imports no Textual).  Saving (:meth:`Session.save`) reads the file again and writes only the
keys edited in the app into it (:func:`thesis1.model.store.save_edits`): another editor's
changes to other keys and other models are kept, and a key both changed is a conflict to be
answered (keep mine, take theirs, cancel).

Plain module: no Textual import.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Mapping, Sequence

from ..model import Model, bundled_models_path
from .menu_rows import POLE_KINDS, MenuRow

if TYPE_CHECKING:                   # the save machinery: imported by a save, not at start
    from ..model.store import Edit, Progress, Saved

__all__ = ["Session", "RowId", "row_id", "HISTORY", "is_bundled", "copy_name", "shown_path"]

#: How many earlier versions of each model `u` can go back to.
HISTORY = 200


@dataclass(frozen=True)
class RowId:
    """A menu row by what it edits, not by where it is: (field, kind).  "mass" is the same
    row on every rotor; a model without it has no such row (the highlight does not land on
    whatever row happens to be 7th)."""

    field: str
    kind: str


def row_id(row: MenuRow) -> RowId:
    return RowId(row.field, row.kind)


def is_bundled(path: str | Path) -> bool:
    """Whether ``path`` is thesis1's own models file (the package's data/models.toml)."""
    try:
        return Path(path).resolve() == bundled_models_path().resolve()
    except OSError:
        return False


def copy_name(folder: Path, name: str = "models.toml") -> Path:
    """``folder/name``, or ``models-2.toml`` … when that exists: where a copy of the bundled
    models goes."""
    stem, suffix = Path(name).stem, Path(name).suffix
    candidate = folder / name
    k = 2
    while candidate.exists():
        candidate = folder / f"{stem}-{k}{suffix}"
        k += 1
    return candidate


def shown_path(path: str | Path) -> str:
    """A path as the app names it: relative to the current folder when inside it."""
    p = Path(path)
    try:
        rel = p.resolve().relative_to(Path.cwd().resolve())
        return f"./{rel}" if str(rel) != "." else "."
    except (ValueError, OSError):
        return str(p)


def _remove_leftovers(path: str) -> list[Path]:
    """What a killed save left beside ``path``, removed (:func:`thesis1.io.remove_leftovers`)."""
    from ..io import remove_leftovers

    return remove_leftovers(path)


class Session:
    """The models of one file as the app edits them.

    ``models`` are the models now, ``saved`` the copies the file had when it was loaded or
    last saved (what "edited" is measured against, and what a save compares the file on disk
    with).  ``typed`` holds, per model, the TOML text of values as the user typed them
    (``6e5`` stays ``6e5`` in the file).
    """

    def __init__(self, path: str | Path, models: Sequence[Model], model_name: str | None = None,
                 outdir: str | Path = "thesis1-out") -> None:
        if not models:
            raise ValueError("no models to show")
        self.path = str(path)
        self.models: dict[str, Model] = {m.name: m for m in models}
        self.saved: dict[str, Model] = dict(self.models)
        self.undo_stack: dict[str, list[Model]] = {}
        self.redo_stack: dict[str, list[Model]] = {}
        self.typed: dict[str, dict[str, str]] = {}
        self.pole_sets: dict[str, int] = {}
        self.highlights: dict[str, RowId] = {}
        self.model_name = model_name if model_name in self.models else models[0].name
        self.outdir = Path(outdir)
        #: What a killed save left beside the file, removed when the session started.
        self.leftovers_removed: list[Path] = [] if is_bundled(self.path) or \
            not Path(self.path).exists() else _remove_leftovers(self.path)

    # -- the current model ----------------------------------------------------------------

    @property
    def model(self) -> Model:
        return self.models[self.model_name]

    @property
    def pole_set(self) -> int:
        """The pole set shown (1-based), never beyond the model's sets."""
        return min(self.pole_sets.get(self.model_name, 1), len(self.model.pole_sets))

    @pole_set.setter
    def pole_set(self, value: int) -> None:
        count = len(self.model.pole_sets)
        self.pole_sets[self.model_name] = max(1, min(int(value), count))

    def step_pole_set(self, delta: int) -> int:
        count = len(self.model.pole_sets)
        self.pole_set = (self.pole_set - 1 + delta) % count + 1
        return self.pole_set

    def model_list(self) -> list[Model]:
        return list(self.models.values())

    def select_model(self, name: str) -> bool:
        """Make ``name`` the current model; False when there is no such model."""
        if name not in self.models:
            return False
        self.model_name = name
        return True

    # -- the highlighted row, by identity --------------------------------------------------

    def highlight(self, row: MenuRow | RowId | None) -> None:
        """Remember the highlighted row of the current model (and as the one to look for in
        the next model opened)."""
        if row is None:
            self.highlights.pop(self.model_name, None)
        else:
            self.highlights[self.model_name] = row if isinstance(row, RowId) else row_id(row)

    def highlighted_index(self, rows: Sequence[MenuRow], carry: RowId | None = None) -> int:
        """Where the highlight goes in ``rows`` of the current model: the row ``carry`` names
        (the row highlighted in the model shown before) when this model has it, else the row
        last highlighted in this model, else the first row."""
        for wanted in (carry, self.highlights.get(self.model_name)):
            if wanted is None:
                continue
            for i, r in enumerate(rows):
                if row_id(r) == wanted:
                    return i
            if wanted.kind in POLE_KINDS:
                for i, r in enumerate(rows):
                    if r.is_pole:
                        return i
        return 0

    # -- edits, undo, redo ------------------------------------------------------------------

    def replace_model(self, model: Model, typed: Mapping[str, str] | None = None) -> bool:
        """An edit: ``model`` replaces its namesake (which :meth:`undo` gives back); ``typed``
        the TOML text of the values as typed.  False when nothing changed."""
        old = self.models[model.name]
        if typed:
            self.typed.setdefault(model.name, {}).update(typed)
        if model == old:
            return False
        stack = self.undo_stack.setdefault(model.name, [])
        stack.append(old)
        del stack[:-HISTORY]
        self.redo_stack.pop(model.name, None)
        self.models[model.name] = model
        return True

    def undo(self, name: str | None = None) -> tuple[Model, Model] | None:
        """Model ``name`` (the current one) as it was before its last edit: (before, after),
        or None when there is nothing to undo."""
        return self._step(name or self.model_name, self.undo_stack, self.redo_stack)

    def redo(self, name: str | None = None) -> tuple[Model, Model] | None:
        """The edit last undone, again: (before, after), or None."""
        return self._step(name or self.model_name, self.redo_stack, self.undo_stack)

    def _step(self, name: str, source: dict[str, list[Model]],
              target: dict[str, list[Model]]) -> tuple[Model, Model] | None:
        stack = source.get(name)
        if not stack:
            return None
        current = self.models[name]
        target.setdefault(name, []).append(current)
        self.models[name] = stack.pop()
        return current, self.models[name]

    def revert(self, name: str | None = None) -> tuple[Model, Model] | None:
        """Model ``name`` as the file had it (an edit like any other: undo takes it back);
        None when it already is."""
        name = name or self.model_name
        before, saved = self.models[name], self.saved[name]
        if before == saved:
            return None
        self.replace_model(saved)
        return before, saved

    def is_edited(self, name: str | None = None) -> bool:
        name = name or self.model_name
        return self.models[name] != self.saved[name]

    def edited_names(self) -> set[str]:
        return {n for n in self.models if self.is_edited(n)}

    # -- files ------------------------------------------------------------------------------

    @property
    def bundled(self) -> bool:
        return is_bundled(self.path)

    @property
    def file_label(self) -> str:
        """The models file as the menu's title names it."""
        name = Path(self.path).name
        return f"{name} (bundled)" if self.bundled else name

    @property
    def outdir_label(self) -> str:
        return shown_path(self.outdir).rstrip("/") + "/"

    def edits(self) -> list[Edit]:
        """Every model as :func:`~thesis1.model.store.save_edits` takes it."""
        from ..model.store import Edit

        return [Edit(self.saved.get(name), m, dict(self.typed.get(name, {})))
                for name, m in self.models.items()]

    def save(self, target: str | Path | None = None,
             resolve: Mapping[tuple[str, str], str] | None = None) -> Saved:
        """Write the edits into the file (or into ``target``, which the session then edits):
        :meth:`write`, then :meth:`saved_as`.

        The file is read again and only edited keys are written (see the module); raises
        :class:`~thesis1.model.store.SaveConflict` when an edited key also changed in the file
        and ``resolve`` does not answer it, :class:`~thesis1.model.ModelError` (one line)
        when the file cannot be written.  Afterwards every model is as the file now has it
        (another editor's changes to keys not edited here come in) and nothing is edited.
        """
        edits = self.edits()
        saved = self.write(edits, target, resolve)
        self.saved_as(saved, edits, target)
        return saved

    def write(self, edits: Sequence[Edit], target: str | Path | None = None,
              resolve: Mapping[tuple[str, str], str] | None = None,
              progress: Progress | None = None) -> Saved:
        """Save ``edits`` (:meth:`edits`, taken before) into the file or ``target``; the
        session itself is not changed (the app runs this in a worker thread)."""
        dest = Path(target) if target is not None else Path(self.path)
        if is_bundled(dest):
            from ..model import ModelError

            raise ModelError("is thesis1's own data file: not written", path=str(dest))
        from ..model.store import save_edits

        return save_edits(self.path, edits, dest, resolve, progress)

    def saved_as(self, saved: Saved, edits: Sequence[Edit],
                 target: str | Path | None = None) -> list[str]:
        """After :meth:`write` of ``edits``: the session edits ``target``, each model is as
        the file now has it — but one edited again while it was being saved keeps that edit
        (it stays edited).  The names of the models whose values came from the file."""
        if target is not None:
            self.path = str(target)
        sent = {e.name: e.mine for e in edits}
        came = []
        for name in self.models:
            now = saved.models.get(name)
            if now is None:
                continue
            if name in sent and self.models[name] != sent[name]:
                self.saved[name] = now                 # edited during the save: kept
                continue
            if now != self.models[name]:
                self.replace_model(now)            # theirs came in: undo can take it back
                came.append(name)
            self.saved[name] = now
            self.typed.pop(name, None)
        return came
