"""thesis1.model.store: a save never cuts, drops or overwrites the models file (issue 23 §2).

A full disk and a folder that takes no new file leave the file byte for byte, said in one
line; a file deleted or emptied since it was loaded is recreated with every model; another
program's write during a save is merged (the file is read again just before the rename), a
key both changed is asked about; two saves at once take turns on the folder's lock; the API's
save_models goes through the same pipeline."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from thesis1.model import ModelError, load_models, parse_models
from thesis1.model import store
from thesis1.model.store import Edit, SaveConflict, save_edits, save_models

from tests.thesis_data import MODELS_TOML
from tests.full_disk import full_tmpfs
from tests.other_user import AS_NOBODY, why_nobody_cannot
from tests.pilot_helpers import model_table

TEXT = MODELS_TOML.read_text(encoding="utf-8")


def _copy(folder: Path) -> Path:
    src = folder / "m.toml"
    shutil.copy(MODELS_TOML, src)
    return src


def _set(src: Path, model: str, old: str, new: str) -> None:
    """Another program changes one line of ``model``'s table in the file."""
    text = src.read_text()
    table = model_table(text, model)
    src.write_text(text.replace(table, table.replace(old, new)))


def _loaded(path) -> dict:
    return {m.name: m for m in load_models(path)}


# -- a full disk, a folder that takes no new file -----------------------------------------------

def test_a_full_disk_leaves_the_file_byte_for_byte_and_says_so():
    with full_tmpfs(256) as (where, fill):
        src = _copy(where)
        base = _loaded(src)
        original = src.read_bytes()
        fill()
        edit = Edit(base["III"], base["III"].with_values(description="x" * 20000))
        with pytest.raises(ModelError) as e:
            save_edits(src, [edit])
        assert str(e.value) == (f"{src}: cannot write: No space left on device; the file "
                                f"is unchanged")
        assert src.read_bytes() == original
        assert sorted(p.name for p in where.iterdir()) == ["filler", "m.toml"]


_AS_NOBODY = """
import sys
from thesis1.model import load_models, ModelError
from thesis1.model.store import Edit, save_edits
src = sys.argv[1]
base = {m.name: m for m in load_models(src)}
try:
    save_edits(src, [Edit(base["III"], base["III"].with_values(mass=30.0))])
except ModelError as e:
    print(e)
    sys.exit(1)
print("saved")
"""


def test_a_folder_that_takes_no_new_file_is_refused_naming_it_on_a_full_disk():
    """The case that cut the file at 4096 bytes: the user may write the file but not its
    folder (so no temporary file beside it), and the disk is full.  Run as another user
    (nobody), since root may write any folder."""
    if why_nobody_cannot():
        pytest.skip(why_nobody_cannot())
    with full_tmpfs(256) as (where, fill):
        src = _copy(where)
        os.chown(src, 65534, 65534)                  # nobody's file, in root's folder (0755)
        original = src.read_bytes()
        fill()
        done = subprocess.run(AS_NOBODY + [sys.executable, "-c", _AS_NOBODY, str(src)],
                              capture_output=True, text=True, cwd="/")
        assert done.returncode == 1, done.stderr
        assert done.stdout == (
            f"{src}: the folder {where} does not let this user create a file in it, and a "
            f"save writes a new file there and renames it over this one (so that a full disk "
            f"or a kill never leaves it cut): not written\n")
        assert src.read_bytes() == original


def test_a_file_of_another_user_is_refused_naming_the_folder(tmp_path):
    if why_nobody_cannot():
        pytest.skip(why_nobody_cannot())
    folder = Path("/tmp") / f"thesis1-shared-{os.getpid()}"
    folder.mkdir(mode=0o777)
    try:
        folder.chmod(0o777)
        src = _copy(folder)
        src.chmod(0o666)                             # root's file, writable by all
        original = src.read_bytes()
        done = subprocess.run(AS_NOBODY + [sys.executable, "-c", _AS_NOBODY, str(src)],
                              capture_output=True, text=True, cwd="/")
        assert done.stdout == (f"{src}: belongs to another user (uid 0), and a save in the "
                               f"folder {folder} would make it this user's: not written\n")
        assert src.read_bytes() == original and src.stat().st_uid == 0
    finally:
        shutil.rmtree(folder)


# -- the file deleted or emptied while it was open ------------------------------------------------

@pytest.mark.parametrize("gone", ["deleted", "emptied", "comments only"])
def test_a_file_gone_since_it_was_loaded_is_recreated_with_every_model(tmp_path, gone):
    src = _copy(tmp_path)
    base = _loaded(src)
    edits = [Edit(m, m) for m in base.values()]
    edits[2] = Edit(base["III"], base["III"].with_values(mass=30.0), {"mass": "30"})
    if gone == "deleted":
        src.unlink()
    else:
        src.write_text("" if gone == "emptied" else "# nothing here yet\n")
    saved = save_edits(src, edits)
    assert saved.recreated and saved.appended == tuple(base)
    assert saved.summary() == f"all {len(base)} models (the file was recreated)"
    back = _loaded(src)
    assert list(back) == list(base)
    assert back["III"] == base["III"].with_values(mass=30.0)
    assert all(back[n] == base[n] for n in base if n != "III")
    assert "mass = 30\n" in model_table(src.read_text(), "III")     # as typed


def test_a_model_another_program_removed_stays_removed_unless_edited(tmp_path):
    """Only a file with no model left is recreated: one model removed by another program is
    its change (kept), unless it was edited here (then it is written again)."""
    src = _copy(tmp_path)
    base = _loaded(src)
    text = src.read_text()
    src.write_text(text.replace("[[model]]\n" + model_table(text, "IV"), ""))
    saved = save_edits(src, [Edit(m, m) for m in base.values()])
    assert not saved.recreated and "IV" not in _loaded(src)
    saved = save_edits(src, [Edit(base["IV"], base["IV"].with_values(mass=30.0))])
    assert saved.appended == ("IV",) and _loaded(src)["IV"].rotor.mass == 30.0


# -- another program writes during the save -----------------------------------------------------

def _writer_during(monkeypatch, change, times: int = 1):
    """Let "another program" write the file while a save is under way: after the merge
    (while the text is checked), ``times`` times."""
    real = store.check
    calls = []

    def check(text, merged, path=None):
        if len(calls) < times:
            change()
        calls.append(path)
        return real(text, merged, path)

    monkeypatch.setattr(store, "check", check)
    return calls


def test_a_change_made_during_the_save_is_merged_not_lost(tmp_path, monkeypatch):
    src = _copy(tmp_path)
    base = _loaded(src)

    def theirs():
        _set(src, "I", "mass = 25.0", "mass = 26")

    calls = _writer_during(monkeypatch, theirs)
    save_edits(src, [Edit(base["III"], base["III"].with_values(viscosity=0.2))])
    assert len(calls) == 2                          # read again before the rename: merged again
    back = _loaded(src)
    assert back["I"].rotor.mass == 26 and back["III"].rotor.viscosity == 0.2


def test_the_same_key_changed_during_the_save_is_asked_about(tmp_path, monkeypatch):
    src = _copy(tmp_path)
    base = _loaded(src)

    def theirs():
        _set(src, "III", "viscosity = 0.103", "viscosity = 0.5")

    _writer_during(monkeypatch, theirs)
    with pytest.raises(SaveConflict) as e:
        save_edits(src, [Edit(base["III"], base["III"].with_values(viscosity=0.2))])
    (c,) = e.value.conflicts
    assert (c.model, c.key, c.base, c.mine, c.theirs) == ("III", "viscosity", 0.103, 0.2, 0.5)
    assert _loaded(src)["III"].rotor.viscosity == 0.5


def test_a_file_that_keeps_changing_is_not_written(tmp_path, monkeypatch):
    src = _copy(tmp_path)
    base = _loaded(src)
    n = iter(range(100))

    def theirs():
        src.write_text(src.read_text() + f"# {next(n)}\n")

    _writer_during(monkeypatch, theirs, times=store.ATTEMPTS)
    with pytest.raises(ModelError) as e:
        save_edits(src, [Edit(base["III"], base["III"].with_values(viscosity=0.2))])
    assert str(e.value) == (f"{src}: changed {store.ATTEMPTS} times while it was being "
                            f"saved; nothing was written")
    assert _loaded(src)["III"].rotor.viscosity == 0.103


def test_two_saves_at_once_take_turns_and_keep_both_edits(tmp_path):
    """Save A is held inside the lock (its progress waits); save B, started meanwhile, does
    not even read the file until A is done, then merges into A's result."""
    src = _copy(tmp_path)
    base = _loaded(src)
    a_inside, release = threading.Event(), threading.Event()
    b_steps: list[str] = []

    def a_progress(step, done, total):
        if step == "checking":
            a_inside.set()
            assert release.wait(30)

    errors = []

    def run(edit, progress):
        try:
            save_edits(src, [edit], progress=progress)
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    a = threading.Thread(target=run, args=(Edit(base["III"], base["III"].with_values(
        mass=30.0)), a_progress))
    b = threading.Thread(target=run, args=(Edit(base["IV"], base["IV"].with_values(
        viscosity=0.2)), lambda step, d, t: b_steps.append(step)))
    a.start()
    assert a_inside.wait(30)
    b.start()
    b.join(0.5)                                   # B has had time to read, were it allowed to
    assert b_steps == [] and b.is_alive()
    release.set()
    a.join(30)
    b.join(30)
    assert errors == []
    back = _loaded(src)
    assert back["III"].rotor.mass == 30.0 and back["IV"].rotor.viscosity == 0.2


# -- the API: one pipeline ----------------------------------------------------------------------

def test_save_models_goes_through_the_pipeline_and_keeps_a_change_made_during_it(tmp_path,
                                                                                 monkeypatch):
    src = _copy(tmp_path)
    base = _loaded(src)

    def theirs():
        _set(src, "I", "mass = 25.0", "mass = 26")

    _writer_during(monkeypatch, theirs)
    save_models(src, [base["IV"].with_values(mass=30.0)])
    back = _loaded(src)
    assert back["I"].rotor.mass == 26 and back["IV"].rotor.mass == 30.0


def test_save_models_with_a_base_writes_only_what_was_changed(tmp_path):
    src = _copy(tmp_path)
    loaded = list(load_models(src))
    _set(src, "IV", "viscosity = 0.103", "viscosity = 0.3")
    mine = {m.name: m for m in loaded}["IV"].with_values(mass=30.0)
    save_models(src, [mine], base=loaded)            # mass changed here, viscosity there
    back = _loaded(src)["IV"]
    assert (back.rotor.mass, back.rotor.viscosity) == (30.0, 0.3)
    with pytest.raises(SaveConflict):                # now viscosity changed here too
        save_models(src, [mine.with_values(viscosity=0.4)], base=loaded)
    assert _loaded(src)["IV"].rotor.viscosity == 0.3


def test_save_models_without_a_source_keeps_a_file_already_there(tmp_path):
    target = tmp_path / "fresh.toml"
    models = _loaded(MODELS_TOML)
    save_models(None, [models["III"]], target)
    save_models(None, [models["IV"]], target)        # appended, III kept
    assert list(_loaded(target)) == ["III", "IV"]
    assert parse_models(target.read_text())[0] == models["III"]


def test_a_file_another_program_broke_is_left_as_it_is_and_said(tmp_path):
    src = _copy(tmp_path)
    base = _loaded(src)
    broken = TEXT.replace("[[model]]\nname = \"III\"", "[[model]\nname = \"III\"").encode()
    src.write_bytes(broken)
    with pytest.raises(ModelError) as e:
        save_edits(src, [Edit(base["III"], base["III"].with_values(mass=30.0))])
    assert str(e.value).startswith(f"{src}: TOML syntax error: ")
    assert str(e.value).endswith("; nothing was written")
    assert src.read_bytes() == broken
