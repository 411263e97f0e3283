"""Keys in a burst (a paste without bracketed paste, ssh, a fast typist, a loaded machine):
applied in the order they arrived, to the row the user chose (issue 23 §1).

The keys are posted to the app all at once, as the terminal driver posts them, without waiting
for one to be handled before the next (``pilot.press`` waits; a burst does not)."""

from __future__ import annotations

import pytest

from thesis1.model import load_models

from tests.thesis_data import MODELS_TOML
from tests.pilot_helpers import aio, settle

pytest.importorskip("textual")

from tests.app.app_helpers import key_event  # noqa: E402
from thesis1.app.edit_line import EditLine  # noqa: E402
from thesis1.app.main import Thesis1App  # noqa: E402


def burst(app, *keys: str) -> None:
    """Post ``keys`` to the app in one go (none waits for the one before to be handled)."""
    for k in keys:
        app.post_message(key_event(k))


def typed(text: str) -> list[str]:
    return list(text)


def _app() -> Thesis1App:
    return Thesis1App(str(MODELS_TOML), load_models(MODELS_TOML), model_name="III")


async def _started(app, pilot):
    await settle(app, pilot)
    assert app.session.model.rotor.clearance == 0.0009      # Table 4.1.1, Model III


@aio
async def test_backspace_then_digits_in_one_burst_keep_their_order():
    """Spring stiffness (6) edited to 600001: the old 500000 selected, Backspace deletes it,
    then 600001 is typed — applied in that order (it was accepted as 60000)."""
    app = _app()
    async with app.run_test(size=(80, 24)) as pilot:
        await _started(app, pilot)
        burst(app, "6", "enter", "backspace", *typed("600001"), "enter")
        await settle(app, pilot)
        assert app.session.model.rotor.spring_stiffness == 600001
        assert not app.screen.query_one(EditLine).active


@aio
async def test_keys_after_enter_reach_the_edit_line_it_opens():
    """`3`, then `enter ctrl+u 0.000` in one burst, then `3 enter`: the clearance is 0.0003
    (the keys after enter reached the menu: 3 m was committed)."""
    app = _app()
    async with app.run_test(size=(80, 24)) as pilot:
        await _started(app, pilot)
        burst(app, "3")
        await pilot.pause()
        burst(app, "enter", "ctrl+u", *typed("0.000"))
        await pilot.pause()
        burst(app, "3", "enter")
        await settle(app, pilot)
        assert app.session.model.rotor.clearance == 0.0003
        assert [m.rotor.clearance for m in app.session.undo_stack["III"]] == [0.0009]


@aio
async def test_one_burst_of_several_edits_edits_each_row_chosen():
    """Edits across rows and a stage step, all in one burst: each value to its own row."""
    app = _app()
    async with app.run_test(size=(80, 24)) as pilot:
        await _started(app, pilot)
        burst(app, "3", "enter", *typed("0.0004"), "enter", "7", "enter", *typed("30"),
              "enter", "n", "n", "1", "enter", *typed("0.03"), "enter")
        await settle(app, pilot)
        r = app.session.model.rotor
        assert (r.clearance, r.mass, r.land_length) == (0.0004, 30, 0.03)
        assert app.screen.stage == "RUN1"
        assert [m.rotor.clearance for m in app.session.undo_stack["III"]][:1] == [0.0009]
        assert len(app.session.undo_stack["III"]) == 3
