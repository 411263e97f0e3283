"""Pilot tests of issue 26 in the app: the MARGINS stage (its summary, table and the σ̄(S),
σ̄(T) figure), the palette's closed-loop sweep (computed in a worker, shown in its screen: the
same sentences as the analysis gives), and the export key (x: the python-control script in the
output folder, its numbers those of the run)."""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.analysis.sweep import closed_loop_sweep
from thesis1.model import load_models
from thesis1.present.sweep import closed_loop_lines
from thesis1.stages import run
from tests.thesis_data import MODELS_TOML
from tests.pilot_helpers import aio, settle, until

pytest.importorskip("textual")

from textual.widgets import Static  # noqa: E402

from thesis1.app.app import Thesis1App  # noqa: E402
from thesis1.app.inter_screen import InterScreen  # noqa: E402
from thesis1.app.stage_view import StageView  # noqa: E402
from thesis1.app.sweep_screen import SweepScreen, sweep_values_of  # noqa: E402


def _app(tmp_path, name="III") -> Thesis1App:
    return Thesis1App(str(MODELS_TOML), load_models(MODELS_TOML), model_name=name,
                      outdir=tmp_path / "out")


def _shown(app) -> str:
    view = app.screen.query_one(StageView)
    return "\n".join(str(w.content) for w in view.query(Static))


async def _palette(pilot, app, query: str) -> None:
    await pilot.press("ctrl+p")
    await pilot.pause()
    for c in query:
        await pilot.press(c)
    await pilot.pause(0.3)
    await pilot.press("enter")
    await pilot.pause()


@aio
async def test_the_margins_stage_shows_its_figures_and_plot(tmp_path):
    app = _app(tmp_path)
    async with app.run_test(size=(140, 50)) as pilot:
        await settle(app, pilot)
        assert "MARGINS" in app.screen.names
        app.screen.goto_stage("MARGINS")
        await settle(app, pilot)
        text = _shown(app)
        res = run(load_models(MODELS_TOML)[2])["MARGINS"]
        one = res.state_feedback.loop_at_a_time[0]
        assert "MARGINS: a gain change of 0.0014 % destabilises" in text
        assert f"{one.gain_margin:.7g}" in text and "1.000014" in text
        assert "ISO 14839-3 zone" in text and "97.7 dB" in text
        assert "σ̄(S)" in text and "σ̄(T)" in text and "ω (rad/s)" in text   # the figure
        assert "a gain change of 0.0014 %" in text                          # the finding


@aio
async def test_the_palette_sweeps_a_bearing_parameter_with_k_held(tmp_path):
    app = _app(tmp_path)
    async with app.run_test(size=(140, 50)) as pilot:
        await settle(app, pilot)
        await _palette(pilot, app, "closed-loop sweep: 6 RETAINER")
        await until(pilot, lambda: isinstance(app.screen, SweepScreen), 120,
                    "the sweep's screen")
        model = load_models(MODELS_TOML)[2]
        expected = closed_loop_sweep(model, "spring_stiffness",
                                     sweep_values_of(model, "spring_stiffness"))
        lo, hi = expected.stable_range
        assert round(lo) == 499993                    # the issue: unstable below 499,993 N/m
        for line in closed_loop_lines(expected):
            assert line in app.screen.text
        assert "closed loop A + B K" in app.screen.text          # the figure's panel
        await pilot.press("escape")
        await pilot.pause()
        assert isinstance(app.screen, InterScreen)


@aio
async def test_x_exports_the_design_as_a_script(tmp_path):
    app = _app(tmp_path)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(app, pilot)
        await pilot.press("x")
        path = tmp_path / "out" / "III-set1-design.py"
        await until(pilot, path.exists, 60, "the exported script")
        await settle(app, pilot)
        ns: dict = {}
        exec(compile(path.read_text(), str(path), "exec"), ns)
        np.testing.assert_array_equal(ns["K"], app.screen.run_result["GAIN"].K)
        await _palette(pilot, app, "export design: mat")
        mat = tmp_path / "out" / "III-set1-design.mat"
        await until(pilot, mat.exists, 60, "the exported .mat")
