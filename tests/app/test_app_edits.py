"""Editing in the app (Textual's Pilot): a value accepted and recomputed (checked against A and
B built by hand, eq. 4.2), a bad one refused in place, switches 13/14, a whole pole list or
specifications on rows 9–12, the rows beyond INTER's fifteen (RUN2, the reference step, the
method and desired form), and keys arriving at paste speed.

Expected numbers come from the thesis (Table 4.1.1, the Fortran's labels) or are recomputed
here independently of thesis1.bearing (eq. 3.3, 3.4, 3.12 and eq. 4.2 by hand) or by the engine
on the model the edit should have produced, never copied from the app's own output.
"""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.model import load_models
from thesis1.stages import run

from tests.thesis_data import MODELS_TOML
from tests.pilot_helpers import aio, settle as _settle

pytest.importorskip("textual")

from textual import events  # noqa: E402
from textual.widgets import Input  # noqa: E402

from tests.app.app_helpers import (  # noqa: E402
    HAND_B, burst as _burst, edit as _edit, edit_error as _error, edit_field as _edit_field,
    hand_A, keys_of as _keys_of, menu_row as _row, new_app as _app, panel_text as _text,
    running as _running, thesis_models as _models, value_shown as _value_shown)
from thesis1.app.edit_line import EditLine  # noqa: E402
from thesis1.app.inter_menu import InterMenu  # noqa: E402


# -- edits -----------------------------------------------------------------------------------

@aio
async def test_an_edit_shows_the_new_value_on_its_menu_line():
    """The menu as drawn after an edit (the screen's own text): the edited row shows the new
    value, the others what they showed."""
    app = _app()
    async with _running(app, (120, 40)) as pilot:
        menu = app.screen.query_one(InterMenu)

        def line(key: str) -> str:
            for i in range(menu.option_count):
                text = str(menu.get_option_at_index(i).prompt)
                if text.lstrip().startswith(f"{key} "):
                    return text
            raise AssertionError(f"no menu line {key}")

        radius_before = line("2")
        assert "0.0009" in line("3")
        await _edit(pilot, app, "3", "0.0004")
        assert "0.0004" in line("3") and "0.0009" not in line("3")
        assert line("2") == radius_before


@aio
async def test_editing_the_clearance_recomputes_eigen_and_gain():
    app = _app()
    async with _running(app, (120, 40)) as pilot:
        app.screen.goto_stage("GAIN")            # read GAIN while editing
        await pilot.pause()
        before = app.screen.run_result
        await _edit(pilot, app, "3", "0.0004")
        assert app.screen.stage == "GAIN"   # the view stays on the stage being read
        assert _value_shown(app, "3") == "0.0004"
        r = app.screen.run_result
        assert r is not before and r.model.rotor.clearance == 0.0004
        # EIGEN: the eigenvalues of A built by hand for c = 0.0004
        A = hand_A(0.0004)
        assert np.allclose(r["ABMAT"].A, A, rtol=1e-12, atol=1e-12)
        assert np.allclose(np.sort_complex(r["EIGEN"].eigenvalues),
                           np.sort_complex(np.linalg.eigvals(A)), rtol=1e-10)
        # GAIN: K places the desired poles on the hand-built A and B
        K = r["GAIN"].K
        closed = np.linalg.eigvals(A + HAND_B @ K)
        desired = [complex(-1, 0.5), complex(-1, -0.5), -1.25, -1.5]
        assert np.allclose(np.sort_complex(closed), np.sort_complex(desired), rtol=1e-8)
        # … and is what the engine gives for that value
        engine = run(load_models(MODELS_TOML)[2].with_values(clearance=0.0004))
        assert np.array_equal(K, engine["GAIN"].K)
        app.screen.goto_stage("EIGEN")
        await pilot.pause()
        re = f"{np.real(engine['EIGEN'].eigenvalues[0]):.6f}"
        assert re in _text(app)


@aio
async def test_a_bad_value_is_refused_in_place_and_the_old_one_kept():
    app = _app()
    async with _running(app) as pilot:
        before = app.screen.run_result
        await _edit(pilot, app, "3", "-1")
        assert _error(app) == "refused: model 'III': clearance: must be positive, got -1.0"
        assert app.screen.query_one("#edit-input", Input).value == "-1"   # still editing
        assert app.current_model.rotor.clearance == 0.0009
        assert _value_shown(app, "3") == "0.0009"
        assert app.screen.run_result is before                          # nothing recomputed
        assert not app.edited_names()
        await pilot.press("escape")
        assert app.screen.query_one(InterMenu).has_focus
        assert not app.screen.query_one("#edit").has_class("-active")
        # a word is refused with the engine's own words
        await _edit(pilot, app, "8", "oil")
        assert _error(app) == (
            "refused: model 'III': viscosity: expected a number, got the string 'oil'")
        await pilot.press("escape")
        # an imaginary part must be given with its + sign, as INTER asked
        await _edit(pilot, app, "10", "-0.5")
        assert "give it with the + sign" in _error(app)


@aio
async def test_switch_13_hides_the_matrices_and_14_the_plots():
    from thesis1.app.trace_plot import TracePlot

    app = _app()
    async with _running(app, (100, 30)) as pilot:
        assert "*** DYNAMIC MATRIX ***" in _text(app)
        await pilot.press("1", "3", "enter")
        await pilot.pause()
        assert _value_shown(app, "13") == "no"
        text = _text(app)
        assert "DYNAMIC MATRIX" not in text
        assert text.startswith("ABMAT: A is 4×4, B is 4×2")
        await pilot.press("n", "n")
        await pilot.pause()
        assert len(app.screen.query(TracePlot)) >= 2
        await pilot.press("1", "4", "enter")
        await pilot.pause()
        assert len(app.screen.query(TracePlot)) == 0


# -- 9–12: a whole pole list on any row, the highlight kept on the poles -----------------------

@aio
async def test_any_pole_row_takes_a_whole_list_and_the_highlight_stays_on_the_poles():
    app = _app()
    async with _running(app) as pilot:
        menu = app.screen.query_one(InterMenu)
        await _edit(pilot, app, "9", "-2, -2, -2, -2")
        assert _error(app) == ""
        assert app.current_model.pole_sets[0] == (-2, -2, -2, -2)
        assert [r.key for r in menu.rows][8:12] == ["9-12", "13", "14", "15"]
        assert menu.current_row.key == "9-12"          # not 13
        # the closed loop of the hand-built A and B has the quadruple pole -2 (a defective
        # eigenvalue: the computed ones scatter by about eps^(1/4) ≈ 1e-4 around it)
        K = app.screen.run_result["GAIN"].K
        closed = np.linalg.eigvals(hand_A(0.0009) + HAND_B @ K)
        assert np.max(np.abs(closed + 2)) < 1e-3
        # the next enter edits the poles again; it does not switch numerical output off
        await pilot.press("enter")
        await pilot.pause()
        assert app.current_model.numerical_output is True
        edit = app.screen.query_one(EditLine)
        assert edit.active and edit.row.kind == "poles"
        assert edit.text == "-2, -2, -2, -2"
        await _burst(pilot, _keys_of("-1+0.5j, -1-0.5j, -1.25, -1.5⏎"))
        await _settle(app, pilot)
        assert [r.key for r in menu.rows][8:12] == ["9", "10", "11", "12"]
        assert menu.current_row.key == "9"             # back to the four rows, on 9
        # rows 10, 11 and 12 take a list too
        for key in ("10", "11", "12"):
            await _edit(pilot, app, key if key != "10" else "10", "-3 -3 -4 -4")
            assert app.current_model.pole_sets[0] == (-3, -3, -4, -4), key
            assert menu.current_row.key == "9-12"
            await _edit(pilot, app, "9", "-1+0.5j, -1-0.5j, -1.25, -1.5")
            assert menu.current_row.key == "9"
        # a list without the conjugate is refused with the engine's words
        await _edit(pilot, app, "11", "-1+0.5j, -1.25, -1.5, -2")
        assert _error(app).startswith("refused: model 'III': ")
        assert "not closed under conjugation" in _error(app)


@aio
async def test_a_pole_row_takes_specifications_and_deig_shows_the_formulas():
    """Issue 11: on rows 9–12, "overshoot = 0.1, settling_time = 4" gives the dominant pair of
    the second-order formulas (ζ = −ln OS/√(π² + ln² OS), ωn = 4/(ζ t_s): −1 ± 1.364j) and the
    other two poles five times farther left; a bad key is refused with the engine's words."""
    import math

    app = _app()
    async with _running(app, (120, 40)) as pilot:
        await _edit(pilot, app, "9", "overshoot = 0.1, settling_time = 4")
        assert _error(app) == ""
        model = app.current_model
        zeta = -math.log(0.1) / math.sqrt(math.pi ** 2 + math.log(0.1) ** 2)
        wn = 4 / (zeta * 4)
        pair = complex(-zeta * wn, wn * math.sqrt(1 - zeta ** 2))
        assert model.specs.overshoot == 0.1 and model.specs.settling_time == 4.0
        poles = model.pole_sets[0]
        assert abs(poles[0] - pair) < 1e-12 and abs(poles[1] - pair.conjugate()) < 1e-12
        assert abs(pair - complex(-1, 1.364)) < 1e-3
        assert all(p.real <= 5 * pair.real + 1e-12 for p in poles[2:])
        assert app.screen.run_result.ok
        await _edit(pilot, app, "9", "overshot = 0.1")
        assert "specs.overshot: unknown key (did you mean 'overshoot'?)" in _error(app)
        assert app.current_model.specs.overshoot == 0.1          # the old value stays


# -- beyond INTER's fifteen: method, desired form, RUN1/RUN2 ------------------------------------

@aio
async def test_run2_settings_are_edited_and_validated_like_the_rest():
    app = _app()
    async with _running(app, (120, 40)) as pilot:
        await _edit_field(pilot, app, "run2.dt", "0.05")
        assert app.current_model.run2.dt == 0.05
        r2 = app.screen.run_result["RUN2"]
        assert r2.dt == 0.05 and len(r2.t) == 5001
        assert r2.t[-1] == pytest.approx(5000 * 0.05, rel=1e-12)
        await _edit_field(pilot, app, "run2.steps", "600")
        r2 = app.screen.run_result["RUN2"]
        assert len(r2.t) == 601 and r2.t[-1] == pytest.approx(30.0, rel=1e-12)
        # refused in place with the engine's reason; nothing recomputed
        before = app.screen.run_result
        await _edit_field(pilot, app, "run2.dt", "-1")
        assert _error(app) == "refused: model 'III': run2.dt: must be positive, got -1.0"
        await pilot.press("escape")
        await _edit_field(pilot, app, "run2.steps", "abc")
        assert _error(app) == ("refused: model 'III': run2.steps: expected a whole number "
                               "from 1 to 10000000, got the string 'abc'")
        await pilot.press("escape")
        await _edit_field(pilot, app, "run2.x0", "1e-4, 0")
        assert _error(app) == "refused: model 'III': run2.x0: expected 4 numbers, got 2"
        await pilot.press("escape")
        assert app.screen.run_result is before
        # x0 given: RUN2 starts there
        await _edit_field(pilot, app, "run2.x0", "1e-4, 0, 2e-4, 0")
        assert list(app.screen.run_result["RUN2"].x[0]) == [1e-4, 0, 2e-4, 0]
        # an empty value restores THESIS1's default dt (0.1 s for a rotor)
        await _edit_field(pilot, app, "run2.dt", "")
        assert app.current_model.run2.dt is None
        assert app.screen.run_result["RUN2"].dt == 0.1
        assert _row(app, field="run2.dt").default


@aio
async def test_a_reference_step_is_a_run2_setting_of_a_model_with_outputs():
    app = _app(name="III-sensors")                 # C = the two displacements
    async with _running(app, (120, 40)) as pilot:
        fields = [r.field for r in app.screen.query_one(InterMenu).rows]
        assert "run2.reference" in fields and "run1.reference" not in fields
        assert _row(app, field="run2.reference").value == "none"
        await _edit_field(pilot, app, "run2.reference", "1e-4")
        assert _error(app) == ("refused: model 'III-sensors': run2.reference: expected 2 "
                               "numbers, got 1")
        await pilot.press("escape")
        await _edit_field(pilot, app, "run2.reference", "1e-4, 0")
        assert app.current_model.run2.reference == (1e-4, 0.0)
        r2 = app.screen.run_result["RUN2"]
        assert list(r2.reference) == [1e-4, 0.0]
        # k_r makes the DC gain one: y = C x has reached r by the last sample (10 s)
        C = np.array(app.current_model.C)
        assert np.allclose(r2.x[-1] @ C.T, [1e-4, 0.0], atol=1e-7)
        await _edit_field(pilot, app, "run2.reference", "")
        assert app.current_model.run2.reference is None


@aio
async def test_method_and_desired_form_are_edited_in_the_app():
    app = _app()
    async with _running(app, (120, 40)) as pilot:
        await _edit_field(pilot, app, "method", "robst")
        assert _error(app) == ("refused: model 'III': method: expected one of 'luenberger', "
                               "'ackermann', 'direct', 'modal', 'robust', 'output', 'lqr', got "
                               "'robst' (did you mean 'robust'?)")
        await pilot.press("escape")
        await _edit_field(pilot, app, "method", "ackermann")
        assert _error(app).startswith("refused: model 'III': method: ackermann: single input "
                                      "only")
        await pilot.press("escape")
        await _edit_field(pilot, app, "method", "robust")
        assert app.current_model.method == "robust"
        engine = run(_models()[2].with_values(method="robust"))
        assert np.array_equal(app.screen.run_result["GAIN"].K, engine["GAIN"].K)
        await _edit_field(pilot, app, "desired_form", "blocks")
        assert app.current_model.desired_form == "blocks"
        engine = run(_models()[2].with_values(method="robust", desired_form="blocks"))
        assert np.array_equal(app.screen.run_result["GAIN"].K, engine["GAIN"].K)


# -- keys at paste speed --------------------------------------------------------------------------

@aio
async def test_keys_typed_one_after_another_never_garble_an_edit():
    app = _app()
    async with _running(app) as pilot:
        await _burst(pilot, _keys_of("3⏎0.0004⏎3⏎0.0009⏎"))
        await pilot.pause()
        await _settle(app, pilot)
        assert app.current_model.rotor.clearance == 0.0009
        # …through both edits (it starts at 0.0009: the history shows the 0.0004 between)
        assert [m.rotor.clearance for m in app.undo_stack["III"]] == [0.0009, 0.0004]
        assert _error(app) == ""
        assert not app.screen.query_one(EditLine).active
        assert app.screen.run_result.model.rotor.clearance == 0.0009
        # a longer burst across rows and stages
        await _burst(pilot, _keys_of("3⏎0.0004⏎7⏎30⏎nn1⏎0.03⏎"))
        await _settle(app, pilot)
        m = app.current_model
        assert (m.rotor.clearance, m.rotor.mass, m.rotor.land_length) == (0.0004, 30, 0.03)
        assert app.screen.stage == "RUN1"
        assert app.screen.run_result.model == m


@aio
async def test_a_value_pasted_into_the_edit_line_is_the_value_edited():
    app = _app()
    async with _running(app) as pilot:
        await pilot.press("3", "enter")
        app.screen.query_one(EditLine).input.post_message(events.Paste("0.0004"))
        await pilot.pause()
        await pilot.press("enter")
        await _settle(app, pilot)
        assert app.current_model.rotor.clearance == 0.0004
        assert [m.rotor.clearance for m in app.undo_stack["III"]] == [0.0009]
        assert not app.screen.query_one(EditLine).active
