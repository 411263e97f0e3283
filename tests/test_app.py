"""The terminal app, driven as a user drives it (Textual's Pilot): the INTER menu, the stages,
edits refused and accepted, saving, quitting.

Expected numbers come from the thesis (Table 4.1.1, the Fortran's labels) or are recomputed
here independently of thesis1.bearing (eq. 3.3, 3.4, 3.12 and eq. 4.2 by hand), never copied
from the app's own output.
"""

from __future__ import annotations

import asyncio
import dataclasses
import functools
import math
import shutil
import sys
import types

import numpy as np
import pytest

from thesis1.models import load_models
from thesis1.stages import STAGE_NAMES, run

from thesis_data import ECCENTRICITY, MASS, MODELS_TOML, SPRING, TABLE_4_1_1

pytest.importorskip("textual")

from textual.widgets import Input, Static  # noqa: E402

from thesis1.app.confirm_quit import ConfirmQuit  # noqa: E402
from thesis1.present.format import eng  # noqa: E402
from thesis1.app.inter_menu import InterMenu  # noqa: E402
from thesis1.app.main import InterScreen, Thesis1App  # noqa: E402
from thesis1.app.save_dialog import SaveDialog  # noqa: E402
from thesis1.app.stage_bar import StageBar  # noqa: E402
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


def aio(test):
    """Run an async test in its own event loop (no pytest-asyncio needed)."""
    @functools.wraps(test)
    def wrapper(*args, **kwargs):
        return asyncio.run(test(*args, **kwargs))
    return wrapper


def hand_A(clearance: float, land=0.024, radius=0.0016, eta=0.103, phi=45.0) -> np.ndarray:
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
    k = SPRING / MASS
    return np.array([[0, 1, 0, 0], [-k, -cxx / MASS, 0, -cxy / MASS],
                     [0, 0, 0, 1], [0, -cxy / MASS, -k, -cyy / MASS]])


HAND_B = np.array([[0, 0], [1 / MASS, 0], [0, 0], [0, 1 / MASS]])


def _app(models=None, path=MODELS_TOML, name="III", **kw) -> Thesis1App:
    models = models if models is not None else load_models(path)
    return Thesis1App(str(path), models, model_name=name, **kw)


async def _settle(app, pilot) -> None:
    await app.workers.wait_for_complete()
    await pilot.pause()
    await app.workers.wait_for_complete()
    await pilot.pause()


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


def _value_shown(app, key: str) -> str:
    menu = app.screen.query_one(InterMenu)
    return next(r.value for r in menu.rows if r.key == key)


async def _edit(pilot, app, number_keys: str, text: str) -> None:
    for k in number_keys:
        await pilot.press(k)
    await pilot.press("enter")
    await pilot.pause()
    inp = app.screen.query_one("#edit-input", Input)
    assert inp.has_focus
    await pilot.press(*text)            # the old value is selected: typing replaces it
    await pilot.press("enter")
    await _settle(app, pilot)


# -- the INTER menu -------------------------------------------------------------------------

@aio
async def test_menu_lists_the_fifteen_inter_parameters():
    app = _app()
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(app, pilot)
        rows = app.screen.query_one(InterMenu).rows
        assert [r.key for r in rows] == [str(i) for i in range(1, 16)]
        assert [r.label for r in rows] == FORTRAN_LABELS
        assert [r.value for r in rows] == MODEL_III_VALUES
        # the attitude angle carries the model's unit (THESIS1 used radians: Table 4.1.2)
        assert [r.unit for r in rows[:8]] == ["m", "m", "m", "rad", "-", "N/m", "kg", "N s/m²"]
        assert app.screen.query_one(InterMenu).option_count == 15


@aio
async def test_number_keys_select_a_parameter():
    app = _app()
    async with app.run_test(size=(80, 24)) as pilot:
        await _settle(app, pilot)
        menu = app.screen.query_one(InterMenu)
        await pilot.press("3")
        assert menu.current_row.label.startswith("CLEARANCE")
        await pilot.press("1", "4")          # 1 then 4 within a second: parameter 14
        assert menu.current_row.key == "14"
        await pilot.press("down")
        assert menu.current_row.key == "15"


@aio
async def test_second_pole_set_is_listed_as_a_list_and_recomputed():
    app = _app()
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(app, pilot)
        await pilot.press("right_square_bracket")
        await _settle(app, pilot)
        rows = app.screen.query_one(InterMenu).rows
        assert [r.key for r in rows][8:] == ["9-12", "13", "14", "15"]
        assert rows[8].value == "-2, -3, -4, -5"
        r = app.screen.run_result
        assert r.pole_set == 2
        closed = np.sort_complex(np.linalg.eigvals(hand_A(0.0009) + HAND_B @ r["GAIN"].K))
        assert np.allclose(closed, [-5, -4, -3, -2], rtol=1e-9)


@aio
async def test_general_system_lists_its_matrices_instead_of_1_to_8():
    app = _app(name="double-integrator")
    async with app.run_test(size=(80, 24)) as pilot:
        await _settle(app, pilot)
        rows = app.screen.query_one(InterMenu).rows
        assert [r.key for r in rows] == ["A", "B", "C", "9-12", "13", "14", "15"]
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


# -- the stages -------------------------------------------------------------------------------

HEADINGS = {"ABMAT": "DYNAMIC MATRIX", "EIGEN": "EIGEN SOLUTION",
            "RUN1": "OPEN LOOP STATES OF SYSTEM",
            "COM": "SELECTED CONTROLLABILITY MATRIX", "TMAT": "T-MATRIX",
            "ATRA": "A-TFORMED MATRIX (A*T*AINV)",
            "SEIG": "COEFF. OF CHARACTERISTIC MATRIX(SYSTEM)", "DEIG": "DESIRED MATRIX",
            "GAIN": "TRANSFORMED GAIN MATRIX", "COE": "CLOSED LOOP MATRIX AFTER FEEDBACK(A+BK)",
            "RUN2": "CLOSED LOOP STATES AFTER STATE FEEDBACK"}


@aio
async def test_n_and_p_walk_all_eleven_stages():
    app = _app()
    async with app.run_test(size=(100, 30)) as pilot:
        await _settle(app, pilot)
        bar = app.screen.query_one(StageBar)
        seen = [bar.current]
        for _ in range(10):
            await pilot.press("n")
            await pilot.pause()
            seen.append(bar.current)
            assert f"*** {HEADINGS[bar.current]} ***" in _text(app)
        assert seen == list(STAGE_NAMES) == list(HEADINGS)
        for name in reversed(STAGE_NAMES[:-1]):
            await pilot.press("p")
            await pilot.pause()
            assert bar.current == name
        await pilot.press("left")            # ← before ABMAT goes round to RUN2
        assert bar.current == "RUN2"
        await pilot.press("right")
        assert bar.current == "ABMAT"


@aio
async def test_eigen_shows_the_modes_and_coe_its_verdict():
    app = _app()
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(app, pilot)
        await pilot.press("n")
        await pilot.pause()
        text = _text(app)
        # Table 4.1.3, Model III: -0.109 ± 141.421j and -0.597 ± 141.420j
        assert "-0.109197" in text and "141.421314" in text and "-0.597894" in text
        assert "ωn rad/s" in text and "ts 2% s" in text
        # 2 % settling of the slow x mode: 4/0.109197 = 36.63 s
        assert "36.63" in text
        for _ in range(8):
            await pilot.press("n")
        await pilot.pause()
        verdict = app.screen.query_one(".verdict", Static)
        assert verdict.has_class("-ok")
        assert str(verdict.render()).startswith(
            "closed-loop eigenvalues match the desired ones (")


@aio
async def test_run_stages_draw_plotext_panels():
    from thesis1.app.trace_plot import TracePlot

    app = _app()
    async with app.run_test(size=(100, 40)) as pilot:
        await _settle(app, pilot)
        await pilot.press("n", "n")
        await pilot.pause()
        plots = list(app.screen.query(TracePlot))
        assert [p.panel for p in plots] == ["displacement", "velocity"]
        await pilot.press("p", "p", "p")     # RUN2: also the control effort
        await pilot.pause()
        plots = list(app.screen.query(TracePlot))
        assert [p.panel for p in plots] == ["displacement", "velocity", "effort"]


# -- edits -----------------------------------------------------------------------------------

@aio
async def test_editing_the_clearance_recomputes_eigen_and_gain():
    app = _app()
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(app, pilot)
        for _ in range(8):
            await pilot.press("n")           # read GAIN while editing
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
        assert not np.allclose(np.sort_complex(r["EIGEN"].eigenvalues),
                               np.sort_complex(before["EIGEN"].eigenvalues), rtol=1e-3)
        # GAIN: K places the desired poles on the hand-built A and B
        K = r["GAIN"].K
        closed = np.linalg.eigvals(A + HAND_B @ K)
        desired = [complex(-1, 0.5), complex(-1, -0.5), -1.25, -1.5]
        assert np.allclose(np.sort_complex(closed), np.sort_complex(desired), rtol=1e-8)
        # … and is what the engine gives for that value, as shown on screen
        engine = run(load_models(MODELS_TOML)[2].with_values(clearance=0.0004))
        assert np.array_equal(K, engine["GAIN"].K)
        assert np.array_equal(r["EIGEN"].eigenvalues, engine["EIGEN"].eigenvalues)
        text = _text(app)
        view = app.screen.query_one(StageView)
        from thesis1.app.matrix_view import MatrixView
        from thesis1.present.format import fit_decimals

        # one precision for the panel: the most decimals with which all three matrices fit
        width = view.query(MatrixView).first().content_size.width
        matrices = [s.value for s in r["GAIN"].sections() if s.kind == "matrix"]
        d = fit_decimals(matrices, width)
        assert d == min(fit_decimals(m, width) for m in matrices)
        for v in K.ravel():
            assert eng(v, d) in text
        await pilot.press("p", "p", "p", "p", "p", "p", "p")
        await pilot.pause()
        assert app.screen.stage == "EIGEN"
        re = f"{np.real(engine['EIGEN'].eigenvalues[0]):.6f}"
        assert re in _text(app)


@aio
async def test_a_bad_value_is_refused_in_place_and_the_old_one_kept():
    app = _app()
    async with app.run_test(size=(80, 24)) as pilot:
        await _settle(app, pilot)
        before = app.screen.run_result
        await _edit(pilot, app, "3", "-1")
        error = app.screen.query_one("#edit-error", Static)
        assert str(error.render()) == "refused: model 'III': clearance: must be positive, got -1.0"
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
        assert str(app.screen.query_one("#edit-error", Static).render()) == (
            "refused: model 'III': viscosity: expected a number, got the string 'oil'")
        await pilot.press("escape")
        # an imaginary part must be given with its + sign, as INTER asked
        await _edit(pilot, app, "10", "-0.5")
        assert "give it with the + sign" in str(app.screen.query_one("#edit-error",
                                                                     Static).render())


@aio
async def test_switch_13_hides_the_matrices_and_14_the_plots():
    from thesis1.app.trace_plot import TracePlot

    app = _app()
    async with app.run_test(size=(100, 30)) as pilot:
        await _settle(app, pilot)
        assert "*** DYNAMIC MATRIX ***" in _text(app)
        await pilot.press("1", "3", "enter")
        await pilot.pause()
        assert _value_shown(app, "13") == "no"
        text = _text(app)
        assert "DYNAMIC MATRIX" not in text
        assert text.startswith("ABMAT: A is 4×4, B is 4×2")
        await pilot.press("n", "n")
        await pilot.pause()
        assert len(app.screen.query(TracePlot)) == 2
        await pilot.press("1", "4", "enter")
        await pilot.pause()
        assert len(app.screen.query(TracePlot)) == 0


@aio
async def test_switch_15_writes_plots_traces_and_report(tmp_path):
    # 300 RUN2 steps instead of THESIS1's 5000: plotext takes half a minute over those
    models = [m.with_values(run2={"steps": 300}) if m.name == "III" else m
              for m in load_models(MODELS_TOML)]
    app = _app(models, outdir=tmp_path / "out")
    async with app.run_test(size=(100, 30)) as pilot:
        await _settle(app, pilot)
        await pilot.press("1", "5", "enter")
        await _settle(app, pilot)
        assert _value_shown(app, "15") == "yes"
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert names == [".thesis1-manifest.json",
                     "III-set1-run1.csv", "III-set1-run1.html", "III-set1-run1.txt",
                     "III-set1-run2.csv", "III-set1-run2.html", "III-set1-run2.txt",
                     "thesis1-report.txt", "thesis1-results.json"]
    rows = (tmp_path / "out" / "III-set1-run1.csv").read_text().splitlines()
    assert rows[0] == "t,x (m),x' (m/s),y (m),y' (m/s)"
    assert len(rows) == 1 + 31            # THESIS1's RUN1: 30 steps of 0.01 s
    assert len((tmp_path / "out" / "III-set1-run2.csv").read_text().splitlines()) == 1 + 301
    report = (tmp_path / "out" / "thesis1-report.txt").read_text()
    assert " 3-CLEARANCE BETWEEN HOUSING AND JOURNAL BEARING : 0.0009 m" in report


# -- save and quit ----------------------------------------------------------------------------

@aio
async def test_s_writes_a_toml_that_loads_back_to_the_same_parameters(tmp_path):
    src = tmp_path / "models.toml"
    shutil.copy(MODELS_TOML, src)
    app = _app(path=src, name="I")
    async with app.run_test(size=(100, 30)) as pilot:
        await _settle(app, pilot)
        await _edit(pilot, app, "3", "0.0004")
        await _edit(pilot, app, "11", "-2.5")
        edited = app.current_model
        await pilot.press("s")
        await pilot.pause()
        assert isinstance(app.screen, SaveDialog)
        app.screen.query_one("#save-path", Input).value = str(src)
        await pilot.press("enter")
        await pilot.pause()
        assert not app.edited_names()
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
async def test_save_to_a_new_file_keeps_the_original(tmp_path):
    src = tmp_path / "models.toml"
    shutil.copy(MODELS_TOML, src)
    target = tmp_path / "edited.toml"
    app = _app(path=src)
    async with app.run_test(size=(100, 30)) as pilot:
        await _settle(app, pilot)
        await _edit(pilot, app, "7", "30")
        await pilot.press("s")
        await pilot.pause()
        app.screen.query_one("#save-path", Input).value = str(target)
        await pilot.press("enter")
        await pilot.pause()
        assert app.path == str(target)
    assert src.read_text() == MODELS_TOML.read_text()
    assert {m.name: m for m in load_models(target)}["III"].rotor.mass == 30.0


@aio
async def test_q_with_unsaved_edits_asks_first():
    app = _app()
    async with app.run_test(size=(80, 24)) as pilot:
        await _settle(app, pilot)
        await _edit(pilot, app, "5", "0.5")
        await pilot.press("q")
        await pilot.pause()
        assert isinstance(app.screen, ConfirmQuit)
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
    async with app.run_test(size=(80, 24)) as pilot:
        await _settle(app, pilot)
        await pilot.press("q")
        await pilot.pause()
        assert not app.is_running


# -- errors and the comparison ----------------------------------------------------------------

@aio
async def test_an_engine_error_is_notified_and_shown_in_the_panel(monkeypatch):
    import thesis1.app.main as main

    def stopped(model, pole_set=1):
        r = run(model, pole_set, until="TMAT")
        return dataclasses.replace(r, error="ATRA: B̂ is singular")

    monkeypatch.setattr(main, "run_stages", stopped)
    app = _app()
    async with app.run_test(size=(100, 30)) as pilot:
        await _settle(app, pilot)
        assert any("ATRA: B̂ is singular" in n.message for n in app._notifications)
        for _ in range(5):
            await pilot.press("n")
        await pilot.pause()
        assert app.screen.stage == "ATRA"
        assert "ATRA was not reached.\nATRA: B̂ is singular" in _text(app)
        assert app.screen.query_one(StageBar).failed == "ATRA"


@aio
async def test_an_engine_exception_never_crashes_the_app(monkeypatch):
    import thesis1.app.main as main

    def broken(model, pole_set=1):
        raise FloatingPointError("overflow in propagate")

    monkeypatch.setattr(main, "run_stages", broken)
    app = _app()
    async with app.run_test(size=(80, 24)) as pilot:
        await _settle(app, pilot)
        assert app.is_running
        assert any(n.message == "FloatingPointError: overflow in propagate"
                   for n in app._notifications)


@aio
async def test_an_overflowing_response_is_a_warning_not_a_crash(tmp_path):
    src = tmp_path / "unstable.toml"
    src.write_text('[[model]]\nname = "unstable"\nA = [[0, 1], [400, 0]]\nB = [[0], [1]]\n'
                   'poles = [-1, -2]\nrun1 = { dt = 1.0, steps = 1000 }\n')
    app = _app(path=src, name="unstable")
    async with app.run_test(size=(100, 30)) as pilot:
        await _settle(app, pilot)
        msgs = [n.message for n in app._notifications]
        # e^{20 t} passes the float range (1.8e308) after t = 709.8/20 = 35.5 s: at t = 36 s
        assert any(m.startswith("RUN1: the response overflows at t = ") for m in msgs)
        await pilot.press("n", "n")
        await pilot.pause()
        assert "*** WARNING ***" in _text(app)


@aio
async def test_compare_key_without_the_methods_module(monkeypatch):
    monkeypatch.setitem(sys.modules, "thesis1.analysis.compare", None)   # not importable
    app = _app()
    async with app.run_test(size=(80, 24)) as pilot:
        await _settle(app, pilot)
        await pilot.press("c")
        await _settle(app, pilot)
        assert any(n.message == "method comparison is not available"
                   for n in app._notifications)


@aio
async def test_compare_key_shows_the_comparison_text(monkeypatch):
    from thesis1.app.compare_screen import CompareScreen

    calls = []

    class Comparison:
        def to_text(self):
            return "method      ‖K‖\nluenberger  1.0"

    fake = types.ModuleType("thesis1.analysis.compare")
    fake.compare = lambda model, pole_set: calls.append((model.name, pole_set)) or Comparison()
    monkeypatch.setitem(sys.modules, "thesis1.placement", types.ModuleType("thesis1.placement"))
    monkeypatch.setitem(sys.modules, "thesis1.analysis.compare", fake)
    present = types.ModuleType("thesis1.present.compare")      # the app's presenter of it
    present.comparison_text = lambda comparison: comparison.to_text()
    monkeypatch.setitem(sys.modules, "thesis1.present.compare", present)
    app = _app()
    async with app.run_test(size=(80, 24)) as pilot:
        await _settle(app, pilot)
        await pilot.press("c")
        await _settle(app, pilot)
        assert isinstance(app.screen, CompareScreen)
        assert calls == [("III", 1)]
        assert "luenberger  1.0" in app.screen.text
        await pilot.press("escape")
        assert isinstance(app.screen, InterScreen)


@aio
async def test_help_lists_the_keys():
    from thesis1.app.help_screen import HelpScreen

    app = _app()
    async with app.run_test(size=(80, 24)) as pilot:
        await _settle(app, pilot)
        await pilot.press("question_mark")
        await pilot.pause()
        assert isinstance(app.screen, HelpScreen)
        keys = [k for k, _ in app.screen.keys]
        for k in ("n  →", "p  ←", "r", "enter  e", "m", "s", "w", "c", "?", "q"):
            assert k in keys
        await pilot.press("escape")
        assert isinstance(app.screen, InterScreen)


@aio
async def test_m_picks_another_model_and_keeps_the_stage():
    app = _app()
    async with app.run_test(size=(100, 30)) as pilot:
        await _settle(app, pilot)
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
