"""Failures stay visible in the app (Textual's Pilot): a failed check in the banner and the stage
bar until the next run, an overflowing response, an engine error or exception (the app stays up,
the engine in a worker thread), toasts kept over the menu and merged.

Expected numbers come from the thesis (Table 4.1.1, the Fortran's labels) or are recomputed
here independently of thesis1.bearing (eq. 3.3, 3.4, 3.12 and eq. 4.2 by hand) or by the engine
on the model the edit should have produced, never copied from the app's own output.
"""

from __future__ import annotations

import dataclasses
import threading

import pytest

from thesis1.model import load_models
from thesis1.stages import run

from tests.pilot_helpers import aio, settle as _settle, toasts, until

pytest.importorskip("textual")

from tests.app.app_helpers import (  # noqa: E402
    edit as _edit, new_app as _app, panel_text as _text,
    running as _running, thesis_models as _models)
from thesis1.app.banner import Banner  # noqa: E402
from thesis1.findings import Stopped  # noqa: E402
from thesis1.present.findings import finding_text  # noqa: E402
from thesis1.app.stage_bar import StageBar  # noqa: E402
from thesis1.app.stage_view import StageView  # noqa: E402
from thesis1.present.stage_sections import coe_verdict  # noqa: E402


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
