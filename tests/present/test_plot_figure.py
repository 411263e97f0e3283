"""The one adapter to plotext (thesis1.present.plots.figure.new_figure): independent figure
objects from plotext's private figure class — these tests fail loudly when plotext changes
what the adapter relies on — and what a figure draws."""

from __future__ import annotations

import re
import threading
from importlib.metadata import version
from pathlib import Path


from thesis1.present import plots
from thesis1.present.plots.figure import PLOTEXT_VERSIONS

ROOT = Path(__file__).resolve().parents[2]


def _release(text: str) -> tuple[int, ...]:
    return tuple(int(p) for p in re.findall(r"\d+", text)[:3])


def test_plotext_is_the_pinned_release_the_adapter_was_written_for():
    lo, hi = PLOTEXT_VERSIONS
    assert f'"plotext>={lo},<{hi}"' in (ROOT / "pyproject.toml").read_text()
    assert _release(lo) <= _release(version("plotext")) < _release(hi)


def test_the_private_names_the_adapter_uses_are_still_there():
    """new_figure uses plotext._figure._figure_class() and its _limit_size(False, False):
    if this fails, plotext changed them — fix thesis1/present/plots/figure.py (and only it)."""
    from plotext._figure import _figure_class

    fig = _figure_class()
    assert callable(getattr(fig, "_limit_size", None)), "plotext dropped _limit_size"
    for name in ("plot", "scatter", "hline", "vline", "xlim", "ylim", "xticks", "yticks",
                 "xlabel", "title", "plot_size", "theme", "build", "subplots", "subplot"):
        assert callable(getattr(fig, name, None)), f"plotext's figure lost {name}()"


def test_a_figure_is_the_size_asked_for_even_wider_than_the_terminal():
    fig = plots.new_figure(300, 9)          # the test's terminal is at most ~200 wide
    fig.plot([0, 1], [0, 1])
    text = plots.uncolorize(fig.build())
    assert text.endswith("\n")                         # plotext ends its canvas with one
    lines = text[:-1].split("\n")
    assert len(lines) == 9 and {len(line) for line in lines} == {300}


def test_a_diagonal_runs_from_the_bottom_left_to_the_top_right_cell():
    fig = plots.new_figure(30, 8)
    fig.plot([0.0, 1.0], [0.0, 1.0], marker="braille")
    fig.xlim(0.0, 1.0)
    fig.ylim(0.0, 1.0)
    rows = [r for r in plots.uncolorize(fig.build()).split("\n") if "│" in r or "┤" in r]
    inside = [r[r.index(next(c for c in r if c in "│┤├")) + 1:].rstrip("│┤ ") for r in rows]
    braille = [[i for i, c in enumerate(r) if 0x2800 < ord(c) <= 0x28FF] for r in inside]
    assert braille[0] and braille[-1]
    assert min(braille[-1]) == 0                         # bottom row starts at the left edge
    assert max(braille[0]) > max(braille[-1])           # and the top row is further right


def test_figures_are_independent_of_plotexts_global_figure_and_of_each_other():
    import plotext
    from plotext import _global

    before = plotext.build()
    a, b = plots.new_figure(40, 10), plots.new_figure(40, 10)
    a.plot([0, 1, 2], [0, 1, 4])
    b.scatter([0, 1], [1, 0], marker="x")
    assert a is not _global.figure and b is not _global.figure
    assert plotext.build() == before                    # the global figure saw nothing
    assert "x" in plots.uncolorize(b.build()) and "x" not in plots.uncolorize(a.build())


def test_figures_drawn_in_threads_at_once_equal_those_drawn_one_by_one(models):
    """What the module lock was for: the app draws panels in worker threads while the batch
    may write figures.  Eight panels drawn at once by eight threads, each equal to the same
    panel drawn alone."""
    from thesis1 import run

    resp = run(models["III"])["RUN2"]
    names = plots.panels(resp)
    jobs = [(names[k % len(names)], 60 + 7 * k, 9 + k % 4) for k in range(8)]

    def draw(name, w, h):
        return plots.figure_text(lambda f: plots.draw_panel(f, resp, name, width=w, height=h),
                                 w, h)

    alone = [draw(*job) for job in jobs]
    together: list[str | None] = [None] * len(jobs)
    go = threading.Barrier(len(jobs))

    def worker(k):
        go.wait()
        together[k] = draw(*jobs[k])

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(len(jobs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert together == alone


def test_values_plotext_cannot_scale_give_one_line_not_a_traceback():
    def draw(fig):
        fig.plot([0, 1], [1e-300, 2e-300])
        fig.yticks([1e-300], ["tiny"])
        raise OverflowError("10 ** 400")

    assert plots.figure_text(draw, 40, 10) == (
        " (figure not drawn: plotext cannot scale these values: OverflowError: 10 ** 400)")
