"""The INTER menu as the app shows it (Textual's Pilot): the fifteen parameters with the
Fortran's prompts and Model III's values, the rows beyond them, number keys, a general system's
matrices, and at 80×24 the space shared with the stage panel with whole words and units kept.

Expected numbers come from the thesis (Table 4.1.1, the Fortran's labels) or are recomputed
here independently of thesis1.bearing (eq. 3.3, 3.4, 3.12 and eq. 4.2 by hand) or by the engine
on the model the edit should have produced, never copied from the app's own output.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.pilot_helpers import aio, settle as _settle

pytest.importorskip("textual")

from textual.widgets import Input, Static  # noqa: E402

from tests.app.app_helpers import (  # noqa: E402
    HAND_B, hand_A, new_app as _app, running as _running, thesis_models as _models)
from thesis1.app.menu_rows import menu_rows  # noqa: E402
from thesis1.app.inter_menu import InterMenu, minimal_width, natural_width  # noqa: E402
from thesis1.app.inter_screen import menu_width  # noqa: E402
from thesis1.app.stage_view import StageView  # noqa: E402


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
