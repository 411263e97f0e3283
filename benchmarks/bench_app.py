"""Benchmark (not a test): in the app, edit a parameter of the rotor → all eleven stages
recomputed (worker thread) → the screen redrawn.

    python benchmarks/bench_app.py [--repeat 9]

Model III in a 120×40 terminal, parameter 3 (clearance) switched between 0.0004 and 0.0009 as
enter on the edit line does it, with the view on each of the eleven stages in turn (RUN1 and
RUN2 draw plotext panels, EIGEN and COE the s-plane; RUN2's hold 5001 samples). One edit is
timed from the edit to the end of the first full frame showing the new results: the worker's
result handed back, every pending message processed (the new widgets mounted), the layout
refreshed and the whole screen rendered by Textual's compositor. Reports the median of the
repetitions and, for scale, the engine alone (``thesis1.stages.run``) on the same model, and a
bare redraw of the stage without recomputing (what the app adds to the engine). Last, one RUN2
panel as the app's worker thread builds it (plotext, then rich reading its ANSI text). The
plots are built in thread workers: this Pilot benchmark's frame may show the previous picture;
``bench_terminal.py`` times what a real terminal shows.
"""

from __future__ import annotations

import argparse
import asyncio
import statistics
import time

from thesis1.model import bundled_models_path, load_models
from thesis1.stages import run, stage_names

SIZE = (120, 40)


def model_iii():
    """Model III of the bundled models."""
    return next(m for m in load_models(bundled_models_path()) if m.name == "III")


async def _frame(app, pilot) -> None:
    """Process what is pending, then lay out and render the whole screen now — through the
    public API: ``export_screenshot`` renders every widget of the screen (its SVG export is a
    constant that the edit and the redraw alone both carry)."""
    await pilot.pause()
    app.export_screenshot()


async def bench_app(stage: str, repeat: int, edit: bool = True) -> list[float]:
    from thesis1.app.app import Thesis1App
    from thesis1.app.inter_menu import InterMenu
    from thesis1.app.stage_panel import StagePanel

    path = bundled_models_path()
    app = Thesis1App(str(path), load_models(path), model_name="III")
    times = []
    async with app.run_test(size=SIZE) as pilot:
        await app.workers.wait_for_complete()
        await pilot.pause()
        screen = app.screen
        screen.goto_stage(stage)
        await pilot.pause()
        row = screen.query_one(InterMenu).rows[2]          # 3: clearance
        done = asyncio.Event()
        shown = screen.watch_run_result                     # a run came back: it is drawn

        def hooked(r):
            shown(r)
            done.set()

        screen.watch_run_result = hooked
        for i in range(repeat + 1):
            value = "0.0004" if i % 2 == 0 else "0.0009"
            await pilot.pause()                             # start from a quiet app
            done.clear()
            t0 = time.perf_counter()
            if edit:
                screen.accept(row, value)                   # what enter on the edit line does
                await done.wait()
            else:
                screen.query_one(StagePanel).draw()         # the stage panel redrawn
            await _frame(app, pilot)
            t1 = time.perf_counter()
            assert screen.stage == stage
            if edit:
                assert screen.run_result.model.rotor.clearance == float(value)
            if i:                                           # the first one warms up
                times.append(t1 - t0)
    return times


def bench_engine(repeat: int) -> list[float]:
    m = model_iii()
    run(m)
    out = []
    for i in range(repeat):
        mi = m.with_values(clearance=0.0004 if i % 2 == 0 else 0.0009)
        t0 = time.perf_counter()
        run(mi)
        out.append(time.perf_counter() - t0)
    return out


def bench_panel(repeat: int) -> dict[str, float]:
    """Median seconds to build one RUN2 panel as the app does (in its worker thread): plotext's
    figure drawn and built, then its ANSI text read by rich (``Text.from_ansi``), at the sizes
    of a panel at 80×24 (47 × 8) and 120×40 (71 × 11)."""
    from rich.text import Text

    from thesis1.present import plots

    resp = run(model_iii())["RUN2"]
    out = {}
    for w, h in ((47, 8), (71, 11)):
        def build():
            text = plots.figure_text(lambda f: plots.draw_panel(f, resp, "displacement",
                                                                width=w, height=h), w, h)
            return Text.from_ansi(text).split("\n")

        build()
        ts = []
        for _ in range(max(repeat, 20)):
            t0 = time.perf_counter()
            build()
            ts.append(time.perf_counter() - t0)
        out[f"{w}×{h}"] = statistics.median(ts)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=9)
    args = ap.parse_args()
    repeat = max(5, args.repeat)
    engine = statistics.median(bench_engine(repeat))
    print(f"engine alone, thesis1.stages.run(Model III):    median {engine * 1e3:7.1f} ms "
          f"({repeat} runs)")
    stages = stage_names(model_iii())          # every stage of Model III (no OBS)
    for stage in stages:
        t = asyncio.run(bench_app(stage, repeat))
        r = asyncio.run(bench_app(stage, repeat, edit=False))
        med = statistics.median(t)
        print(f"app {SIZE[0]}×{SIZE[1]}, edit → {len(stages)} stages → {stage:5} redrawn: median "
              f"{med * 1e3:7.1f} ms (min {min(t) * 1e3:.1f}, max {max(t) * 1e3:.1f}; "
              f"{len(t)} edits; {med / engine:.1f}× the engine; redraw alone "
              f"{statistics.median(r) * 1e3:.1f} ms)")
    for size, t in bench_panel(repeat).items():
        print(f"one RUN2 panel {size}, plotext figure + rich Text.from_ansi (the app's worker): "
              f"median {t * 1e3:.2f} ms")


if __name__ == "__main__":
    main()
