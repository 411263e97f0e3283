"""Tables that fit (issue 28 §3, the app): at 80×24 and 120×40 no table row wraps; a table
wider than the panel scrolls sideways to its last column, and the scroll bar says so; the
note under a sample table wraps at words; stage titles too long for the bar end in "…"."""

from __future__ import annotations

import pytest

from thesis1.model import load_models
from thesis1.present.stage_sections import stage_title

from tests.thesis_data import MODELS_TOML
from tests.pilot_helpers import aio, settle

pytest.importorskip("textual")

from textual.widgets import Static  # noqa: E402

from thesis1.app.main import Thesis1App  # noqa: E402
from thesis1.app.stage_view import StageView  # noqa: E402


def _rendered(w: Static) -> list[str]:
    return [w.render_line(y).text.rstrip() for y in range(w.size.height)]


def _tables(view: StageView) -> list[Static]:
    return [w for w in view.query(Static) if w.has_class("table")]


async def _check_tables(app, pilot, stage: str) -> dict[str, Static]:
    """Every table of ``stage``: each of its rows on one screen row, whole (as long as the row
    is), the panel scrolling sideways as far as its widest table; returns the tables by their
    first row."""
    app.screen.goto_stage(stage)
    await settle(app, pilot)
    await settle(app, pilot)
    view = app.screen.query_one(StageView)
    tables = _tables(view)
    assert tables
    widest = 0
    out = {}
    for t in tables:
        lines = str(t.content).split("\n")
        assert t.size.height == len(lines), lines          # no row wrapped
        assert t.size.width >= max(len(line) for line in lines)   # no row cut
        assert _rendered(t)[: len(lines)] == [line.rstrip() for line in lines]
        widest = max(widest, t.size.width)
        out[lines[0].strip()] = t
    region = view.scrollable_content_region.width
    if widest > region:
        assert view.show_horizontal_scrollbar               # the sign that it scrolls
        assert view.max_scroll_x >= widest - region         # to the last column
    return out


@aio
async def test_run2_of_iii_sensors_at_80x24_keeps_its_y_prime_column_and_whole_notes():
    app = Thesis1App(str(MODELS_TOML), load_models(MODELS_TOML), model_name="III-sensors")
    async with app.run_test(size=(80, 24)) as pilot:
        await settle(app, pilot)
        tables = await _check_tables(app, pilot, "RUN2")
        view = app.screen.query_one(StageView)
        states = next(t for head, t in tables.items() if head.startswith("t s"))
        head = str(states.content).split("\n")[0]
        assert head.split() == ["t", "s", "x", "m", "x'", "m/s", "y", "m", "y'", "m/s"]
        assert states.size.width > view.scrollable_content_region.width     # it scrolls
        view.scroll_to(x=view.max_scroll_x, animate=False)
        await pilot.pause()
        assert view.scroll_x == view.max_scroll_x > 0
        # the notes under the sample tables: sentences wrapped at words, never mid-word
        notes = [w for w in view.query(Static)
                 if w.has_class("note") and "`w` writes all" in str(w.content)]
        assert notes
        for note in notes:
            text = str(note.content)
            shown = _rendered(note)
            assert " ".join(line.strip() for line in shown) == text
            assert all(len(line) <= note.size.width for line in shown)
        # STEP MEASURES: one screen row per row of the table
        step = tables["of the states from x0:"]
        rows = str(step.content).split("\n")
        assert rows[1].split() == ["state", "initial", "peak", "|x|", "at", "t", "settled",
                                   "2%", "final"]
        assert [r.split()[0] for r in rows[2:6]] == ["x", "x'", "y", "y'"]


@aio
async def test_freq_at_120x40_keeps_removed_db_and_the_transfer_functions_on_one_row():
    app = Thesis1App(str(MODELS_TOML), load_models(MODELS_TOML), model_name="III")
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(app, pilot)
        tables = await _check_tables(app, pilot, "FREQ")
        removed = next(t for head, t in tables.items() if head.endswith("removed (dB)"))
        rows = str(removed.content).split("\n")
        assert len(rows) == 9 and all(len(r.split()) == 6 for r in rows[1:])   # T11 … T42
        tf = next(t for head, t in tables.items() if head.startswith("T_ij  output/input") and
                  "s³" in head)
        assert [r.split()[0] for r in str(tf.content).split("\n")[1:]] == \
            ["T11", "T12", "T21", "T22", "T31", "T32", "T41", "T42"]
        # the Bode panels (issue 23 §5): open and closed loop each with its own marker
        bode = next(w for w in app.screen.query_one(StageView).query(Static)
                    if w.has_class("plot"))
        drawn = _rendered(bode)
        legends = [line for line in drawn if line.rstrip().endswith("closed loop")]
        assert legends and all(line.endswith("•• open loop   ++ closed loop")
                               for line in legends)
        canvas = "".join(line for line in drawn if "│" in line)
        assert "•" in canvas and "+" in canvas


@pytest.mark.parametrize("size", [(80, 24), (120, 40)])
@aio
async def test_stage_titles_too_long_end_in_an_ellipsis(size):
    app = Thesis1App(str(MODELS_TOML), load_models(MODELS_TOML), model_name="III-sensors")
    async with app.run_test(size=size) as pilot:
        await settle(app, pilot)
        seen_cut = False
        for stage in app.screen.names:
            app.screen.goto_stage(stage)
            await pilot.pause()
            run = app.screen.run_result
            title = app.screen.query_one("#stage-title", Static)
            full = f" {stage}  {stage_title(run[stage])}"
            shown = title.render_line(0).text.rstrip()
            if len(full) > title.size.width:
                assert shown.endswith("…") and full.startswith(shown[:-1].rstrip()), shown
                seen_cut = True
            else:
                assert shown == full
        assert seen_cut == (size == (80, 24))
