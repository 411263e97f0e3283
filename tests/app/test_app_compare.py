"""The comparison of methods in the app (Textual's Pilot): rows that never wrap at 80 columns, a
method applied from a row, a failed comparison that says why.

Expected numbers come from the thesis (Table 4.1.1, the Fortran's labels) or are recomputed
here independently of thesis1.bearing (eq. 3.3, 3.4, 3.12 and eq. 4.2 by hand) or by the engine
on the model the edit should have produced, never copied from the app's own output.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.pilot_helpers import aio, settle as _settle

pytest.importorskip("textual")

from textual.widgets import Static  # noqa: E402

from tests.app.app_helpers import (  # noqa: E402
    new_app as _app, running as _running, thesis_models as _models)
from thesis1.app.inter_screen import InterScreen  # noqa: E402


# -- the comparison ----------------------------------------------------------------------------

@aio
async def test_a_comparison_that_fails_says_why_and_the_app_stays(monkeypatch):
    from thesis1.app import inter_screen as app_main

    def broken(model, pole_set):
        raise RuntimeError("no methods today")

    monkeypatch.setattr(app_main, "compared", broken)
    app = _app()
    seen = []
    async with _running(app) as pilot:
        monkeypatch.setattr(app, "notice", lambda message, **kw: seen.append((message, kw)))
        await pilot.press("c")
        await _settle(app, pilot)
        assert app.is_running
        assert seen == [("comparing the methods…", {}),
                        ("RuntimeError: no methods today",
                         {"title": "comparison", "severity": "error"})]
        await pilot.press("c")                  # the failed one is over: a new one starts
        await _settle(app, pilot)
        assert seen[-2][0] == "comparing the methods…"


@aio
async def test_compare_rows_never_wrap_at_80_and_a_method_is_applied_from_it():
    from thesis1.analysis.compare import compare
    from thesis1.app.compare_screen import CompareScreen
    from thesis1.present.compare import comparison_text

    app = _app()
    async with _running(app) as pilot:
        await pilot.press("c")
        await _settle(app, pilot)
        screen = app.screen
        assert isinstance(screen, CompareScreen)
        expected = compare(_models()[2], 1)
        assert screen.text == comparison_text(expected)
        lines = screen.text.rstrip("\n").split("\n")
        shown = screen.query_one("#compare-text", Static)
        assert shown.size.height == len(lines)                 # one screen line per row
        assert shown.size.width == max(len(line) for line in lines)
        table = screen.query_one("#compare-table")
        assert shown.size.width > table.size.width             # wider than 80: it scrolls
        await pilot.press("right", "right")
        assert table.scroll_x == 16
        assert screen.methods == [getattr(r, "label", r.method) for r in expected.rows]
        # apply a row to the model: robust, then luenberger with the block form
        for label in ("robust", "luenberger (blocks)"):
            if not isinstance(app.screen, CompareScreen):
                await pilot.press("c")
                await _settle(app, pilot)
            screen = app.screen
            methods = screen.query_one("#compare-methods")
            steps = screen.methods.index(label) - methods.highlighted
            await pilot.press(*(["down"] * steps if steps > 0 else ["up"] * -steps))
            await pilot.press("enter")
            await _settle(app, pilot)
            assert isinstance(app.screen, InterScreen)
            row = next(r for r in expected.rows if getattr(r, "label", r.method) == label)
            assert app.current_model.method == row.method
            assert app.current_model.desired_form == row.desired_form
            assert np.array_equal(app.screen.run_result["GAIN"].K, row.K)
        assert "edited" in str(app.screen.query_one("#menu-title", Static).render())
