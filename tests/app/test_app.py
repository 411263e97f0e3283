"""The terminal app, driven as a user drives it (Textual's Pilot): the INTER menu, the stages,
edits refused and accepted, the rows beyond INTER's fifteen, failures that stay visible, keys at
paste speed, the command palette, saving, writing, comparing, quitting.

Expected numbers come from the thesis (Table 4.1.1, the Fortran's labels) or are recomputed
here independently of thesis1.bearing (eq. 3.3, 3.4, 3.12 and eq. 4.2 by hand) or by the engine
on the model the edit should have produced, never copied from the app's own output.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import sys
import threading

import numpy as np
import pytest

from thesis1.model import bundled_models_path, load_models
from thesis1.stages import run, stage_names

from thesis_data import ECCENTRICITY, MASS, MODELS_TOML, SPRING, TABLE_4_1_1
from pilot_helpers import aio, copy_models as _copy, saved, settle as _settle, spy_toasts, toasts, until

pytest.importorskip("textual")

from textual import events  # noqa: E402
from textual.widgets import Footer, Input, Static  # noqa: E402

from thesis1.app.banner import Banner  # noqa: E402
from thesis1.findings import Stopped  # noqa: E402
from thesis1.present.findings import finding_text  # noqa: E402
from thesis1.app.confirm_quit import ConfirmQuit  # noqa: E402
from thesis1.app.edit_line import EditLine  # noqa: E402
from thesis1.app.inter import menu_rows  # noqa: E402
from thesis1.app.inter_menu import InterMenu, minimal_width, natural_width  # noqa: E402
from thesis1.app.main import InterScreen, Thesis1App, menu_width  # noqa: E402
from thesis1.app.save_dialog import SaveDialog  # noqa: E402
from thesis1.app.stage_bar import StageBar  # noqa: E402
from thesis1.app.stage_view import StageView  # noqa: E402
from thesis1.present.stage_sections import coe_verdict  # noqa: E402

# Subroutine INTER's prompts (Appendix III), 1–15, and Model III's values (Table 4.1.1, §4.1.1).
FORTRAN_LABELS = [
    "LAND LENGTH OF BEARING", "RADIUS OF JOURNAL BEARING",
    "CLEARANCE BETWEEN HOUSING AND JOURNAL BEARING", "ATTITUDE ANGLE IN COORDINATE SYSTEM",
    "STATIC ECCENTRICITY RATIO", "RETAINER SPRING STIFFNESS COEFFICIENT",
    "MASS PER LAND OF THE BEARING", "VISCOSITY OF OIL", "REAL PART OF DESIRED DOMINANT POLES",
    "IMAGINER PART OF DOMINANT POLES (+)", "THIRD REAL DESIRED POLE", "FOURTH REAL DESIRED POLE",
    "NUMERICAL OUTPUT", "GRAPHICAL OUTPUT", "PLOTTER OUTPUT",
]
MODEL_III_VALUES = ["0.024", "0.0016", "0.0009", "45", "0.6", "500000", "25", "0.103",
                    "-1", "0.5", "-1.25", "-1.5", "yes", "yes", "no"]


def hand_A(clearance: float, land=0.024, radius=0.0016, eta=0.103, phi=45.0,
           mass=MASS) -> np.ndarray:
    """A of eq. 4.2 for Model III's bearing with another clearance, by hand: the π-film
    coefficients of eq. 3.3/3.4 rotated by eq. 3.12 (φ in radians, as THESIS1 used it)."""
    e = ECCENTRICITY
    scale = math.pi * eta * radius * (land / clearance) ** 3
    crr = (1 + 2 * e * e) / (2 * (1 - e * e) ** 2.5) * scale
    crs = 2 * e / (math.pi * (1 - e * e) ** 2) * scale
    css = 1 / (2 * (1 - e * e) ** 1.5) * scale
    co, si = math.cos(phi), math.sin(phi)
    cxx = crr * co ** 2 + css * si ** 2 - 2 * crs * co * si
    cxy = crs * co ** 2 - crs * si ** 2 + (crr - css) * co * si
    cyy = css * co ** 2 + crr * si ** 2 + 2 * crs * co * si
    k = SPRING / mass
    return np.array([[0, 1, 0, 0], [-k, -cxx / mass, 0, -cxy / mass],
                     [0, 0, 0, 1], [0, -cxy / mass, -k, -cyy / mass]])


HAND_B = np.array([[0, 0], [1 / MASS, 0], [0, 0], [0, 1 / MASS]])


def _models():
    return load_models(MODELS_TOML)


def _app(models=None, path=MODELS_TOML, name="III", **kw) -> Thesis1App:
    models = models if models is not None else load_models(path)
    app = Thesis1App(str(path), models, model_name=name, **kw)
    spy_toasts(app)                     # toasts(app): what the app shows in toasts
    return app


@contextlib.asynccontextmanager
async def _running(app, size=(80, 24), **kw):
    """``app`` under Textual's pilot in a ``size`` terminal, its first computation shown."""
    async with app.run_test(size=size, **kw) as pilot:
        await _settle(app, pilot)
        yield pilot


def _text(app) -> str:
    """Everything the stage panel shows, as plain text."""
    view = app.screen.query_one(StageView)
    parts = []
    for w in view.query("*"):
        if hasattr(w, "lines") and hasattr(w, "matrix"):
            parts += w.lines(w.content_size.width)
        elif isinstance(w, Static):
            parts.append(str(w.render()))
    return "\n".join(parts)


def _row(app, key: str = "", field: str | None = None):
    menu = app.screen.query_one(InterMenu)
    return next(r for r in menu.rows if (r.key == key if field is None else r.field == field))


def _value_shown(app, key: str) -> str:
    return _row(app, key).value


def _error(app) -> str:
    return str(app.screen.query_one("#edit-error", Static).render())


async def _edit(pilot, app, number_keys: str, text: str) -> None:
    """Pick a parameter by its number, enter, type ``text``, enter — sent as one burst of
    keys (the app applies them in order; see test_keys_at_paste_speed_…)."""
    await _burst(pilot, list(number_keys) + ["enter"] + _keys_of(text) + ["enter"])
    await _settle(app, pilot)


async def _edit_field(pilot, app, field: str, text: str, kind: str | None = None) -> None:
    """Highlight the row of ``field`` with ↑/↓ as a user would, then edit it (an empty
    ``text``: the value deleted)."""
    menu = app.screen.query_one(InterMenu)
    target = next(i for i, r in enumerate(menu.rows)
                  if r.field == field and (kind is None or r.kind == kind))
    await pilot.press("1")
    downs = target - menu.row_index
    await _burst(pilot, ["down"] * downs + ["enter"] + (_keys_of(text) if text else ["backspace"])
           + ["enter"])
    await _settle(app, pilot)


async def _burst(pilot, keys: list) -> None:
    """Type ``keys`` one after the other, each handled before the next (as a person types;
    a paste arrives as one Paste event).  A key is a name ("down", "enter", "3") or a
    (name, character) pair as :func:`_keys_of` gives."""
    for key in keys:
        name = key[0] if isinstance(key, tuple) else key
        await pilot.press(name)


def _keys_of(text: str) -> list[tuple[str, str]]:
    """The keys of typing ``text`` (⏎ for enter), as (name, character)."""
    return [("enter", "\r") if c == "⏎" else (c, c) for c in text]


# -- the INTER menu -------------------------------------------------------------------------

@aio
async def test_menu_lists_the_fifteen_inter_parameters():
    app = _app()
    async with _running(app, (120, 40)):
        rows = app.screen.query_one(InterMenu).rows
        inter = rows[:15]
        assert [r.key for r in inter] == [str(i) for i in range(1, 16)]
        assert [r.label for r in inter] == FORTRAN_LABELS
        assert [r.value for r in inter] == MODEL_III_VALUES
        # the attitude angle carries the model's unit (THESIS1 used radians: Table 4.1.2)
        assert [r.unit for r in inter[:8]] == ["m", "m", "m", "rad", "-", "N/m", "kg", "N s/m²"]
        # then what THESIS1 fixed in its code: the method, DEIG's form, RUN1 and RUN2
        assert [r.field for r in rows[15:]] == [
            "method", "desired_form", "C", "states", "reference_frequency", "freq",
            "unbalance", "run1.dt", "run1.steps", "run1.x0", "run2.dt", "run2.steps", "run2.x0"]
        # THESIS1's defaults for a rotor, shown as such (§III: RUN1 30 × 0.01 s, RUN2
        # 5000 × 0.1 s, x0 = (c sin φ, 0, c cos φ, 0) and (c cos φ, 0, c sin φ, 0))
        by = {r.field: r for r in rows[15:]}
        assert by["run1.dt"].value == "0.01" and by["run1.dt"].default
        assert by["run1.steps"].value == "30" and by["run2.steps"].value == "5000"
        assert by["run2.dt"].value == "0.1"
        c, phi = 0.0009, 45.0
        assert by["run1.x0"].value == f"{c * math.sin(phi):.6g}, 0, {c * math.cos(phi):.6g}, 0"
        assert by["method"].value == "luenberger"
        menu = app.screen.query_one(InterMenu)
        assert menu.option_count == len(rows) + 1          # and the heading line


@aio
async def test_number_keys_select_a_parameter():
    app = _app()
    async with _running(app) as pilot:
        menu = app.screen.query_one(InterMenu)
        await pilot.press("3")
        assert menu.current_row.label.startswith("CLEARANCE")
        await pilot.press("1", "4")          # 1 then 4 within a second: parameter 14
        assert menu.current_row.key == "14"
        await pilot.press("down")
        assert menu.current_row.key == "15"
        await pilot.press("down")            # the heading line is skipped
        assert menu.current_row.field == "method"


@aio
async def test_second_pole_set_is_listed_as_a_list_and_recomputed():
    app = _app()
    async with _running(app, (120, 40)) as pilot:
        await pilot.press("right_square_bracket")
        await _settle(app, pilot)
        rows = app.screen.query_one(InterMenu).rows
        assert [r.key for r in rows][8:12] == ["9-12", "13", "14", "15"]
        assert rows[8].value == "-2, -3, -4, -5"
        r = app.screen.run_result
        assert r.pole_set == 2
        closed = np.sort_complex(np.linalg.eigvals(hand_A(0.0009) + HAND_B @ r["GAIN"].K))
        assert np.allclose(closed, [-5, -4, -3, -2], rtol=1e-9)


@aio
async def test_general_system_lists_its_matrices_instead_of_1_to_8():
    app = _app(name="double-integrator")
    async with _running(app) as pilot:
        rows = app.screen.query_one(InterMenu).rows
        assert [r.key for r in rows if r.key] == ["A", "B", "C", "9-12", "13", "14", "15"]
        assert rows[0].value == "[[0, 1], [0, 0]]"
        # the lecture: poles -1, -2 give K = [2, 3] in u = -K z, i.e. K = [-2, -3] here
        assert np.allclose(app.screen.run_result["GAIN"].K, [[-2, -3]], atol=1e-12)
        # edit A as a list of rows: an undamped oscillator
        await pilot.press("e")
        await pilot.pause()
        inp = app.screen.query_one("#edit-input", Input)
        assert inp.value == "[[0, 1], [0, 0]]"
        inp.value = "[[0, 1], [-4, 0]]"
        await pilot.press("enter")
        await _settle(app, pilot)
        assert app.current_model.A == ((0.0, 1.0), (-4.0, 0.0))
        # z'' = -4 z + u with poles -1, -2: u = -(2 - 4) z - 3 z', so K = [-(2-4), -3]
        assert np.allclose(app.screen.run_result["GAIN"].K, [[2, -3]], atol=1e-12)


# -- 80×24: the space shared, the words kept ---------------------------------------------------

def test_menu_width_leaves_the_stage_panel_what_the_menu_does_not_need():
    for model in _models()[:4]:                          # Table 4.1.1's four rotors
        rows = menu_rows(model)
        natural, minimal = natural_width(rows) + 2, minimal_width(rows) + 2
        assert minimal <= 31 < natural
        assert menu_width(80, natural, minimal) == 31        # 49 left for a 4×4 matrix
        assert menu_width(120, natural, minimal) == 120 - 72  # the panel gets 60 %
        assert menu_width(200, natural, minimal) == natural   # all the labels need, no more
        assert natural < 200 - 120
    # Model I's clearance 0.000126 m whole in 31 columns, with its label
    from thesis1.app.inter_menu import columns, row_prompt

    rows = menu_rows(_models()[0])
    kw, room, uw = columns(rows, 29)
    assert row_prompt(rows[2], kw, room, uw).plain == " 3 CLEARANCE  0.000126 m     "


@aio
async def test_menu_labels_keep_whole_words_and_units_at_80_and_120():
    for size, left in (((80, 24), 31), ((120, 40), 48), ((200, 60), None)):
        app = _app()
        async with _running(app, size):
            menu = app.screen.query_one(InterMenu)
            assert app.screen.query_one("#left").outer_size.width == (
                left or natural_width(menu.rows) + 2)
            view = app.screen.query_one(StageView)
            assert view.outer_size.width == size[0] - app.screen.query_one("#left").outer_size.width
            for i, row in enumerate(menu.rows):
                prompt = menu.get_option_at_index(menu.option_of_row(i)).prompt.plain
                assert any(f" {label} " in prompt or prompt.endswith(f" {label}")
                           for label in row.labels), (size, prompt)
                if row.shown_unit and not row.beyond_inter:
                    assert prompt.rstrip().endswith(row.shown_unit), (size, prompt)
                if not row.beyond_inter:                    # nothing cut: words and numbers
                    assert "…" not in prompt and f" {row.value} " in prompt, (size, prompt)
                if size[0] == 200:                          # wide: the Fortran's own words
                    assert f" {row.label} " in prompt, prompt


@aio
async def test_the_edit_prompt_keeps_its_words_and_unit_at_80():
    app = _app()
    async with _running(app) as pilot:
        await pilot.press("3", "enter")
        await pilot.pause()
        prompt = app.screen.query_one("#edit-prompt", Static)
        assert str(prompt.render()).startswith(
            "3-ENTER THE CLEARANCE BETWEEN HOUSING AND JOURNAL BEARING (m)")
        assert prompt.size.height >= 2                      # wrapped, not cut
        assert str(app.screen.query_one("#edit-unit", Static).render()) == "m"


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


# -- failures stay visible ----------------------------------------------------------------------

@aio
async def test_a_failed_check_marks_its_stage_and_stays_in_the_banner_until_the_next_run():
    app = _app()
    async with _running(app) as pilot:
        await _edit(pilot, app, "7", "1e-9")
        expected = run(_models()[2].with_values(mass=1e-9))
        assert expected["COE"].status == "failed"          # the engine's own verdict
        bar = app.screen.query_one(StageBar)
        assert bar.problems["COE"] == "failed"
        assert "COE✗" in bar.render().plain
        banner = app.screen.query_one(Banner)
        assert banner.display and banner.has_class("-failed")
        assert banner.problems[0].stage == "COE"
        assert banner.problems[0].text == f"COE: {coe_verdict(expected['COE'])}"
        for key in ("n", "n", "p", "right"):               # reading other stages: it stays
            await pilot.press(key)
            await pilot.pause()
            assert banner.display and bar.problems["COE"] == "failed"
        # no toast carries the verdict: it is in the banner and the stage bar
        assert not any(coe_verdict(expected["COE"]) in m for m in toasts(app))
        # a click on the line shows COE
        await pilot.click(Banner, offset=(3, 0))
        await pilot.pause()
        assert app.screen.stage == "COE"
        # the next run clears it
        await _edit(pilot, app, "7", "25")
        assert "COE" not in bar.problems
        assert all(p.stage != "COE" for p in banner.problems)


@aio
async def test_an_overflowing_response_marks_run1_as_a_warning(tmp_path):
    src = tmp_path / "unstable.toml"
    src.write_text('[[model]]\nname = "unstable"\nA = [[0, 1], [400, 0]]\nB = [[0], [1]]\n'
                   'poles = [-1, -2]\nrun1 = { dt = 1.0, steps = 1000 }\n')
    app = _app(path=src, name="unstable")
    async with _running(app, (100, 30)) as pilot:
        banner = app.screen.query_one(Banner)
        # the engine's own warning, naming the unstable pole +√400 = 20 of A
        warning = run(load_models(src)[0])["RUN1"].warnings[0]
        assert (warning.code, warning["unstable"]) == ("overflow", (20 + 0j,))
        run1 = [p for p in banner.problems if p.stage == "RUN1"]
        assert [p.text for p in run1] == [finding_text(warning, with_stage=True)]
        assert app.screen.query_one(StageBar).problems["RUN1"] == "warning"
        await pilot.press("n", "n")
        await pilot.pause()
        assert "*** WARNING ***" in _text(app)


@aio
async def test_an_engine_error_marks_its_stage_and_is_shown_in_the_panel(monkeypatch):
    import thesis1.app.engine as main

    def stopped(model, pole_set=1):
        r = run(model, pole_set, until="TMAT")
        return dataclasses.replace(r, error=Stopped("ATRA", "linear-algebra",
                                                    {"reason": "B̂ is singular"}))

    monkeypatch.setattr(main, "run_stages", stopped)
    app = _app()
    async with _running(app, (100, 30)) as pilot:
        banner = app.screen.query_one(Banner)
        assert banner.problems[0].stage == "ATRA"
        assert banner.problems[0].text == "ATRA: B̂ is singular"
        app.screen.goto_stage("ATRA")
        await pilot.pause()
        assert "ATRA: B̂ is singular" in _text(app)
        assert app.screen.query_one(StageBar).failed == "ATRA"


@aio
async def test_an_engine_exception_never_crashes_the_app(monkeypatch):
    import thesis1.app.engine as main

    def broken(model, pole_set=1):
        raise FloatingPointError("overflow in propagate")

    monkeypatch.setattr(main, "run_stages", broken)
    app = _app()
    async with _running(app):
        assert app.is_running
        assert "FloatingPointError: overflow in propagate" in toasts(app)
        assert app.screen.query_one(Banner).problems[0].text == (
            "engine error: FloatingPointError: overflow in propagate")


@aio
async def test_the_engine_runs_in_a_worker_thread(monkeypatch):
    import thesis1.app.engine as main

    threads = []

    def recorded(model, pole_set=1):
        threads.append(threading.current_thread())
        return run(model, pole_set)

    monkeypatch.setattr(main, "run_stages", recorded)
    app = _app()
    async with _running(app) as pilot:
        await _edit(pilot, app, "3", "0.0004")
        assert len(threads) == 2
        assert all(t is not threading.main_thread() for t in threads)
        assert app.screen.run_result.model.rotor.clearance == 0.0004


@aio
async def test_toasts_stay_over_the_menu_and_routine_ones_merge(tmp_path):
    models = [m.with_values(run2={"steps": 300}) if m.name == "III" else m for m in _models()]
    app = _app(models, outdir=tmp_path / "out")
    async with _running(app, notifications=True) as pilot:
        app.screen.goto_stage("GAIN")
        for _ in range(3):
            await pilot.press("w")
            await _settle(app, pilot)
        wrote = [m for m in toasts(app) if "wrote" in m]
        assert len(wrote) == 1                               # merged, counted
        assert wrote[0].endswith("(×3)")
        app.notice("a refusal of some length, as a save that failed would give it",
                   severity="error")
        await until(pilot, lambda: all(t.region.width for t in app.screen.query("Toast")),
                    what="the toasts' layout")
        left = app.screen.query_one("#left").region
        placed = list(app.screen.query("Toast"))
        assert placed
        for toast in placed:
            assert toast.region.right <= left.right, toast.region
        panel = app.screen.query_one(StageView).region
        assert all(not toast.region.overlaps(panel) for toast in placed)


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


# -- the command palette, help, dialogs -------------------------------------------------------------

async def _palette(pilot, app, query: str) -> None:
    await pilot.press("ctrl+p")
    await pilot.pause()
    await _burst(pilot, _keys_of(query))          # to the palette's input, in order
    await pilot.pause(0.3)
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


# -- w and plotter output -----------------------------------------------------------------------

def _run_files() -> list[str]:
    """The traces and, in every kind plotter output writes (svg and png with matplotlib), the
    plots of Model III's first pole set."""
    from thesis1.present.figures import figure_kinds

    return sorted(f"III-set1-run{k}.{kind}" for k in (1, 2) for kind in ("csv",) + figure_kinds())


RUN_FILES = set(_run_files())


def _latest(out):
    """The set ``out/latest`` names."""
    return out / (out / "latest").read_text().strip()


@aio
async def test_w_writes_the_report_traces_and_plots_and_says_where(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    models = [m.with_values(run2={"steps": 300}) if m.name == "III" else m for m in _models()]
    app = _app(models, outdir="out")
    async with _running(app, (100, 30)) as pilot:
        assert _value_shown(app, "15") == "no"
        await pilot.press("w")
        await _settle(app, pilot)
        folder = _latest(tmp_path / "out")
        written = sorted(p.name for p in folder.iterdir() if not p.name.startswith("."))
        assert RUN_FILES <= set(written)                                 # plots included
        assert {"thesis1-report.txt", "thesis1-results.json"} <= set(written)
        note = next(m for m in toasts(app) if "wrote" in m)
        assert note.endswith("to ./out/")
        assert note.startswith(f"wrote {len(written)} files")
    rows = (folder / "III-set1-run1.csv").read_text().splitlines()
    assert rows[0] == "t,x (m),x' (m/s),y (m),y' (m/s)"
    assert len(rows) == 1 + 31            # THESIS1's RUN1: 30 steps of 0.01 s
    assert len((folder / "III-set1-run2.csv").read_text().splitlines()) == 1 + 301


@aio
async def test_switch_15_writes_plots_traces_and_report(tmp_path):
    # 300 RUN2 steps instead of THESIS1's 5000: plotext takes half a minute over those
    models = [m.with_values(run2={"steps": 300}) if m.name == "III" else m for m in _models()]
    app = _app(models, outdir=tmp_path / "out")
    async with _running(app, (100, 30)) as pilot:
        await pilot.press("1", "5", "enter")
        await _settle(app, pilot)
        assert _value_shown(app, "15") == "yes"
    names = sorted(p.name for p in _latest(tmp_path / "out").iterdir())
    assert RUN_FILES <= set(names)
    report = (_latest(tmp_path / "out") / "thesis1-report.txt").read_text()
    assert " 3-CLEARANCE BETWEEN HOUSING AND JOURNAL BEARING : 0.0009 m" in report
    assert " 15-PLOTTER OUTPUT : yes" in report             # the run written is the edited one


@aio
async def test_each_w_writes_one_consistent_set(tmp_path):
    models = [m.with_values(run2={"steps": 300}) for m in _models()]
    app = _app(models, outdir=tmp_path / "out", name="I")
    async with _running(app, (100, 30)) as pilot:
        await pilot.press("w")
        await _settle(app, pilot)
        first = _latest(tmp_path / "out")
        assert (first / "I-set1-run1.csv").exists()
        app.screen.open_model("III")
        await _settle(app, pilot)
        await pilot.press("w")
        await _settle(app, pilot)
    assert _latest(tmp_path / "out") != first and (first / "I-set1-run1.csv").exists()
    names = {p.name for p in _latest(tmp_path / "out").iterdir() if not p.name.startswith(".")}
    assert not any(n.startswith("I-") for n in names)       # model I's files: its own set
    assert RUN_FILES <= names
    report = (_latest(tmp_path / "out") / "thesis1-report.txt").read_text()
    assert " 3-CLEARANCE BETWEEN HOUSING AND JOURNAL BEARING : 0.0009 m" in report   # III
    assert "0.000126" not in report                                                  # not I


# -- the comparison ----------------------------------------------------------------------------

@aio
async def test_a_comparison_that_fails_says_why_and_the_app_stays(monkeypatch):
    from thesis1.app import main as app_main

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
