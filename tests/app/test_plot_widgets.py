"""The app's plot widgets (thesis1.app.figure_plot, trace_plot, splane_plot): plotext figures
built in a thread worker — keys are handled while one is being built — kept by size and
window, and the legend's unit first so it shows at 80 columns."""

from __future__ import annotations

import asyncio
import threading

import pytest
from rich.text import Text

from tests.pilot_helpers import aio, workers_done
from thesis1.present.results import sections
from thesis1 import run
from thesis1.present import plots


def _demo_app(response):
    from textual.app import App

    from thesis1.app.trace_plot import TIME_BINDINGS, TimeAxisKeys, TracePlot

    class Demo(TimeAxisKeys, App):
        BINDINGS = TIME_BINDINGS

        def compose(self):
            names = plots.panels(response)
            for i, name in enumerate(names):
                yield TracePlot(response, name, "RUN2 closed-loop response" if i == 0
                                else None, share=len(names))

    return Demo()


async def _built(app, pilot) -> None:
    """Every figure asked for is built and shown (a build starts after the next refresh)."""
    for _ in range(2):
        await pilot.pause()
        await workers_done(app)
        await pilot.pause()


@aio
async def test_each_trace_has_its_own_marker_named_in_the_legend(models):
    """Issue 23 §5: x and y (red, green) told apart without colour — trace k drawn with the
    batch text's marker k, the legend naming each trace beside its marker."""
    from thesis1.app.trace_plot import TracePlot

    resp = run(models["III"])["RUN2"]
    app = _demo_app(resp)
    async with app.run_test(size=(100, 40)) as pilot:
        await _built(app, pilot)
        first = app.query(TracePlot).first()
        legend = Text.from_markup(first.border_title).plain
        rows, _, _ = plots.panel_traces(resp, "displacement")
        samples = [plots.LEGEND_SAMPLE[plots.MONO_MARKERS[k]] for k in range(len(rows))]
        assert len(rows) == 2 and len(set(samples)) == 2
        for tr, sample in zip(rows, samples):
            assert f"{sample} {tr.label}" in legend
        drawn = "".join(first.render_line(y).text for y in range(first.size.height))
        assert plots.MONO_MARKERS[1] in drawn          # the second trace's own glyph
        assert any("\u2800" < c <= "\u28ff" for c in drawn)   # the first trace's braille


@aio
async def test_a_panel_shows_the_figure_plotext_draws_for_its_size(models):
    from thesis1.app.trace_plot import TracePlot

    resp = run(models["III"])["RUN2"]
    app = _demo_app(resp)
    async with app.run_test(size=(100, 40)) as pilot:
        await _built(app, pilot)
        first = app.query(TracePlot).first()
        w, h = first.size
        shown = [first.render_line(y).text for y in range(h)]
        expected = plots.uncolorize(plots.figure_text(
            lambda f: plots.draw_panel(f, resp, "displacement", width=w, height=h,
                                       window=first.shown_window, xlabel=False, mono=True),
            w, h))
        assert [line.rstrip() for line in shown] == \
            [line.rstrip() for line in expected.split("\n")[:h]]
        assert all(first.render_line(y).cell_length == w for y in range(h))


@aio
async def test_figures_are_built_once_per_size_and_window_and_kept(models):
    from thesis1.app.trace_plot import TracePlot

    resp = run(models["III"])["RUN2"]
    app = _demo_app(resp)
    async with app.run_test(size=(100, 40)) as pilot:
        await _built(app, pilot)
        first = app.query(TracePlot).first()
        builds, draws = first.builds, first.draws
        assert builds >= 1 and draws >= 1
        first.border_title = "another title"           # a repaint for another reason
        first.refresh()
        await _built(app, pilot)
        assert (first.builds, first.draws) == (builds, draws)
        first.set_window((0.0, 3.0))                     # a new window: built
        await _built(app, pilot)
        assert (first.builds, first.draws) == (builds + 1, draws + 1)
        first.set_window(None)                           # back: from the cache, at once
        assert first.draws == draws + 2
        await _built(app, pilot)
        assert first.builds == builds + 1
        first.show(run(models["III"], 2)["RUN2"], first.panel, first.title)   # new data
        await _built(app, pilot)
        assert first.builds == builds + 2


@aio
async def test_keys_are_handled_while_plotext_builds_a_figure(models, monkeypatch):
    """The build runs in a thread: with it held, the time keys still change every panel's
    window; released, the panels show the newest window."""
    from thesis1.app import trace_plot
    from thesis1.app.trace_plot import TracePlot

    resp = run(models["III"])["RUN2"]
    app = _demo_app(resp)
    async with app.run_test(size=(100, 40)) as pilot:
        await _built(app, pilot)
        release = threading.Event()
        entered = threading.Event()
        draw = trace_plot.draw_panel

        def held(*args, **kwargs):
            entered.set()
            assert release.wait(10), "never released"
            return draw(*args, **kwargs)

        monkeypatch.setattr(trace_plot, "draw_panel", held)
        panels = list(app.query(TracePlot))
        await pilot.press("plus")                        # 0–12 s → 0–6 s, built in threads
        assert await asyncio.to_thread(entered.wait, 10)
        await pilot.press("plus")                        # handled while the build waits
        await pilot.pause()
        assert all(p.shown_window == (0.0, 3.0) for p in panels)
        first = panels[0]
        assert first.stale                               # the old picture, drawn dim
        assert all(seg.style.dim for seg in list(first.render_line(1)) if seg.text.strip())
        assert "0–3 s of 500 s" in Text.from_markup(panels[0].border_title).plain
        release.set()
        await _built(app, pilot)
        await _built(app, pilot)
        assert first.shown_key == first.wanted_key       # the newest window is shown
        assert not first.stale
        assert not any(seg.style and seg.style.dim for seg in list(first.render_line(1)))


@pytest.mark.parametrize("size", [(80, 24), (120, 40)])
@aio
async def test_the_first_panel_shows_its_unit_and_legend_at_80_columns(models, size):
    """The issue: at 80×24 the first panel showed neither its unit nor its legend (the stage's
    title came first and the rest was cut)."""
    from thesis1.app.main import Thesis1App
    from thesis1.app.trace_plot import TracePlot
    from tests.thesis_data import MODELS_TOML

    from thesis1 import load_models

    app = Thesis1App(str(MODELS_TOML), load_models(MODELS_TOML), model_name="III")
    async with app.run_test(size=size) as pilot:
        await _built(app, pilot)
        app.screen.goto_stage("RUN1")
        await _built(app, pilot)
        await _built(app, pilot)
        first = app.screen.query(TracePlot).first()
        legend = "displacement (µm):  ⠤⠤ x  •• y"
        plain = Text.from_markup(first.border_title).plain
        assert plain.startswith(legend)
        assert len(legend) <= first.size.width           # it fits on the border row
        assert "RUN1 open-loop response, 0–0.3 s, the whole record" in plain


@aio
async def test_the_splane_widget_builds_its_planes_in_workers(models):
    from textual.app import App

    from thesis1.app.splane_plot import PlanePlot, SPlanePlot

    (coe4,) = [s for s in sections(run(models["IV"])["COE"]) if s.kind == "splane"]

    class Demo(App):
        def compose(self):
            yield SPlanePlot(coe4.value)

    app = Demo()
    async with app.run_test(size=(100, 60)) as pilot:
        await _built(app, pilot)
        planes = list(app.query(PlanePlot))
        assert len(planes) == 2 and all(p.builds == 1 for p in planes)
        text = "\n".join(planes[1].render_line(y).text for y in range(planes[1].size.height))
        assert "⊕" in text and "Re s (1/s)" in text
