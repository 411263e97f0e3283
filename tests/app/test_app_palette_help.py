"""The command palette, the help screen and the dialogs' keys in the app (Textual's Pilot).

Expected numbers come from the thesis (Table 4.1.1, the Fortran's labels) or are recomputed
here independently of thesis1.bearing (eq. 3.3, 3.4, 3.12 and eq. 4.2 by hand) or by the engine
on the model the edit should have produced, never copied from the app's own output.
"""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.stages import run

from tests.pilot_helpers import aio, copy_models as _copy, settle as _settle, until

pytest.importorskip("textual")

from textual.widgets import Footer  # noqa: E402

from tests.app.app_helpers import (  # noqa: E402
    keys_of as _keys_of, typed_at_once, new_app as _app, running as _running, thesis_models as _models)
from thesis1.app.edit_line import EditLine  # noqa: E402
from thesis1.app.inter_screen import InterScreen  # noqa: E402


# -- the command palette, help, dialogs -------------------------------------------------------------

async def _palette(pilot, app, query: str) -> None:
    """Open the palette, type ``query`` into it in one burst, wait until it offers the command
    (its search runs in a worker) and take the first offer."""
    from textual.command import CommandPalette

    await pilot.press("ctrl+p")
    await until(pilot, lambda: isinstance(app.screen, CommandPalette), what="the palette")
    await typed_at_once(pilot, _keys_of(query))    # to the palette's input, in order
    def offered() -> bool:                         # the first offer is the command asked for
        lists = app.screen.query("CommandList")
        options = lists.first().options if lists else []
        return bool(options) and query.lower() in str(options[0].prompt).lower()

    await until(pilot, offered, what=f"the palette offering {query!r}")
    await pilot.press("enter")
    await _settle(app, pilot)


@aio
async def test_the_command_palette_jumps_to_stages_models_methods_and_forms():
    app = _app()
    async with _running(app, (120, 40)) as pilot:
        await _palette(pilot, app, "stage: GAIN")
        assert isinstance(app.screen, InterScreen) and app.screen.stage == "GAIN"
        await _palette(pilot, app, "method: robust")
        assert app.current_model.method == "robust"
        engine = run(_models()[2].with_values(method="robust"))
        assert np.array_equal(app.screen.run_result["GAIN"].K, engine["GAIN"].K)
        await _palette(pilot, app, "desired form: blocks")
        assert app.current_model.desired_form == "blocks"
        await _palette(pilot, app, "edit: 3 CLEARANCE")
        edit = app.screen.query_one(EditLine)
        assert edit.active and edit.row.field == "clearance"
        await pilot.press("escape")
        await _palette(pilot, app, "pole set: 2")
        assert app.pole_set == 2 and app.screen.run_result.pole_set == 2
        await _palette(pilot, app, "model: two-disk")
        assert app.current_model.name == "two-disk" and app.screen.stage == "GAIN"
        # Textual's own commands are there too: the theme
        await pilot.press("ctrl+p")
        await pilot.pause()
        await pilot.press(*"theme")
        await pilot.pause(0.3)
        from textual.command import CommandPalette
        palette = app.screen
        assert isinstance(palette, CommandPalette)
        shown = [str(o.prompt) for o in palette.query_one("CommandList").options]
        assert any("Theme" in s for s in shown), shown
        await pilot.press("escape")


@aio
async def test_help_is_built_from_the_bindings():
    from thesis1.app.help_screen import HelpScreen

    app = _app()
    async with _running(app) as pilot:
        await pilot.press("question_mark")
        await pilot.pause()
        assert isinstance(app.screen, HelpScreen)
        rows = dict(app.screen.keys)
        screen = app.screen_stack[0]
        for b in type(screen).BINDINGS:               # every binding of the main screen
            assert (b.tooltip or b.description) in rows.values(), b
        assert rows["n / →"].startswith("next stage")
        assert rows["p / ←"].startswith("previous stage")
        assert rows["tab"].startswith("the keys to the stage panel")
        assert rows["["] == "previous pole set of the model"
        assert rows["]"] == "next pole set of the model"
        assert rows["1–15"].startswith("select parameter 1–15")
        assert rows["^p"].startswith("the command palette")
        assert rows["esc"].startswith("give up the edit")
        assert rows["w"] == ("write the report, JSON, traces (CSV) and plots (text, HTML) to "
                             "the output folder")
        await pilot.press("escape")
        assert isinstance(app.screen, InterScreen)


@aio
async def test_dialogs_show_their_own_keys(tmp_path):
    src = _copy(tmp_path)
    app = _app(path=src)
    async with _running(app) as pilot:
        for key, expected in (("s", {"escape": "cancel"}), ("m", {"escape": "cancel"}),
                              ("question_mark", {"escape": "close"})):
            await pilot.press(key)
            await pilot.pause()
            dialog = app.screen
            footer = dialog.query_one(Footer)
            keys = {k.key: k.description for k in footer.query("FooterKey")}
            for k, d in expected.items():
                assert keys.get(k) == d, (key, keys)
            assert "compare" not in keys.values()             # not the main screen's keys
            await pilot.press("escape")
            await pilot.pause()
            assert isinstance(app.screen, InterScreen)
