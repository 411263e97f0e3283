"""Saving models into their TOML file: the one save pipeline (the app's, the API's), so that a
save never cuts, drops or overwrites what is in the file.

:func:`save_edits` is the pipeline: under an advisory lock on the file's folder
(:func:`thesis1.io.folder_lock`: two thesis1 saves take turns) the file is read as it is
*now*; the edits are merged into that text (:func:`thesis1.model.merge.merge`: only the keys
edited are written, another program's changes are kept or asked about); the text is checked
(it must load back to what was asked); it is written to a temporary file beside the file; the
file is read again just before the rename, and if another program changed it meanwhile the
merge is done again on its new text; then one rename replaces it
(:func:`thesis1.io.atomic_write`).  The file keeps its permissions, owner and group, its UTF-8
BOM and each line's own ending (CRLF, LF or CR); a symbolic link stays a link.  A file that was
deleted or emptied since it was loaded is recreated with every model given.

On any error the file is as it was, byte for byte, and the message (one line, a
:class:`ModelError` naming the file) says so.  Where that could not be guaranteed it is
refused before anything is written: a read-only file (mode 0444, even for root), a folder
that takes no new file (the temporary file), a file of another owner, a file with hard links.

:func:`save_models` (the API) and :func:`updated_text` are calls of the same merge, with the
file's own models as the base.

Plain module: no Textual import.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import Callable, Mapping, Sequence

from ..io import Changed, Locked, Unsafe, atomic_write, folder_lock, keep_line_endings, \
    remove_leftovers
from .errors import ModelError
from .merge import Conflict, Edit, SaveConflict, Saved, check, edited_keys, merge, table_view
from .model import Model
from .read import decode_models, read_models_bytes
from .toml_edit import key_name, parse_document

__all__ = ["save_edits", "save_models", "updated_text", "new_document", "Edit", "Conflict",
           "SaveConflict", "Saved", "edited_keys", "remove_leftovers", "Progress", "ATTEMPTS"]

#: ``progress(step, done, total)``: what a save is doing — "reading", "merging",
#: "checking" (``total`` the models in the text), "writing" — called from the saving thread.
Progress = Callable[[str, int, int], None]

#: How many times a save merges again when the file changes under it before it gives up.
ATTEMPTS = 5

_BOM = b"\xef\xbb\xbf"


def _no_progress(step: str, done: int, total: int) -> None:
    pass


def _refuse(dest: Path) -> None:
    """One line when ``dest`` must not be written: not a regular file, or read-only by its
    mode (0444 — even for root), or not writable for this user."""
    if dest.is_dir():
        raise ModelError("is a directory, not a models file", path=str(dest))
    if not dest.exists():
        return
    if not dest.is_file():
        read_models_bytes(dest)                        # says what it is (a FIFO, a device)
        raise ModelError("is not a regular file; nothing was written", path=str(dest))
    mode = stat.S_IMODE(os.stat(dest).st_mode)
    if not mode & 0o222:
        raise ModelError(f"is read-only (mode {mode:04o}): not written", path=str(dest))
    if not os.access(dest, os.W_OK):
        raise ModelError("is not writable for this user: not written", path=str(dest))


def _read(source: Path) -> tuple[bytes, str, str]:
    """The file's bytes, its text (LF endings, for tomlkit) and its raw text (its own line
    endings); empty for a file that is not there."""
    try:
        data = read_models_bytes(source)
    except ModelError:
        if not source.exists() and not source.is_symlink():
            return b"", "", ""
        raise
    text = decode_models(data, str(source))
    raw = (data[len(_BOM):] if data.startswith(_BOM) else data).decode("utf-8")
    return data, text, raw


def _reread(source: Path, data: bytes) -> None:
    """:class:`thesis1.io.Changed` when ``source`` no longer holds ``data``."""
    try:
        now = source.read_bytes()
    except FileNotFoundError:
        now = b""
    except OSError:
        return                       # unreadable now: the rename decides, the merge stands
    if now != data:
        raise Changed(str(source))


def save_edits(path: str | Path, edits: Sequence[Edit], target: str | Path | None = None,
               resolve: Mapping[tuple[str, str], str] | None = None,
               progress: Progress | None = None) -> Saved:
    """Save ``edits`` into the models file ``path`` as it is *now* (the pipeline of the
    module); ``target`` (another file) gets the same text and ``path`` is left as it is.

    Raises :class:`SaveConflict` (nothing written) when an edited key also changed in the
    file and ``resolve`` does not map (model, key) to ``"mine"`` or ``"theirs"``;
    :class:`ModelError` (one line naming the file; nothing written) when the file cannot be
    read, parsed, checked or written whole.  ``progress`` is told each step.
    """
    progress = progress or _no_progress
    source = Path(path)
    dest = Path(target) if target is not None else source
    _refuse(dest)
    try:
        with folder_lock(dest):
            for _ in range(ATTEMPTS):
                try:
                    return _save_once(source, dest, edits, resolve, progress)
                except Changed:
                    continue                 # another program wrote it meanwhile: again
    except Locked as e:
        raise ModelError(f"{e.strerror}; nothing was written", path=str(dest)) from None
    raise ModelError(f"changed {ATTEMPTS} times while it was being saved; nothing was "
                     f"written", path=str(source))


def _save_once(source: Path, dest: Path, edits: Sequence[Edit],
               resolve: Mapping[tuple[str, str], str] | None, progress: Progress) -> Saved:
    progress("reading", 0, 1)
    try:
        data, text, raw = _read(source)
        progress("merging", 0, len(edits))
        merged = merge(text, edits, resolve, str(source))
    except ModelError as e:              # the file as it is now: unreadable, not TOML, …
        raise _nothing_written(e) from None
    out = keep_line_endings(raw, merged.text) if raw else merged.text
    payload = (_BOM if data.startswith(_BOM) else b"") + out.encode("utf-8")
    progress("checking", 0, out.count("[[model]]"))
    # checked as the next load will read it: the bytes written, decoded
    loaded = check(decode_models(payload, str(dest)), merged, str(dest))
    written = tuple((e.name, tuple(_key_names(e, keys))) for e, keys in merged.plan)
    appended = tuple(e.name for e in merged.appended)
    if payload != data or dest != source:
        progress("writing", 0, len(payload))
        existed = dest.exists()
        try:
            real = atomic_write(dest, payload, durable=True, keep_owner=True,
                                before_replace=lambda: _reread(source, data))
        except Unsafe as e:
            raise ModelError(e.reason, path=str(dest)) from None
        except OSError as e:
            what = "the file is unchanged" if existed else "nothing was written"
            raise ModelError(f"cannot write: {e.strerror or e}; {what}",
                             path=str(dest)) from None
    else:
        _reread(source, data)
        real = Path(os.path.realpath(dest))
    progress("writing", len(payload), len(payload))
    return Saved(real, written, appended, loaded, merged.taken, merged.recreated)


def _nothing_written(e: ModelError) -> ModelError:
    """``e`` (about the file as it is now), saying that the save wrote nothing."""
    return ModelError(f"{e.message}; nothing was written", path=e.path, model=e.model,
                      field=e.field, line=e.line)


def _key_names(edit: Edit, keys: Sequence[str]) -> list[str]:
    mine = edit.mine.to_dict()
    return [key_name(mine, k) for k in keys]


# -- the API: models written as given --------------------------------------------------------

def _file_edits(text: str, models: Sequence[Model], path: str | None) -> list[Edit]:
    """``models`` as edits of ``text``: each model's base is its table as the text has it
    (None when the text has no model of that name)."""
    doc = parse_document(text, path)
    tables = {str(t.get("name")): (i, t) for i, t in enumerate(doc.get("model") or ())}
    return [Edit(table_view(tables[m.name][1], tables[m.name][0]) if m.name in tables
                 else None, m) for m in models]


def updated_text(text: str, models: Sequence[Model], path: str | None = None) -> str:
    """The TOML ``text`` with the ``[[model]]`` tables of ``models`` (found by name) updated:
    each key where a model differs from its table is written, nothing else.

    Models not in the text are appended as new tables.  Raises :class:`ModelError` when the
    text is not a models file, or when the result would not load back to ``models``.
    """
    merged = merge(text, _file_edits(text, models, path), None, path)
    loaded = check(merged.text, merged, path)
    for m in models:
        if loaded.get(m.name) != m:
            raise ModelError("the written file would not load back to the same parameters "
                             "(nothing was written)", path=path, model=m.name)
    return merged.text


def new_document(models: Sequence[Model]) -> str:
    """A fresh models file holding ``models`` (for models that come from nowhere)."""
    return updated_text("", models)


def save_models(source: str | Path | None, models: Sequence[Model],
                target: str | Path | None = None,
                base: Sequence[Model] | None = None) -> Path:
    """Write ``models`` into the file ``source`` (or into ``target``, a copy of ``source`` with
    the models updated) through :func:`save_edits`; returns the path written.

    Without ``base``, each model's base is its table as ``source`` holds it when the call
    starts: every key where a model differs from the file is written, nothing else, and a
    change another program makes to such a key during the save is a :class:`SaveConflict`,
    not overwritten.  ``base`` (the models as you loaded them, by name): only what you changed
    since is written, and a key the file changed too is a :class:`SaveConflict`.

    ``source`` may be None (models that come from no file): they are saved into ``target``
    (a new document, or appended to the file there, whose other models are kept).  Raises
    :class:`ModelError` naming the file when it cannot be read, parsed or written.
    """
    if source is None:
        if target is None:
            raise ModelError("no file to save to")
        source, target = target, None            # a file there is updated, never replaced
    if base is not None:
        bases = {m.name: m for m in base}
        edits = [Edit(bases.get(m.name), m) for m in models]
    else:
        _refuse(Path(source))
        try:
            _, text, _ = _read(Path(source))
            edits = _file_edits(text, models, str(source))
        except ModelError as e:
            raise _nothing_written(e) from None
    save_edits(source, edits, target)
    return Path(target) if target is not None else Path(source)
