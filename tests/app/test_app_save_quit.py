"""Saving and quitting in the app (Textual's Pilot): s writes a TOML that loads back to the same
parameters with only the edited lines changed, save-as, the bundled file saved as a copy, q asking
first when edits are unsaved.

Expected numbers come from the thesis (Table 4.1.1, the Fortran's labels) or are recomputed
here independently of thesis1.bearing (eq. 3.3, 3.4, 3.12 and eq. 4.2 by hand) or by the engine
on the model the edit should have produced, never copied from the app's own output.
"""

from __future__ import annotations

import pytest

from thesis1.model import bundled_models_path, load_models

from tests.thesis_data import MODELS_TOML
from tests.pilot_helpers import aio, copy_models as _copy, saved, toasts

pytest.importorskip("textual")

from textual.widgets import Input, Static  # noqa: E402

from tests.app.app_helpers import (  # noqa: E402
    edit as _edit, new_app as _app, running as _running)
from thesis1.app.confirm_quit import ConfirmQuit  # noqa: E402
from thesis1.app.inter_screen import InterScreen  # noqa: E402
from thesis1.app.save_dialog import SaveDialog  # noqa: E402


# -- save and quit ----------------------------------------------------------------------------

@aio
async def test_s_writes_a_toml_that_loads_back_to_the_same_parameters(tmp_path):
    src = _copy(tmp_path, "models.toml")
    app = _app(path=src, name="I")
    async with _running(app, (100, 30)) as pilot:
        await _edit(pilot, app, "3", "0.0004")
        await _edit(pilot, app, "11", "-2.5")
        edited = app.current_model
        await pilot.press("s")
        await pilot.pause()
        assert isinstance(app.screen, SaveDialog)
        assert app.screen.query_one("#save-path", Input).value == str(src)
        await pilot.press("enter")
        await saved(pilot, app)
        assert not app.edited_names()
        assert any(m.startswith(f"saved to {src}: wrote I (") for m in toasts(app))
    back = {m.name: m for m in load_models(src)}
    assert back["I"] == edited
    assert back["I"].rotor.clearance == 0.0004
    assert back["I"].pole_sets[0] == (complex(-1, 0.5), complex(-1, -0.5), -2.5, -1.5)
    # only those two lines changed; the comments stayed
    old = MODELS_TOML.read_text().splitlines()
    new = src.read_text().splitlines()
    changed = [(a, b) for a, b in zip(old, new) if a != b]
    assert len(old) == len(new)
    assert changed == [
        ("clearance = 0.000126         # 3, m", "clearance = 0.0004           # 3, m"),
        ('pole_sets = [["-1+0.5j", "-1-0.5j", -1.25, -1.5], [-2, -3, -4, -5]]   # 9–12, §4.1.1',
         'pole_sets = [["-1+0.5j", "-1-0.5j", -2.5, -1.5], [-2, -3, -4, -5]]   # 9–12, §4.1.1'),
    ]


@aio
async def test_save_as_switches_files_and_says_so(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    src = _copy(tmp_path, "models.toml")
    target = tmp_path / "edited.toml"
    app = _app(path=src)
    async with _running(app, (100, 30)) as pilot:
        title = str(app.screen.query_one("#menu-title", Static).render())
        assert "models.toml" in title                       # the file name is on screen
        await _edit(pilot, app, "7", "30")
        await pilot.press("s")
        await pilot.pause()
        app.screen.query_one("#save-path", Input).value = str(target)
        await pilot.press("enter")
        await saved(pilot, app)
        assert app.path == str(target)
        assert ("saved to ./edited.toml: wrote III (mass); now editing ./edited.toml "
                "(models.toml unchanged)") in toasts(app)
        assert "edited.toml" in str(app.screen.query_one("#menu-title", Static).render())
    assert src.read_text() == MODELS_TOML.read_text()
    assert {m.name: m for m in load_models(target)}["III"].rotor.mass == 30.0


@aio
async def test_the_bundled_models_are_saved_as_a_copy_in_the_current_folder(tmp_path,
                                                                            monkeypatch):
    monkeypatch.chdir(tmp_path)
    bundled = bundled_models_path()
    original = bundled.read_bytes()
    app = _app(path=bundled)
    async with _running(app, (100, 30)) as pilot:
        assert "models.toml (bundled)" in str(app.screen.query_one("#menu-title",
                                                                   Static).render())
        await _edit(pilot, app, "7", "30")
        await pilot.press("s")
        await pilot.pause()
        dialog = app.screen
        assert isinstance(dialog, SaveDialog)
        path_input = dialog.query_one("#save-path", Input)
        assert path_input.value == "./models.toml"           # a copy here, not the package's
        # the package's own file is refused in place
        path_input.value = str(bundled)
        await pilot.press("enter")
        await pilot.pause()
        assert app.screen is dialog
        assert str(dialog.query_one("#save-warning", Static).render()).startswith(
            f"{bundled} is thesis1's own data file")
        path_input.value = "./models.toml"
        await pilot.press("enter")
        await saved(pilot, app)
        assert isinstance(app.screen, InterScreen)
        assert app.path == "models.toml"
        assert not app.edited_names()
    assert bundled.read_bytes() == original
    copy = {m.name: m for m in load_models(tmp_path / "models.toml")}
    assert copy["III"].rotor.mass == 30.0


@aio
async def test_q_with_unsaved_edits_asks_first():
    app = _app()
    async with _running(app) as pilot:
        await _edit(pilot, app, "5", "0.5")
        await pilot.press("q")
        await pilot.pause()
        assert isinstance(app.screen, ConfirmQuit)
        assert "Model III has edits that are not saved." in str(
            app.screen.query_one("#confirm-text", Static).render())
        assert app.is_running
        await pilot.press("n")               # stay
        await pilot.pause()
        assert isinstance(app.screen, InterScreen) and app.is_running
        assert app.current_model.rotor.eccentricity == 0.5
        await pilot.press("q")
        await pilot.pause()
        await pilot.press("y")               # quit without saving
        await pilot.pause()
    assert app.return_code == 0 and not app.is_running


@aio
async def test_q_without_edits_quits_at_once():
    app = _app()
    async with _running(app) as pilot:
        await pilot.press("q")
        await pilot.pause()
        assert not app.is_running
