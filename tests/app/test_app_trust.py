"""The app never loses an edit, never lets a file drive the terminal, never holds the user:
driven with Textual's Pilot.  Saving while another editor (or another app) changed the file,
a read-only file, a killed save's leftover; OSC, CSI and C1 bytes in names and descriptions;
`q` and ctrl+q during robust's Tits–Yang end its process at once."""

from __future__ import annotations


import pytest

from thesis1.model import load_models

from tests.thesis_data import MODELS_TOML
from tests.pilot_helpers import (aio, big_robust_model, copy_models as _copy, edit_row as _edit_row,
                           model_table as _table, saved, settle as _settle, spy_toasts,
                           terminated, toasts, typed_and_settled, until,
                           workers_done)

pytest.importorskip("textual")

from thesis1.app.conflict_dialog import ConflictDialog  # noqa: E402
from thesis1.app.app import Thesis1App  # noqa: E402
from thesis1.app.model_picker import ModelPicker  # noqa: E402
from thesis1.app.save_dialog import SaveDialog  # noqa: E402
from thesis1.app.stage_bar import StageBar  # noqa: E402


def _app(path, name="III") -> Thesis1App:
    app = Thesis1App(str(path), load_models(path), model_name=name)
    spy_toasts(app)
    return app


async def _edit(pilot, app, keys: str, text: str) -> None:
    await typed_and_settled(pilot, app, [*keys, "enter", *text, "enter"])


async def _save(pilot, app) -> None:
    await pilot.press("s")
    await pilot.pause()
    assert isinstance(app.screen, SaveDialog)
    await pilot.press("enter")
    await saved(pilot, app)


def _notices(app) -> list[str]:
    return toasts(app)


# -- saving keeps everyone's work ----------------------------------------------------------

@aio
async def test_an_external_change_during_the_session_is_kept(tmp_path):
    """Another editor sets every viscosity to 0.2 while the app is open; the app's clearance
    of III is written into that text, the other editor's values stay — in III too."""
    src = _copy(tmp_path)
    app = _app(src)
    async with app.run_test(size=(100, 30)) as pilot:
        await _settle(app, pilot)
        await _edit(pilot, app, "3", "0.0008")
        text = src.read_text()
        theirs = text.replace("viscosity = 0.103", "viscosity = 0.2  # changed in my editor")
        src.write_text(theirs)
        await _save(pilot, app)
        await _settle(app, pilot)
        assert src.read_text() == theirs.replace("clearance = 0.0009\n",
                                                 "clearance = 0.0008\n", 1)
        assert (f"saved to {src}: wrote III (clearance); the file's other changes came in "
                f"(I, III, IV, III-sensors)") in _notices(app)
        assert app.current_model.rotor.viscosity == 0.2      # theirs is shown now
        assert not app.edited_names()


@aio
async def test_two_sessions_on_one_file_keep_each_others_edits(tmp_path):
    src = _copy(tmp_path)
    one, two = _app(src, "III"), _app(src, "IV")
    async with one.run_test(size=(100, 30)) as p1:
        await _settle(one, p1)
        await _edit(p1, one, "9", "-1.1")                   # III's dominant real part
        one.screen.set_value("method", "robust")            # (calls need one's context)
        await _settle(one, p1)
        async with two.run_test(size=(100, 30)) as p2:      # loads the file as it was
            await _settle(two, p2)
            await _edit(p2, two, "7", "30")                 # IV's mass
            await _save(p1, one)
            await _save(p2, two)
            await _settle(two, p2)
    out = src.read_text()
    assert 'pole_sets = [["-1.1+0.5j", "-1.1-0.5j", -1.25, -1.5]' in _table(out, "III")
    assert 'method = "robust"' in _table(out, "III")
    assert "mass = 30" in _table(out, "IV")
    back = {m.name: m for m in load_models(src)}
    assert back["III"].method == "robust" and back["IV"].rotor.mass == 30


@aio
async def test_a_value_both_changed_asks_keep_mine_take_theirs_or_cancel(tmp_path):
    src = _copy(tmp_path)
    app = _app(src)
    async with app.run_test(size=(100, 30)) as pilot:
        await _settle(app, pilot)
        await _edit(pilot, app, "8", "0.0008")
        text = src.read_text()
        theirs = _table(text, "III").replace("viscosity = 0.103", "viscosity = 0.5")
        changed = text.replace(_table(text, "III"), theirs)
        src.write_text(changed)
        await _save(pilot, app)
        assert isinstance(app.screen, ConflictDialog)
        assert "III viscosity: mine 0.0008, in the file now 0.5 (was 0.103)" in str(
            app.screen.query_one("#confirm-text").render())
        await pilot.press("c")                               # cancel: nothing written
        await pilot.pause()
        assert src.read_text() == changed and app.is_edited("III")
        await _save(pilot, app)
        await pilot.press("m")                               # keep mine
        await _settle(app, pilot)
        assert "viscosity = 0.0008" in _table(src.read_text(), "III")
        assert not app.edited_names()


@aio
async def test_a_read_only_file_is_refused_in_one_line_and_never_replaced(tmp_path):
    src = _copy(tmp_path)
    app = _app(src)
    async with app.run_test(size=(100, 30)) as pilot:
        await _settle(app, pilot)
        await _edit(pilot, app, "7", "30")
        src.chmod(0o444)
        before = (src.stat().st_ino, src.read_bytes())
        await _save(pilot, app)
        await pilot.pause()
        assert f"{src}: is read-only (mode 0444): not written" in _notices(app)
        assert (src.stat().st_ino, src.read_bytes()) == before
        assert app.is_edited("III")                          # the edit is still there


@aio
async def test_a_killed_saves_leftover_is_removed_at_start_and_said(tmp_path):
    src = _copy(tmp_path)
    leftover = tmp_path / ".m.toml.5f3a9c01d2e4.tmp"
    leftover.write_text("[[model]]\nname = ")
    app = _app(src)
    async with app.run_test(size=(100, 30)) as pilot:
        await _settle(app, pilot)
        assert not leftover.exists()
        assert ("removed what an interrupted save left: .m.toml.5f3a9c01d2e4.tmp"
                in _notices(app))


# -- text from files never drives the terminal ---------------------------------------------

EVIL = "evil\x1b]0;pwned\x07\x1b[31mred"
OSC52 = "see \x1b]52;c;SGVsbG8=\x07 and \x9b31m C1"


@aio
async def test_osc_csi_and_c1_bytes_in_names_and_descriptions_are_shown_escaped(tmp_path):
    text = MODELS_TOML.read_text()
    text = text.replace('name = "III"', 'name = "evil\\u001b]0;pwned\\u0007\\u001b[31mred"', 1)
    text = text.replace('name = "IV"\ndescription = "Table 4.1.1, Model IV: overdamped, four '
                        'real poles"', 'name = "IV"\ndescription = "see \\u001b]52;c;SGVsbG8='
                        '\\u0007 and \\u009b31m C1"', 1)
    src = tmp_path / "evil.toml"
    src.write_text(text)
    models = load_models(src)
    assert {m.name for m in models} >= {EVIL} and any(m.description == OSC52 for m in models)
    app = Thesis1App(str(src), models, model_name=EVIL)
    spy_toasts(app)
    async with app.run_test(size=(120, 40), notifications=True) as pilot:
        await _settle(app, pilot)
        screens = [app.export_screenshot()]
        title = str(app.screen.query_one("#menu-title").render())
        await pilot.press("m")                                # the picker lists both
        await pilot.pause()
        assert isinstance(app.screen, ModelPicker)
        screens.append(app.export_screenshot())
        picker = app.screen.query_one("#picker")
        picked = "\n".join(str(picker.get_option_at_index(i).prompt)
                            for i in range(picker.option_count))
        await pilot.press("escape")
        await pilot.pause()
        await _edit(pilot, app, "7", "30")
        await pilot.press("q")                                # unsaved edits: the dialog
        await pilot.pause()
        screens.append(app.export_screenshot())
        await pilot.press("n")
        await pilot.pause()
        await _save(pilot, app)                              # the notice names the model
        await pilot.pause()
        screens.append(app.export_screenshot())
        notices = _notices(app)
        for raw in ("\x1b", "\x07", "\x9b"):
            assert all(raw not in s for s in screens)
            assert all(raw not in n for n in notices)
        assert "evil\\x1b]0;pwned\\x07\\x1b[31mred" in title          # the menu's title
        assert "see \\x1b]52;c;SGVsbG8=\\x07 and \\x9b31m C1" in picked
        assert any("evil\\x1b]0;pwned\\x07\\x1b[31mred (mass)" in n for n in notices)


# -- long work is cancellable --------------------------------------------------------------

async def _running_job(app, pilot):
    """Wait (on the app's own events, no fixed sleep) until the engine's process runs."""
    await until(pilot, lambda: app.screen.job is not None, what="the engine's process")
    return app.screen.job


@pytest.mark.parametrize("key", ["q", "ctrl+q"])
@aio
async def test_quitting_during_tits_yang_ends_its_process_at_once(tmp_path, key):
    src = big_robust_model(tmp_path)
    app = _app(src, "big")
    async with app.run_test(size=(80, 24)) as pilot:
        job = await _running_job(app, pilot)
        bar = app.screen.query_one(StageBar)
        await until(pilot, lambda: bar.progress, what="the progress")   # over 1 s: it counts
        assert bar.progress.endswith(" s") and "computing…" in str(bar.render())
        assert job.process.is_alive() and app.screen.busy     # still computing
        await pilot.press(key)
    # ended, and by a signal: a search left to finish would have exited 0 (no clock is read:
    # how soon is a benchmark's question, not a test's)
    job.process.join(60)
    assert not job.process.is_alive()
    assert terminated(job.process.exitcode)


@aio
async def test_quitting_during_a_long_comparison_ends_its_process(tmp_path):
    src = big_robust_model(tmp_path)
    app = _app(src, "big")
    async with app.run_test(size=(80, 24)) as pilot:
        engine = await _running_job(app, pilot)
        await pilot.press("c")
        await until(pilot, lambda: app.screen.job is not engine, what="the comparison's process")
        job = app.screen.job
        assert job.process.is_alive()
        await pilot.press("q")
    job.process.join(5)
    engine.process.join(5)
    assert not job.process.is_alive() and not engine.process.is_alive()


@aio
async def test_a_new_edit_replaces_a_running_tits_yang(tmp_path):
    src = big_robust_model(tmp_path)
    app = _app(src, "big")
    async with app.run_test(size=(80, 24)) as pilot:
        first = await _running_job(app, pilot)
        app.screen.set_value("method", "luenberger")          # a new edit: another run
        await until(pilot, lambda: not first.process.is_alive(), what="the first run's end")
        assert terminated(first.process.exitcode)            # ended, not finished
        await workers_done(app)
        await pilot.pause()
        assert app.screen.run_result is not None
        assert app.screen.run_result.model.method == "luenberger"


# -- help -----------------------------------------------------------------------------------

@aio
async def test_help_lists_thesis1s_keys_not_textuals_internals(tmp_path):
    app = _app(_copy(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(app, pilot)
        rows = dict((what, keys) for keys, what in app.screen.help_rows())
        text = "\n".join(f"{k} {w}" for w, k in rows.items()).lower()
        for internal in ("focus previous", "focus next", "copy selected text", "maximize",
                         "screenshot", "scroll up", "scroll down", "page up"):
            assert internal not in " ".join(w.lower() for w in rows), internal
        assert rows["quit (asks first when there are unsaved edits)"] == "q / ^q"
        assert rows["select parameter 1–15 by its INTER number (1 then 3: 13)"] == "1–15"
        assert "give up the edit; the old value stays" in rows
        assert "undo" in text


# -- everything a models file can set is editable -----------------------------------------


@aio
async def test_c_and_the_observer_are_edited_and_saved_as_keys(tmp_path):
    src = _copy(tmp_path)
    app = _app(src)
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(app, pilot)
        fields = [r.field for r in app.screen.menu_rows()]
        assert "C" in fields and "observer" not in fields     # no observer without C
        await _edit_row(pilot, app, "C", "[[1, 0, 0, 0], [0, 0, 1, 0]]")
        assert app.current_model.C == ((1, 0, 0, 0), (0, 0, 1, 0))
        await _edit_row(pilot, app, "observer", "5")
        assert app.current_model.observer_speed == 5.0
        assert "OBS" in app.screen.names and "OBS" in app.screen.run_result
        await _save(pilot, app)
    table = _table(src.read_text(), "III")
    assert "C = [[1, 0, 0, 0], [0, 0, 1, 0]]\n" in table
    assert "observer = { speed = 5 }" in table


@aio
async def test_specifications_are_shown_and_saved_as_specifications(tmp_path):
    src = _copy(tmp_path)
    app = _app(src, "double-integrator-specs")
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(app, pilot)
        row = next(r for r in app.screen.menu_rows() if r.key == "9-12")
        assert (row.kind, row.value) == ("specs", "overshoot = 0.1, settling_time = 4")
        await _edit_row(pilot, app, "specs", "overshoot = 0.05, settling_time = 4")
        assert app.current_model.specs.overshoot == 0.05
        await _save(pilot, app)
    table = _table(src.read_text(), "double-integrator-specs")
    assert "specs = { overshoot = 0.05, settling_time = 4.0 }" in table
    assert "\npoles" not in table and "pole_sets" not in table
