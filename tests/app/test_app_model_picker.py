"""Picking another model in the app (Textual's Pilot): m keeps the stage being read; Table
4.1.1's clearances are what the menu starts from.

Expected numbers come from the thesis (Table 4.1.1, the Fortran's labels) or are recomputed
here independently of thesis1.bearing (eq. 3.3, 3.4, 3.12 and eq. 4.2 by hand) or by the engine
on the model the edit should have produced, never copied from the app's own output.
"""

from __future__ import annotations

import pytest

from tests.thesis_data import TABLE_4_1_1
from tests.pilot_helpers import aio, settle as _settle

pytest.importorskip("textual")

from tests.app.app_helpers import (  # noqa: E402
    new_app as _app, running as _running, value_shown as _value_shown)


# -- the model picker -------------------------------------------------------------------------

@aio
async def test_m_picks_another_model_and_keeps_the_stage():
    app = _app()
    async with _running(app, (100, 30)) as pilot:
        await pilot.press("n")                # EIGEN
        await pilot.press("m")
        await pilot.pause()
        await pilot.press("up", "up", "enter")   # from III up to I
        await _settle(app, pilot)
        assert app.current_model.name == "I"
        assert app.screen.stage == "EIGEN"
        assert _value_shown(app, "3") == "0.000126"      # Table 4.1.1, Model I
        # Table 4.1.3, Model I: -383.652 and -52.130 among the eigenvalues
        ev = app.screen.run_result["EIGEN"].eigenvalues
        assert min(abs(ev - (-383.652))) < 1e-3 and min(abs(ev - (-52.130))) < 1e-3


def test_table_4_1_1_clearances_are_what_the_menu_starts_from(models):
    # guards the fixtures this file relies on
    assert models["III"].rotor.clearance == TABLE_4_1_1["III"][2]
