"""Undo, redo and revert in the app (Textual's Pilot), and K copied as NumPy or MATLAB source that
reads back exactly (with the lecture's sign where the model states it).

Expected numbers come from the thesis (Table 4.1.1, the Fortran's labels) or are recomputed
here independently of thesis1.bearing (eq. 3.3, 3.4, 3.12 and eq. 4.2 by hand) or by the engine
on the model the edit should have produced, never copied from the app's own output.
"""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.stages import run

from tests.pilot_helpers import aio, settle as _settle, toasts

pytest.importorskip("textual")

from textual.widgets import Static  # noqa: E402

from tests.app.app_helpers import (  # noqa: E402
    edit as _edit, new_app as _app, running as _running)


# -- undo, redo, revert, copy K -------------------------------------------------------------

def _notices(app) -> list[str]:
    return toasts(app)


@aio
async def test_undo_and_redo_walk_the_edits_of_a_model():
    app = _app()
    async with _running(app, (120, 40)) as pilot:
        bundled = app.current_model
        await _edit(pilot, app, "3", "0.0004")
        await _edit(pilot, app, "7", "30")
        assert (app.current_model.rotor.clearance, app.current_model.rotor.mass) == (0.0004, 30)
        await pilot.press("u")
        await _settle(app, pilot)
        assert (app.current_model.rotor.clearance, app.current_model.rotor.mass) == (0.0004, 25)
        assert "undone: 7 MASS PER LAND 30 → 25 kg" in _notices(app)
        await pilot.press("u")
        await _settle(app, pilot)
        assert app.current_model == bundled and not app.is_edited("III")
        assert "● edited" not in str(app.screen.query_one("#menu-title", Static).render())
        # the run shown is the bundled model's, bit for bit
        assert np.array_equal(app.screen.run_result["GAIN"].K, run(bundled)["GAIN"].K)
        await pilot.press("u")
        await _settle(app, pilot)
        assert "nothing to undo on model III" in _notices(app)
        await pilot.press("U")
        await _settle(app, pilot)
        assert app.current_model.rotor.clearance == 0.0004
        assert "redone: 3 CLEARANCE 0.0009 → 0.0004 m" in _notices(app)
        # a new edit forgets what was undone
        await _edit(pilot, app, "8", "0.2")
        await pilot.press("U")
        await _settle(app, pilot)
        assert "nothing to redo on model III" in _notices(app)
        assert app.current_model.rotor.viscosity == 0.2


@aio
async def test_revert_brings_back_the_file_and_can_be_undone():
    app = _app()
    async with _running(app, (120, 40)) as pilot:
        bundled = app.current_model
        await _edit(pilot, app, "3", "0.0004")
        await _edit(pilot, app, "9", "-2, -2, -2, -2")
        edited = app.current_model
        app.screen.action_revert()
        await _settle(app, pilot)
        assert app.current_model == bundled
        assert ("reverted to models.toml: 9-12 POLES -2, -2, -2, -2 → "
                "-1+0.5j, -1-0.5j, -1.25, -1.5 1/s; 3 CLEARANCE 0.0004 → 0.0009 m "
                "(u undoes it)") in _notices(app)
        await pilot.press("u")
        await _settle(app, pilot)
        assert app.current_model == edited
        app.screen.action_revert()
        app.screen.action_revert()
        await _settle(app, pilot)
        assert "model III is as models.toml has it" in _notices(app)


@aio
async def test_copy_gain_gives_K_as_source_that_reads_back_exactly():
    app = _app()
    async with _running(app, (120, 40)) as pilot:
        await pilot.press("y")
        await pilot.pause()
        K = app.screen.run_result["GAIN"].K
        ns = {"np": np}
        exec(app.clipboard, ns)
        assert np.array_equal(ns["K"], K) and ns["K"].shape == (2, 4)
        assert any(m.startswith("copied K (2×4, u = K x + v) as NumPy: K = np.array([[")
                   for m in _notices(app))
        app.screen.action_copy_gain("matlab")
        text = app.clipboard
        assert text.startswith("K = [") and text.endswith("];")
        rows = [[float(v) for v in row.split()] for row in text[5:-2].split(";")]
        assert np.array_equal(np.array(rows), K)


@aio
async def test_copy_gain_uses_the_lecture_sign_for_a_model_that_states_it():
    # The lecture's double integrator: z'' = u with poles -1, -2 is s² + 3 s + 2, so
    # u = -K z with K = [2, 3] (the thesis's K is its negative)
    app = _app(name="double-integrator")
    async with _running(app, (120, 40)) as pilot:
        await pilot.press("y")
        await pilot.pause()
        ns = {"np": np}
        exec(app.clipboard, ns)
        assert np.allclose(ns["K"], [[2.0, 3.0]], rtol=1e-12)
        assert any("(1×2, u = −K x) as NumPy" in m for m in _notices(app))
