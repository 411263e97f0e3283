"""Nothing ends the app with unsaved edits (issue 23 §3): a paste that would overflow the
parser is refused with the reason, an unexpected error is shown and the app stays up."""

from __future__ import annotations

import pytest

from thesis1.model import load_models

from tests.thesis_data import MODELS_TOML
from tests.pilot_helpers import aio, settle

pytest.importorskip("textual")

from textual import events  # noqa: E402
from textual.widgets import Static  # noqa: E402

from thesis1.app import inter_screen as app_main  # noqa: E402
from thesis1.app.edit_line import EditLine  # noqa: E402
from thesis1.app.edits import MAX_NESTING, nesting  # noqa: E402
from thesis1.app.main import Thesis1App  # noqa: E402


def _app() -> Thesis1App:
    return Thesis1App(str(MODELS_TOML), load_models(MODELS_TOML), model_name="III")


def _error(app) -> str:
    return str(app.screen.query_one("#edit-error", Static).render())


def test_nesting_counts_the_deepest_brackets():
    assert nesting("[[0, 1], [-2, -3]]") == 2
    assert nesting("{ overshoot = 0.1 }") == 1
    assert nesting("[" * 600 + "]" * 600) == 600
    assert nesting("]]]][") == 1
    assert nesting("-1.5") == 0


@aio
async def test_a_600_deep_paste_is_refused_with_the_reason_and_the_app_stays():
    app = _app()
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(app, pilot)
        before = app.session.model
        app.screen.edit_field("freq")               # FREQ's grid: a TOML value
        await pilot.pause()
        app.post_message(events.Paste("[" * 600 + "]" * 600))
        app.post_message(events.Key("enter", "\r"))
        await settle(app, pilot)
        assert app.is_running
        assert _error(app) == (f"refused: model 'III': freq: brackets nested 600 deep (at most "
                               f"{MAX_NESTING}: a matrix is 2)")
        assert app.screen.query_one(EditLine).active        # still editing, nothing taken
        assert app.session.model == before
        await pilot.press("escape")
        assert not app.screen.query_one(EditLine).active


@aio
async def test_an_unexpected_error_in_an_edit_is_shown_and_the_edits_kept(monkeypatch):
    app = _app()
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(app, pilot)
        await pilot.press("3", "enter", *"0.0004", "enter")      # an edit, unsaved
        await settle(app, pilot)
        edited = app.session.model
        assert edited.rotor.clearance == 0.0004

        def broken(*args):
            raise RecursionError("maximum recursion depth exceeded")

        monkeypatch.setattr(app_main, "apply_edit", broken)
        await pilot.press("7", "enter", "3", "0", "enter")
        await settle(app, pilot)
        assert app.is_running
        assert _error(app) == ("refused: unexpected error, the value is not taken: "
                               "RecursionError: maximum recursion depth exceeded")
        assert app.session.model == edited
        assert app.session.edited_names() == {"III"}


@aio
async def test_an_unexpected_error_in_a_key_is_a_notice_not_the_end(monkeypatch):
    app = _app()
    seen = []
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(app, pilot)
        monkeypatch.setattr(app, "notice", lambda message, **kw: seen.append((message, kw)))

        def broken(delta):
            raise ZeroDivisionError("division by zero")

        monkeypatch.setattr(app.screen, "action_step", broken)
        await pilot.press("n")
        await pilot.pause()
        assert app.is_running
        assert seen == [("ZeroDivisionError: division by zero",
                         {"title": "unexpected error", "severity": "error", "timeout": 10})]
