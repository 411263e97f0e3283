"""The keys of the non-dimensional model and of FREQ (``states``, ``reference_frequency``,
``freq``, ``unbalance``) are INTER menu rows: edited on Model III with Textual's Pilot, the
engine's result follows, a bad value is refused with the model's one-line message, and saving
writes each key as it was typed."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from thesis1.model import load_models

from tests.thesis_data import MODELS_TOML
from tests.pilot_helpers import (aio, edit_row as _edit_row, model_table as _table, saved,
                           settle as _settle)

pytest.importorskip("textual")

from textual.widgets import Input, Static  # noqa: E402

from thesis1.app.main import Thesis1App  # noqa: E402
from thesis1.app.save_dialog import SaveDialog  # noqa: E402


async def _save(pilot) -> None:
    await pilot.press("s")
    await pilot.pause()
    assert isinstance(pilot.app.screen, SaveDialog)
    await pilot.press("enter")
    await saved(pilot, pilot.app)


async def _refused(pilot, app, field: str, text: str, message: str) -> None:
    """A bad value: refused with the model's one line, the model as it was."""
    m = app.current_model
    await _edit_row(pilot, app, field, text)
    assert app.current_model is m, field
    assert str(app.screen.query_one("#edit-error", Static).render()) == "refused: " + message
    assert app.screen.query_one("#edit-input", Input).value == text      # still editing
    await pilot.press("escape")
    await pilot.pause()


def _app(tmp_path):
    src = tmp_path / "m.toml"
    shutil.copy(MODELS_TOML, src)
    return src, Thesis1App(str(src), load_models(src), model_name="III")


@aio
async def test_states_and_reference_frequency_are_edited_and_saved(tmp_path):
    src, app = _app(tmp_path)
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(app, pilot)
        rows = {r.field: r for r in app.screen.menu_rows()}
        assert (rows["states"].value, rows["states"].default) == ("physical", True)
        assert (rows["reference_frequency"].value, rows["reference_frequency"].default) \
            == ("√(k_s/M)", True)
        before = app.screen.run_result["ABMAT"]
        assert before.system.scaling is None
        # the default ω = √(k_s/M) of Model III: k_s = 5e5 N/m, M = 25 kg
        assert before.reference_frequency == pytest.approx((5e5 / 25) ** 0.5, rel=1e-12)

        await _edit_row(pilot, app, "states", "nondimensional")
        await _edit_row(pilot, app, "reference_frequency", "100")
        m = app.current_model
        assert (m.rotor.states, m.rotor.reference_frequency) == ("nondimensional", 100.0)
        abmat = app.screen.run_result["ABMAT"]
        assert abmat.system.scaling is not None and abmat.reference_frequency == 100.0
        # the same physics: A's eigenvalues do not depend on the states' units.  Tolerance:
        # the two pairs near 141.42 rad/s are 1.2e-3 apart, so round-off eps·‖A‖ (‖A‖ ≈ 2e4
        # in m, m/s) may move them by at worst eps·‖A‖²/(gap·|λ|) ≈ 5e-7 of |λ| ≈ 141
        np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(abmat.A)),
                                   np.sort_complex(np.linalg.eigvals(before.A)), rtol=2e-6)
        rows = {r.field: r for r in app.screen.menu_rows()}
        assert (rows["states"].value, rows["reference_frequency"].value) \
            == ("nondimensional", "100")

        await _refused(pilot, app, "states", "bogus",
                       "model 'III': states: expected one of 'physical', 'nondimensional', "
                       "got 'bogus'")
        await _refused(pilot, app, "reference_frequency", "-3",
                       "model 'III': reference_frequency: must be positive, got -3")
        await _save(pilot)
    table = _table(src.read_text(), "III")
    assert 'states = "nondimensional"\n' in table
    assert "reference_frequency = 100\n" in table
    again = next(x for x in load_models(src) if x.name == "III")
    assert (again.rotor.states, again.rotor.reference_frequency) == ("nondimensional", 100.0)


@aio
async def test_freq_and_unbalance_are_edited_and_saved(tmp_path):
    src, app = _app(tmp_path)
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(app, pilot)
        rows = {r.field: r for r in app.screen.menu_rows()}
        assert (rows["freq"].value, rows["unbalance"].value) == ("default", "none")
        assert app.screen.run_result["FREQ"].unbalance is None

        await _edit_row(pilot, app, "freq", "{ from = 1, to = 1e3, points = 50 }")
        await _edit_row(pilot, app, "unbalance", "{ mass_eccentricity = 1e-5 }")
        m = app.current_model
        assert (m.freq.start, m.freq.stop, m.freq.points) == (1.0, 1000.0, 50)
        assert m.unbalance.mass_eccentricity == 1e-5
        run = app.screen.run_result
        assert run.error is None, run.error
        freq = run["FREQ"]
        assert freq.unbalance is not None
        np.testing.assert_allclose(freq.omega, np.geomspace(1.0, 1000.0, 50), rtol=1e-12)

        await _refused(pilot, app, "unbalance", "{ mass_eccentricity = -1 }",
                       "model 'III': unbalance.mass_eccentricity: must be positive, got -1")
        await _refused(pilot, app, "freq", "{ from = 1, to = 1e3 }",
                       "model 'III': freq.points: missing (a grid needs from, to and points)")
        await _refused(pilot, app, "freq", "{ from = 1,",
                       "model 'III': freq: expected a TOML value like "
                       "{ from = 1, to = 1e4, points = 400 }, got '{ from = 1,'")
        await _save(pilot)
    table = _table(src.read_text(), "III")
    assert "freq = { from = 1, to = 1e3, points = 50 }\n" in table
    assert "unbalance = { mass_eccentricity = 1e-5 }\n" in table
    again = next(x for x in load_models(src) if x.name == "III")
    assert again.unbalance.mass_eccentricity == 1e-5 and again.freq.points == 50


@aio
async def test_an_empty_value_removes_the_key(tmp_path):
    src, app = _app(tmp_path)
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(app, pilot)
        await _edit_row(pilot, app, "unbalance", "{ mass_eccentricity = 1e-5 }")
        assert app.current_model.unbalance is not None
        await _edit_row(pilot, app, "unbalance", "none")
        assert app.current_model.unbalance is None
        assert app.screen.run_result["FREQ"].unbalance is None
