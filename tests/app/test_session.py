"""thesis1.app.session: what an app session holds — models, saved copies, undo/redo, pole sets,
paths, the highlighted row by identity, saving — tested without Textual (this module imports
none, and neither does the session: asserted in a fresh interpreter)."""

from __future__ import annotations

import shutil
import subprocess
import sys

import pytest

from thesis1.app.edits import apply_edit
from thesis1.app.menu_rows import menu_rows
from thesis1.app.typed import typed_values
from thesis1.app.session import RowId, Session
from thesis1.model.store import SaveConflict
from thesis1.model import ModelError, load_models

from tests.thesis_data import MODELS_TOML


def test_the_session_and_this_test_import_no_textual():
    code = ("import sys, runpy; import thesis1.app.session, thesis1.app.engine, "
            "thesis1.app.menu_rows, thesis1.app.edits, thesis1.app.typed; "
            f"runpy.run_path({str(__file__)!r}); "
            "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('textual', 'rich')); "
            "print(bad); sys.exit(1 if bad else 0)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=str(MODELS_TOML.parent.parent))
    assert done.returncode == 0, done.stdout + done.stderr


def _session(tmp_path, name="III"):
    src = tmp_path / "m.toml"
    shutil.copy(MODELS_TOML, src)
    return Session(src, load_models(src), name), src


def _edit(s: Session, field: str, text: str, kind: str | None = None) -> None:
    rows = menu_rows(s.model, s.pole_set)
    row = next(r for r in rows if r.field == field and (kind is None or r.kind == kind))
    new = apply_edit(s.model, s.pole_set, row, text)
    s.replace_model(new, typed_values(s.model, s.pole_set, row, text, new))


def test_undo_redo_and_edited(tmp_path):
    s, _ = _session(tmp_path)
    assert not s.edited_names()
    _edit(s, "clearance", "0.0004")
    _edit(s, "mass", "30")
    assert s.edited_names() == {"III"}
    assert s.undo()[1].rotor.mass == 25.0
    assert s.model.rotor.clearance == 0.0004
    assert s.redo()[1].rotor.mass == 30.0
    s.undo(), s.undo()
    assert s.undo() is None and not s.is_edited()
    assert s.revert() is None


def test_pole_sets_are_kept_per_model_and_within_range(tmp_path):
    s, _ = _session(tmp_path)
    s.pole_set = 2
    assert s.pole_set == 2
    s.select_model("two-disk")
    assert s.pole_set == 1                 # one set: 1, whatever was asked
    s.pole_set = 5
    assert s.pole_set == 1
    s.select_model("III")
    assert s.pole_set == 2
    assert s.step_pole_set(1) == 1


def test_the_highlight_is_kept_by_identity_not_by_position(tmp_path):
    """`7` on III (MASS), then double-integrator: it has no mass, so the highlight is on its
    first row — never on whatever row is 7th (15 PLOTTER OUTPUT, which enter would switch on
    and so write ./thesis1-out)."""
    s, _ = _session(tmp_path)
    rows = menu_rows(s.model)
    mass = next(r for r in rows if r.key == "7")
    s.highlight(mass)
    s.select_model("double-integrator")
    rows2 = menu_rows(s.model)
    i = s.highlighted_index(rows2, RowId("mass", "number"))
    assert rows2[i].key == "A"
    assert rows2[6].field == "plotter_output"            # what the old code landed on
    # a rotor has the mass: the highlight stays on it
    s.select_model("IV")
    rows4 = menu_rows(s.model)
    assert rows4[s.highlighted_index(rows4, RowId("mass", "number"))].field == "mass"
    # each model remembers its own highlight
    s.select_model("III")
    assert rows[s.highlighted_index(rows)].field == "mass"


def test_save_writes_only_the_edit_into_the_file_as_it_is_now(tmp_path):
    """Another editor changed every viscosity while the app had the file open; the app's
    edit of III's clearance is written, the other editor's viscosities are kept."""
    s, src = _session(tmp_path)
    _edit(s, "clearance", "8e-4")
    text = src.read_text()
    theirs = text.replace("viscosity = 0.103", "viscosity = 0.2  ")
    assert theirs.count("viscosity = 0.2  ") == 4            # I, III, IV, III-sensors
    src.write_text(theirs)
    saved = s.save()
    out = src.read_text()
    assert out == theirs.replace("clearance = 0.0009\n", "clearance = 8e-4\n", 1)
    assert saved.summary() == "III (clearance)"
    assert not s.edited_names()
    # theirs came in, in the models not edited here and in III's other keys
    assert s.models["IV"].rotor.viscosity == 0.2 and s.model.rotor.viscosity == 0.2
    assert s.model.rotor.clearance == 0.0008


def test_a_value_both_changed_is_a_conflict_answered_mine_or_theirs(tmp_path):
    s, src = _session(tmp_path)
    _edit(s, "viscosity", "0.0008")
    text = src.read_text()
    iii = text.index('name = "III"')
    theirs = text[:iii] + text[iii:].replace("viscosity = 0.103", "viscosity = 0.5", 1)
    src.write_text(theirs)
    with pytest.raises(SaveConflict) as e:
        s.save()
    (c,) = e.value.conflicts
    assert (c.model, c.key, c.base, c.mine, c.theirs) == ("III", "viscosity", 0.103, 0.0008,
                                                           0.5)
    assert src.read_text() == theirs                       # nothing written
    saved = s.save(resolve={("III", "viscosity"): "theirs"})
    assert saved.summary() == "nothing; kept the file's III viscosity"
    assert src.read_text() == theirs and s.model.rotor.viscosity == 0.5
    assert s.undo()[1].rotor.viscosity == 0.0008           # mine is one undo away
    s.save(resolve={("III", "viscosity"): "mine"})
    assert "viscosity = 0.0008" in src.read_text()


def test_values_are_saved_as_typed_and_pole_order_kept(tmp_path):
    s, src = _session(tmp_path, "two-disk")
    _edit(s, "pole_sets", "-3", kind="pole3")               # c of a ± bj, c, d: the -2
    s.select_model("III")
    _edit(s, "spring_stiffness", "6e5")
    s.select_model("double-integrator")
    _edit(s, "pole_sets", "-1, -3", kind="poles")
    before = src.read_text()
    s.save()
    after = src.read_text()
    changed = [(a, b) for a, b in zip(before.splitlines(), after.splitlines()) if a != b]
    assert changed == [("spring_stiffness = 5.0e5", "spring_stiffness = 6e5"),
                       ("poles = [-1, -2]", "poles = [-1, -3]"),
                       ('poles = [-2, -1, "-1+1j", "-1-1j"]', 'poles = [-3, -1, "-1+1j", "-1-1j"]')]


def test_specs_are_saved_as_specs(tmp_path):
    s, src = _session(tmp_path, "double-integrator-specs")
    _edit(s, "specs", "overshoot = 0.05, settling_time = 4")
    s.save()
    line = next(x for x in src.read_text().splitlines() if x.startswith("specs"))
    assert line.startswith("specs = { overshoot = 0.05, settling_time = 4.0 }")
    assert "\npoles" not in src.read_text().split('name = "double-integrator-specs"')[1]


def test_a_read_only_file_is_refused_and_never_replaced(tmp_path):
    s, src = _session(tmp_path)
    _edit(s, "mass", "30")
    src.chmod(0o444)
    inode, text = src.stat().st_ino, src.read_text()
    with pytest.raises(ModelError) as e:
        s.save()
    assert str(e.value) == f"{src}: is read-only (mode 0444): not written"
    assert (src.stat().st_ino, src.read_text(), oct(src.stat().st_mode & 0o777)) == (
        inode, text, "0o444")
    assert s.is_edited()


def test_a_killed_saves_leftover_is_removed_on_the_next_start(tmp_path):
    src = tmp_path / "m.toml"
    shutil.copy(MODELS_TOML, src)
    leftover = tmp_path / ".m.toml.0123456789ab.tmp"
    leftover.write_text("half a file")
    other = tmp_path / ".other.toml.0123456789ab.tmp"       # another file's: not ours
    other.write_text("x")
    s = Session(src, load_models(src))
    assert s.leftovers_removed == [leftover]
    assert not leftover.exists() and other.exists()
