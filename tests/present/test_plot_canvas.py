"""thesis1.present.plots.canvas: the plain text of a Sketch's calls, byte for byte what
plotext 5.3.2 builds from them with its colour codes taken out — the oracle is plotext itself
(the same calls on a :func:`new_figure`, built, :func:`uncolorize`d) — and everything the
module does not port left to plotext."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from thesis1.present import plots
from thesis1.present.plots import (
    PLOTEXT_FAILURES,
    Sketch,
    drawn_text,
    new_figure,
    not_drawn,
    uncolorize,
)
from thesis1.present.plots.canvas import line_dots, plain_text
from thesis1.present.text import run_text


def _plotext(width: int, height: int, calls) -> str:
    """The oracle: the calls on a new plotext figure, built and uncoloured."""
    fig = new_figure(width, height)
    for name, args, kwargs in calls:
        getattr(fig, name)(*args, **kwargs)
    return uncolorize(fig.build())


def _oracle(width: int, height: int, calls) -> str | Exception:
    try:
        return _plotext(width, height, calls)
    except PLOTEXT_FAILURES as e:
        return e


@pytest.fixture(scope="module")
def listing_panels(models):
    """(width, height, calls) of every panel the listing of each model and pole set of
    data/models.toml draws, at 60, 80 and 120 columns."""
    from thesis1 import run

    runs = [run(m, k + 1) for m in models.values() for k in range(len(m.pole_sets))]
    made = []
    real = Sketch.build

    def recording(self, plain=None):
        made.append((self.width, self.height, list(self.calls)))
        return real(self, plain)

    Sketch.build = recording
    try:
        for width in (60, 80, 120):
            for r in runs:
                run_text(r, width=width)
    finally:
        Sketch.build = real
    return made


def test_every_panel_of_the_listing_is_plotexts_text(listing_panels):
    """Each panel (RUN1/RUN2's, FREQ's, MARGINS's, the s-planes) at each width: drawn here,
    exactly plotext's text."""
    widths = {w for w, _, _ in listing_panels}
    assert widths == {60, 80, 120} and len(listing_panels) > 300
    for width, height, calls in listing_panels:
        text = plain_text(width, height, calls)
        assert text is not None, (width, height, [c[0] for c in calls])
        assert text == _plotext(width, height, calls)


def test_the_listing_draws_its_panels_here(listing_panels, monkeypatch):
    """The listing (drawn_text with mono) never builds a plotext figure for them."""
    from thesis1.present.plots import figure as figure_module

    def refuse(width, height):
        raise AssertionError("plotext figure built")

    monkeypatch.setattr(figure_module, "new_figure", refuse)
    plots.forget_built()
    for width, height, calls in listing_panels[:40]:
        s = Sketch(width, height)
        s.calls = list(calls)
        assert drawn_text(lambda s=s: [s.build()], mono=True) == \
            plain_text(width, height, calls)


# -- a seeded fuzz: random panels of the kinds the listing draws ----------------------------

MARKERS = ["braille", "•", "+", "x", "o", "⊕", "*", "#"]


def _label(rng: random.Random, value: float) -> str:
    kind = rng.random()
    if kind < 0.5:
        return f"{value:g}"
    if kind < 0.8:
        return f"{value:.{rng.randint(0, 4)}f}"
    return "long-label-" + "x" * rng.randint(0, 12)          # collides with its neighbours


def _ticks(rng: random.Random, lo: float, hi: float) -> tuple[list[float], list[str]]:
    span = hi - lo
    ticks = [lo + span * rng.uniform(-0.3, 1.3) for _ in range(rng.randint(0, 9))]
    if ticks and rng.random() < 0.3:
        ticks.append(ticks[0])                                # a duplicate
    if rng.random() < 0.3:
        ticks += [lo, hi]                                     # at the limits
    labels = [_label(rng, t) for t in ticks]
    if labels and rng.random() < 0.15:
        labels = labels[:-1]                                  # one label short
    return ticks, labels


def _trace(rng: random.Random, lo: float, hi: float, n: int) -> list[float]:
    span, kind = hi - lo, rng.choice(["sin", "step", "spike", "constant", "walk", "noise"])
    t = np.linspace(0.0, 1.0, n)
    mid = lo + span * rng.uniform(-0.5, 1.5)
    if kind == "sin":
        y = mid + span * rng.uniform(0.1, 1.5) * np.sin(2 * np.pi * rng.uniform(0.2, 9) * t)
    elif kind == "step":
        y = np.where(t > rng.random(), hi - span * rng.random(), lo + span * rng.random())
    elif kind == "spike":
        y = np.full(n, mid)
        y[rng.randrange(n)] = lo + span * rng.uniform(1.0, 3.0)
    elif kind == "constant":
        y = np.full(n, rng.choice([lo, hi, mid]))
    elif kind == "walk":
        y = mid + span * 0.1 * np.cumsum(np.array([rng.gauss(0, 1) for _ in range(n)]))
        y = np.clip(y, lo - 2.5 * span, hi + 2.5 * span)
    else:
        y = np.array([lo + span * rng.uniform(-0.4, 1.4) for _ in range(n)])
    return y.tolist()


def _limits(rng: random.Random) -> tuple[float, float]:
    scale = 10.0 ** rng.choice([rng.uniform(-4, 4), rng.uniform(-200, -150),
                                rng.uniform(150, 200)] if rng.random() < 0.1 else
                               [rng.uniform(-4, 4)])
    lo = rng.uniform(-10, 10) * scale
    return lo, lo + rng.uniform(0.01, 20) * scale


def _random_panel(rng: random.Random) -> Sketch:
    s = Sketch(rng.randint(30, 140), rng.randint(8, 40))
    (xlo, xhi), (ylo, yhi) = _limits(rng), _limits(rng)
    for _ in range(rng.randint(0, 2)):
        s.hline(rng.choice([ylo, yhi, 0.0, ylo - 0.05 * (yhi - ylo), yhi + 0.3 * (yhi - ylo),
                            rng.uniform(ylo, yhi)]), "gray")
    for _ in range(rng.randint(0, 2)):
        s.vline(rng.choice([xlo, xhi, 0.0, xhi + 0.01 * (xhi - xlo), rng.uniform(xlo, xhi)]),
                "gray")
    for _ in range(rng.randint(1, 4)):
        marker = rng.choice(MARKERS)
        if rng.random() < 0.7:
            n = rng.randint(1, 400)
            x = np.linspace(xlo + (xhi - xlo) * rng.uniform(-0.5, 0.3),
                            xhi + (xhi - xlo) * rng.uniform(-0.3, 0.5), n).tolist()
            s.plot(x, _trace(rng, ylo, yhi, n), color="red", marker=marker)
        else:
            n = rng.randint(1, 12)
            s.scatter([xlo + (xhi - xlo) * rng.uniform(-0.2, 1.2) for _ in range(n)],
                      [ylo + (yhi - ylo) * rng.uniform(-0.2, 1.2) for _ in range(n)],
                      marker=marker, color="blue")
    s.xlim(xlo, xhi) if rng.random() < 0.8 else s.xlim(xhi, xlo)
    s.ylim(ylo, yhi)
    s.xticks(*_ticks(rng, xlo, xhi))
    s.yticks(*_ticks(rng, ylo, yhi))
    if rng.random() < 0.6:
        s.xlabel(rng.choice(["ω (rad/s)", "Re s (1/s)", "t (s)", " ", "a much longer x label "
                             "than the canvas is wide, for the check of space" * 2]))
    if rng.random() < 0.3:
        s.title(rng.choice(["Bode", "  spaced  ", "", "T" * rng.randint(1, 160)]))
    return s


def test_random_panels_are_plotexts_text():
    """A few hundred random panels: the text is plotext's wherever this module draws it, and
    it declines exactly those plotext cannot scale."""
    rng = random.Random(1988)
    drawn = 0
    for _ in range(300):
        s = _random_panel(rng)
        want = _oracle(s.width, s.height, s.calls)
        got = plain_text(s.width, s.height, s.calls)
        if isinstance(want, Exception):
            assert got is None
            continue
        if got is not None:
            drawn += 1
            assert got == want, (s.width, s.height, s.calls)
    assert drawn > 250


def test_long_labels_that_collide_keep_plotexts_choice():
    """Tick labels wider than their spacing: each written only where it has room, in the
    order plotext tries them."""
    for width in (30, 47, 80, 133):
        s = Sketch(width, 12)
        s.plot([0.0, 1.0], [0.0, 1.0], marker="•")
        s.xlim(0.0, 1.0)
        s.ylim(0.0, 1.0)
        ticks = [k / 10 for k in range(11)]
        s.xticks(ticks, [f"label{k:03d}" for k in range(11)])
        s.yticks(ticks, [f"{t:.1f}" for t in ticks])
        s.title("a title")
        s.xlabel("x")
        assert plain_text(s.width, s.height, s.calls) == _plotext(s.width, s.height, s.calls)


def test_a_join_is_the_dots_plotexts_get_lines_lights():
    """(0, 0) → (1, 49): 50 dots, x = int(k · 1/49) = 0 for k < 49 (49 · (1/49) is just
    below 1, so the dot k = 49 would be (0, 49): plotext keeps the first 49 and then the
    last point (1, 49))."""
    xs, ys = line_dots([0, 1], [0, 49])
    assert xs.tolist() == [0] * 49 + [1]
    assert ys.tolist() == list(range(50))
    s = Sketch(40, 60)
    s.plot([0.0, 1.0], [0.0, 49.0], marker="*")
    s.xlim(0.0, 37.0)
    s.ylim(0.0, 55.0)
    s.xticks([0.0], ["0"])
    s.yticks([0.0], ["0"])
    assert plain_text(40, 60, s.calls) == _plotext(40, 60, s.calls)


# -- what is left to plotext ---------------------------------------------------------------

def _set(s: Sketch, ticks: bool = True) -> Sketch:
    s.xlim(0.0, 10.0)
    s.ylim(-1.0, 1.0)
    if ticks:
        s.xticks([0.0, 5.0, 10.0], ["0", "5", "10"])
        s.yticks([-1.0, 0.0, 1.0], ["-1", "0", "1"])
    return s


X = [k / 10 for k in range(101)]
Y = [math.sin(x) for x in X]


def _fallbacks() -> dict[str, Sketch]:
    out = {}
    s = _set(Sketch(60, 14), ticks=False)
    s.plot(X, Y, marker="•")
    out["plotext's own tick labels"] = s
    s = Sketch(60, 14)
    s.plot(X, Y, marker="•")
    s.xticks([0.0, 5.0], ["0", "5"])
    s.yticks([0.0], ["0"])
    out["plotext's own limits"] = s
    for marker in (None, "hd", "fhd", "dot", "sd"):
        s = _set(Sketch(60, 14))
        s.plot(X, Y, marker=marker)
        out[f"marker {marker}"] = s
    s = _set(Sketch(60, 14))
    s.plot(X, Y, marker="•", label="sin")
    out["a keyword not ported"] = s
    s = _set(Sketch(60, 14))
    s.plot(X, [y + (300.0 if k == 50 else 0.0) for k, y in enumerate(Y)], marker="•")
    out["a line far off the canvas"] = s
    s = _set(Sketch(60, 14))
    s.plot(X, Y, marker="•")
    s.title("a\x1b[31m red title")
    out["a control character"] = s
    s = _set(Sketch(60, 14))
    s.plot(X, Y, marker="•")
    s.xticks(["a", "b"], ["a", "b"])
    out["string ticks"] = s
    s = _set(Sketch(12, 14))
    s.plot(X, Y, marker="•")
    s.yticks([0.0], ["a label wider than the panel"])
    out["no canvas left"] = s
    s = _set(Sketch(60, 14))
    s.plot(X, [float("nan")] + Y[1:], marker="•")
    out["not a number"] = s
    return out


@pytest.mark.parametrize("case", sorted(_fallbacks()))
def test_what_is_not_ported_is_plotexts_build(case):
    s = _fallbacks()[case]
    assert plain_text(s.width, s.height, s.calls) is None
    plots.forget_built()
    want = _oracle(s.width, s.height, s.thinned())
    got = drawn_text(lambda: [s.build()], mono=True)
    assert got == (not_drawn(want) if isinstance(want, Exception) else want)


def test_an_unknown_call_is_plotexts():
    assert plain_text(40, 10, [("grid", (True,), {}), ("xlim", (0, 1), {})]) is None


def _unscalable() -> dict[str, Sketch]:
    out = {}
    s = Sketch(60, 14)
    s.plot([0.0, 1.0], [0.0, 1.0], marker="•")
    s.xlim(0.0, 1e-310)                       # the span of a subnormal: 1 / span overflows
    s.ylim(0.0, 1.0)
    s.xticks([0.0], ["0"])
    s.yticks([0.0], ["0"])
    out["an axis too short"] = s
    s = _set(Sketch(60, 14))
    s.xlim(3.0, 3.0)
    s.plot(X, Y, marker="•")
    out["an empty axis"] = s
    return out


@pytest.mark.parametrize("case", sorted(_unscalable()))
def test_values_plotext_cannot_scale_keep_their_line(case):
    """plotext raises: the listing shows not_drawn's line with plotext's own message."""
    s = _unscalable()[case]
    assert plain_text(s.width, s.height, s.calls) is None
    with pytest.raises(PLOTEXT_FAILURES) as e:
        _plotext(s.width, s.height, s.thinned())
    plots.forget_built()
    assert drawn_text(lambda: [s.build()], mono=True) == not_drawn(e.value)
    assert drawn_text(lambda: [s.build()], mono=True).startswith(" (figure not drawn: ")


def test_plain_and_coloured_texts_are_kept_apart():
    """The same calls built plain and in colour (the app's Bode panels: plain markers,
    coloured text): each its own text, the coloured one plotext's."""
    s = _set(Sketch(60, 14), ticks=False)        # left to plotext: both go through the cache
    s.plot(X, Y, marker="•", color="red")
    plots.forget_built()
    plain = drawn_text(lambda: [s.build()], mono=True)
    coloured = drawn_text(lambda: [s.build()], mono=False)
    assert "\x1b[" in coloured and "\x1b[" not in plain
    assert uncolorize(coloured) == plain
    fig = new_figure(60, 14)
    for name, args, kwargs in s.thinned():
        getattr(fig, name)(*args, **kwargs)
    assert coloured == fig.build()
    t = _set(Sketch(60, 14))                    # drawn here when plain, by plotext in colour
    t.plot(X, Y, marker="•", color="red")
    assert "\x1b[" in drawn_text(lambda: [t.build()], mono=False)
    assert t.build() == t.build(plain=False) != t.build(plain=True)
