"""Stepping through the stages in the app (Textual's Pilot): n/p and ←/→, a click on the stage
bar, what EIGEN and COE show, RUN1/RUN2 drawing their panels.

Expected numbers come from the thesis (Table 4.1.1, the Fortran's labels) or are recomputed
here independently of thesis1.bearing (eq. 3.3, 3.4, 3.12 and eq. 4.2 by hand) or by the engine
on the model the edit should have produced, never copied from the app's own output.
"""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.stages import stage_names

from tests.pilot_helpers import aio

pytest.importorskip("textual")

from textual.widgets import Static  # noqa: E402

from tests.app.app_helpers import (  # noqa: E402
    hand_A, new_app as _app, panel_text as _text,
    running as _running)
from thesis1.app.banner import Banner  # noqa: E402
from thesis1.app.inter_menu import InterMenu  # noqa: E402
from thesis1.app.stage_bar import StageBar  # noqa: E402
from thesis1.app.stage_view import StageView  # noqa: E402


# -- the stages -------------------------------------------------------------------------------

HEADINGS = {"ABMAT": "DYNAMIC MATRIX", "EIGEN": "EIGEN SOLUTION",
            "RUN1": "OPEN LOOP STATES OF SYSTEM",
            "COM": "SELECTED CONTROLLABILITY MATRIX", "TMAT": "T-MATRIX",
            "ATRA": "A-TFORMED MATRIX (A*T*AINV)",
            "SEIG": "COEFF. OF CHARACTERISTIC MATRIX(SYSTEM)", "DEIG": "DESIRED MATRIX",
            "GAIN": "TRANSFORMED GAIN MATRIX", "COE": "CLOSED LOOP MATRIX AFTER FEEDBACK(A+BK)",
            "RUN2": "CLOSED LOOP STATES AFTER STATE FEEDBACK",
            "FREQ": "CHARACTERISTIC EQUATION Δ(s) = |sI − A| (EQ. 3.18)",
            "MARGINS": "STABILITY MARGINS AT THE PLANT INPUT, L(s) = −K (sI − A)⁻¹ B"}


@aio
async def test_n_and_p_walk_the_stages_of_the_model():
    app = _app()
    async with _running(app, (100, 30)) as pilot:
        bar = app.screen.query_one(StageBar)
        names = stage_names(app.current_model)          # no observer: OBS does not apply
        assert names == tuple(HEADINGS)
        seen = [bar.current]
        for _ in range(len(names) - 1):
            await pilot.press("n")
            await pilot.pause()
            seen.append(bar.current)
            assert f"*** {HEADINGS[bar.current]} ***" in _text(app)
        assert seen == list(names)
        for name in reversed(names[:-1]):
            await pilot.press("p")
            await pilot.pause()
            assert bar.current == name
        await pilot.press("left")            # ← before ABMAT goes round to MARGINS
        assert bar.current == "MARGINS"
        await pilot.press("right")
        assert bar.current == "ABMAT"


@aio
async def test_left_right_change_stage_even_when_the_panel_has_the_keys():
    app = _app()
    async with _running(app, (100, 30)) as pilot:
        await pilot.press("tab")
        assert app.screen.query_one(StageView).has_focus
        await pilot.press("right", "right")
        assert app.screen.stage == "RUN1"
        await pilot.press("left")
        assert app.screen.stage == "EIGEN"
        await pilot.press("tab")
        assert app.screen.query_one(InterMenu).has_focus


@aio
async def test_a_click_on_the_stage_bar_shows_that_stage():
    app = _app()
    async with _running(app, (120, 40)) as pilot:
        bar = app.screen.query_one(StageBar)
        plain = bar.render().plain
        x = plain.index("GAIN")
        await pilot.click(StageBar, offset=(x + 1, 0))
        await pilot.pause()
        assert app.screen.stage == "GAIN"
        assert "*** TRANSFORMED GAIN MATRIX ***" in _text(app)


@aio
async def test_eigen_shows_the_modes_and_coe_its_verdict():
    app = _app()
    async with _running(app, (120, 40)) as pilot:
        await pilot.press("n")
        await pilot.pause()
        text = _text(app)
        # Table 4.1.3, Model III: -0.109 ± 141.421j and -0.597 ± 141.420j; to the six
        # decimals shown, the eigenvalues of A computed here from the bearing formulas
        for z in np.linalg.eigvals(hand_A(0.0009)):
            assert f"{z.real:.6f}" in text and f"{abs(z.imag):.6f}" in text
        app.screen.goto_stage("COE")
        await pilot.pause()
        verdict = app.screen.query_one(".verdict", Static)
        assert verdict.has_class("-ok")
        assert str(verdict.render()).startswith(
            "closed-loop eigenvalues match the desired ones (")
        assert not app.screen.query_one(Banner).problems or all(
            p.stage != "COE" for p in app.screen.query_one(Banner).problems)


@aio
async def test_run_stages_draw_their_panels():
    from thesis1.app.trace_plot import TracePlot

    app = _app()
    async with _running(app, (100, 40)) as pilot:
        await pilot.press("n", "n")
        await pilot.pause()
        plots = list(app.screen.query(TracePlot))
        assert [p.panel for p in plots][:2] == ["displacement", "velocity"]
        await pilot.press("p", "p", "p", "p", "p")   # RUN2 (before FREQ, MARGINS): the effort
        await pilot.pause()
        plots = list(app.screen.query(TracePlot))
        assert "effort" in [p.panel for p in plots]
