"""The listing's panels (thesis1.present.plots.Sketch): each line given only the points
plotext can show, each text built once — and the text, byte for byte, what a plotext figure
given every point builds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thesis1.present import plots
from thesis1.present.bode import bode_panels
from thesis1.present.plots import Sketch, line_points, new_figure
from thesis1.present.plots import figure as figure_module
from thesis1.present.results import Kind, sections


@pytest.fixture(scope="module")
def runs(models):
    from thesis1 import run

    return [run(m, k + 1) for m in models.values() for k in range(len(m.pole_sets))]


def _every_point(sketch: Sketch) -> str:
    """The text of the sketch's calls, every point given, on a new plotext figure."""
    fig = new_figure(sketch.width, sketch.height)
    for name, args, kwargs in sketch.calls:
        getattr(fig, name)(*args, **kwargs)
    return fig.build()


@pytest.fixture
def sketches(monkeypatch):
    """Every Sketch made while the test runs (the built texts forgotten first)."""
    made: list[Sketch] = []

    class Recorded(Sketch):
        def __init__(self, width, height):
            super().__init__(width, height)
            made.append(self)

    for module in (plots.response, plots.splane, plots):
        monkeypatch.setattr(module, "Sketch", Recorded)
    plots.forget_built()
    return made


@pytest.mark.parametrize("width", [80, 131])
def test_every_panel_of_the_listing_is_the_text_of_all_its_points(runs, sketches, width):
    """FREQ's panels (plain and braille), RUN1/RUN2's (plain and in colour) and the s-planes
    of the bundled runs:
    each Sketch builds exactly what plotext builds from every point (at 131 columns, every
    third run)."""
    for r in runs if width == 80 else runs[::3]:
        bode_panels(r["FREQ"], width, mono=True)
        bode_panels(r["FREQ"], width, mono=False)
        for stage in ("RUN1", "RUN2"):
            plots.response_figure(r[stage], width=width, height=28)
            if width == 80:                     # in colour: every trace in braille
                plots.response_ansi(r[stage], width=width, height=28)
        for stage in ("EIGEN", "COE"):
            for s in sections(r[stage]):
                if s.kind == Kind.SPLANE:
                    plots.splane_figure(s.value, width=width, height=20)
    assert len(sketches) > (100 if width == 80 else 30)
    drawn_as_dots = 0
    for sketch in sketches:
        plots.forget_built()
        assert sketch.build() == _every_point(sketch)
        drawn_as_dots += sum(n0 == "plot" and n1 == "scatter" for (n0, *_), (n1, *_) in
                             zip(sketch.calls, sketch.thinned()))
    assert drawn_as_dots > (150 if width == 80 else 50)    # every curve of a set panel


def _resonance(count: int) -> tuple[list[float], list[float]]:
    """|1/(1 − ω² + 2jζω)| in dB on a log grid, a peak of ≈ 34 dB at ω ≈ 1."""
    w = np.logspace(-1, 1, count)
    g = 20 * np.log10(np.abs(1 / (1 - w ** 2 + 2j * 0.01 * w)))
    return np.log10(w).tolist(), g.tolist()


def _sketch(x, y, width, height, marker, title=None, xlabel="x"):
    s = Sketch(width, height)
    if title is not None:
        s.title(title)
    s.plot(x, y, color="red", marker=marker)
    s.xlim(x[0], x[-1])
    lo, hi = min(y) - 2, max(y) + 2
    s.ylim(lo, hi)
    ticks = [-40.0, -20.0, 0.0, 20.0]
    s.yticks(ticks, [f"{t:g}" for t in ticks])
    s.xticks([x[0], x[-1]], ["lo", "hi"])
    if xlabel is not None:
        s.xlabel(xlabel)
    return s


def _top_marker(text: str, marker: str) -> tuple[int, int]:
    """(row, column) of the topmost, then leftmost, cell holding ``marker``."""
    for row, line in enumerate(plots.uncolorize(text).split("\n")):
        col = line.find(marker)
        if col >= 0:
            return row, col
    raise AssertionError("no marker")


@pytest.mark.parametrize("marker", ["•", "braille"])
@pytest.mark.parametrize("width, count", [(80, 4000), (100, 430), (47, 600)])
def test_a_resonance_peak_keeps_its_cell_and_its_height(width, count, marker):
    x, y = _resonance(count)
    sketch = _sketch(x, y, width, 14, marker)
    plots.forget_built()
    text = sketch.build()
    (name, (px, _), _), *_ = sketch.thinned()
    assert name == "scatter"                    # the dots the line lights, one point each
    if count > 20 * width:
        assert len(px) < count / 4
    assert text == _every_point(sketch)
    if marker == "•":
        assert _top_marker(text, "•") == _top_marker(_every_point(sketch), "•")
        # the peak's cell is the highest row of the canvas a marker reaches: the top row
        # of the range 0 … max + 2 dB — the peak drawn at its height, not clipped below it
        assert _top_marker(text, "•")[0] <= 2


@pytest.mark.parametrize("seed", range(8))
def test_random_lines_draw_the_same_cells_thinned(seed):
    """Noise, steps and spikes, monotone and not, in x, with and without a title and an x
    label (rows of their own): the dots drawn light the cells every point lights."""
    rng = np.random.default_rng(seed)
    count = int(rng.integers(50, 3000))
    x = np.sort(rng.uniform(-3, 5, count)) if seed % 2 else np.linspace(0, 1, count)
    y = np.cumsum(rng.normal(size=count)) + 30 * (rng.uniform(size=count) > 0.995)
    width = int(rng.integers(30, 160))
    for marker in ("+", "braille"):
        sketch = _sketch(x.tolist(), y.tolist(), width, int(rng.integers(8, 30)), marker,
                         title="t" if seed % 3 == 0 else None,
                         xlabel=None if seed % 4 == 1 else "x")
        plots.forget_built()
        assert "scatter" in [name for name, *_ in sketch.thinned()]
        assert sketch.build() == _every_point(sketch)


def test_points_not_finite_or_no_limits_leave_the_line_whole():
    x = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    y = [1.0, 2.0, math.nan, 3.0, 1.0, 2.0, 0.0]
    assert line_points(x, y, (0.0, 0.6), 2) == list(range(7))
    assert line_points(x, [1.0] * 7, (0.6, 0.6), 2) == list(range(7))
    # one column: the first, the lowest, the highest and the last
    assert line_points(x, [5.0, 1.0, 9.0, 4.0, 3.0, 8.0, 6.0], (0.0, 1e6), 10) == [0, 1, 2, 6]
    s = Sketch(40, 10)
    s.plot(x, [1.0] * 7)                          # no xlim, no y labels: every point
    assert s.thinned() == s.calls
    s.xlim(0.0, 0.6)
    s.yticks([0.0, 2.0], ["0", "2"])
    s.plot(x, y)                                  # a NaN: a line of every point, not dots
    assert s.thinned()[-1] == ("plot", (x, y), {})


def test_a_line_lights_the_dots_plotexts_line_lights():
    """(0, 0) → (5, 2) → (5, −1): plotext's get_line steps max(|Δx|, |Δy|) + 1 dots and
    truncates each (0, 0.4, 0.8, 1.2, 1.6, 2 → 0, 0, 0, 1, 1, 2), then straight down."""
    xs, ys = plots.line_dots([0, 5, 5], [0, 2, -1])
    dots = set(zip(xs.tolist(), ys.tolist()))
    assert dots == {(0, 0), (1, 0), (2, 0), (3, 1), (4, 1), (5, 2), (5, 1), (5, 0), (5, -1)}


def test_the_same_calls_build_once_and_other_calls_anew(monkeypatch):
    built = []
    real = figure_module.new_figure

    def counting(width, height):
        built.append((width, height))
        return real(width, height)

    monkeypatch.setattr(figure_module, "new_figure", counting)
    plots.forget_built()
    x, y = _resonance(300)
    first = _sketch(x, y, 80, 14, "•").build()
    assert _sketch(x, y, 80, 14, "•").build() == first
    assert len(built) == 1
    y2 = list(y)
    y2[150] += 0.5                                # one value differs: drawn anew
    _sketch(x, y2, 80, 14, "•").build()
    _sketch(x, y, 81, 14, "•").build()            # another size: drawn anew
    assert len(built) == 3
    a, b = Sketch(40, 10), Sketch(40, 10)         # 0.0 and -0.0 are different calls
    a.hline(0.0)
    b.hline(-0.0)
    a.build(), b.build()
    assert len(built) == 5


def test_only_drawing_methods_are_recorded():
    s = Sketch(40, 10)
    with pytest.raises(AttributeError):
        s.subplots(2, 1)
    assert s.title("t") is None
    assert s.calls == [("title", ("t",), {})]


def test_a_line_far_off_the_canvas_is_left_to_plotext():
    """A value 100 spans above the y axis: not drawn as dots (the joins far off the canvas
    are plotext's to walk) but handed to plotext as it is; the text is still plotext's."""
    x = [0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5]
    y = [0.0, 1.0, 300.0, 1.0, 0.0, 1.0, 0.5]
    s = _sketch(x, y, 40, 12, "•")
    s.ylim(-1.0, 2.0)
    (name, args, _), *_ = s.thinned()
    assert name == "plot" and args == (x, y)
    plots.forget_built()
    assert s.build() == _every_point(s)
