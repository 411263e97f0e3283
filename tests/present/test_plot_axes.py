"""Issue 20, item 7, for the plots: at least two y ticks on every panel, the window from the
response's own settling.  Ticks derived by hand; the settling recomputed by a loop of its own."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from thesis1 import run
from thesis1.present import plots

# -- at least two ticks ------------------------------------------------------------------------


def test_a_one_tick_grid_is_refined_in_1_2_5_steps_until_two_fit():
    # ±158.4 with 3 asked for: the step 316.8/3 = 105.6 rounds up to 200 → only 0.  Halved to
    # 100 (≥ 316.8/10 rows, one a row at most): -100, 0, 100.
    assert plots.nice_ticks(-158.4, 158.4, 3) == ([0.0], ["0"])
    assert plots.axis_ticks(-158.4, 158.4, 3, 10) == ([-100.0, 0.0, 100.0],
                                                      ["-100", "0", "100"])
    # -560 … 800 (1360) on 4 rows, 2 asked for: 680 → 1000 → only 0; 500 ≥ 1360/4 = 340 fits
    assert plots.axis_ticks(-560.0, 800.0, 2, 4) == ([-500.0, 0.0, 500.0],
                                                     ["-500", "0", "500"])
    # 0.9 … 1.1 on 3 rows, 1 asked for: 0.2 → 1 only; 0.1 ≥ 0.2/3: 0.9, 1.0, 1.1
    assert plots.axis_ticks(0.9, 1.1, 1, 3)[1] == ["0.9", "1.0", "1.1"]
    # II's RUN1 displacement on 3 rows, −339.2 … 366.5: 500 leaves 0 alone; 200 gives
    # −200, 0, 200 in rows ⌊½ + 2 (v + 339.2)/705.7⌋ = 0, 1, 2 (plotext's placement)
    assert plots.axis_ticks(-339.2, 366.5, 2, 3)[1] == ["-200", "0", "200"]
    assert plots.tick_cells([-200.0, 0.0, 200.0], -339.2, 366.5, 3) == [0, 1, 2]
    # two ticks in one row are never kept: 0 and 100 on −339 … 366 over 3 rows share row 1
    assert plots.tick_cells([0.0, 100.0], -339.2, 366.5, 3) == [1, 1]
    # 5 → 2: 0 … 9 with a step of 5 gives 0, 5 — already two: kept as asked
    assert plots.axis_ticks(0.0, 9.0, 2, 9) == ([0.0, 5.0], ["0", "5"])


def test_no_tick_finer_than_a_row_and_none_without_room():
    # 0 … 1 on one row: a single tick is all that fits
    assert plots.axis_ticks(-0.4, 0.6, 1, 1) == ([0.0], ["0"])
    # 0 … 1000 on 2 rows: 2 asked → step 500 → 0, 500, 1000 (two rows apart: 500 ≥ 1000/2)
    ticks, _ = plots.axis_ticks(-10.0, 1010.0, 1, 2)
    assert len(ticks) >= 2 and min(np.diff(ticks)) >= 1020.0 / 2


def _y_labels(text: str) -> list[float]:
    """The y tick labels of a plotext panel, top to bottom."""
    out = []
    for row in text.splitlines():
        marks = [i for i in (row.find("┤"), row.find("├"), row.find("│")) if i >= 0]
        if marks and row[min(marks)] in "┤├":
            label = row[:min(marks)].strip()
            if label:
                out.append(float(label))
    return out


#: Sizes of an app panel (width × height of the widget) at 80×24 and 120×40, and a batch one.
SIZES = [(47, 7), (47, 8), (71, 9), (71, 12), (100, 16)]


@pytest.mark.parametrize("name", ["I", "II", "III", "IV", "double-integrator", "two-disk",
                                  "III-sensors"])
def test_every_panel_has_at_least_two_y_ticks_in_order(models, name):
    """RUN1 displacement (120×40 and 80×24) and RUN2 effort used to show a lone 0."""
    r = run(models[name])
    for stage in ("RUN1", "RUN2"):
        resp = r[stage]
        for panel in plots.panels(resp):
            for w, h in SIZES:
                for last in (False, True):
                    text = plots.uncolorize(plots.figure_text(
                        lambda f: plots.draw_panel(f, resp, panel, width=w, height=h,
                                                   xlabel=last), w, h))
                    labels = _y_labels(text)
                    where = f"{name} {stage} {panel} {w}×{h}"
                    assert len(labels) >= 2, f"{where}: {labels}\n{text}"
                    assert labels == sorted(labels, reverse=True), where
                    assert len(set(labels)) == len(labels), where


def test_the_zero_tick_sits_on_the_zero_line(models):
    """A label is where plotext draws its value: the 0 label is on the row of the ├── line at
    0 (the issue's RUN1 displacement at 80×24)."""
    resp = run(models["III"])["RUN1"]
    text = plots.uncolorize(plots.figure_text(
        lambda f: plots.draw_panel(f, resp, "displacement", width=47, height=7,
                                   xlabel=False), 47, 7))
    (zero,) = [row for row in text.splitlines() if "├" in row]
    assert zero.split("├")[0].strip() == "0" and "──" in zero


# -- the window from the response's own settling --------------------------------------------------

@dataclass
class _Response:
    t: np.ndarray
    x: np.ndarray
    state_units: tuple = ("m",)
    state_labels: tuple = ("x",)
    u: np.ndarray | None = None
    y: np.ndarray | None = None
    input_units: tuple = ()
    reference: object = None


def _settling_by_loop(t, columns) -> float:
    """The last sample outside 2 % of the largest |v − v_end| of ``columns``, walking back
    from the end; the time of the sample after it."""
    peak = max(abs(v[k] - v[-1]) for v in columns for k in range(len(t)))
    for k in range(len(t) - 1, -1, -1):
        if any(abs(v[k] - v[-1]) > 0.02 * peak for v in columns):
            return float(t[min(k + 1, len(t) - 1)] - t[0])
    return 0.0


def test_a_decaying_exponential_settles_where_it_enters_its_2_percent_band():
    t = np.round(np.arange(0, 1001) * 0.01, 10)         # 0 … 10 s
    x = np.exp(-t)[:, None]
    # |e^-t − e^-10| ≤ 0.02 (1 − e^-10)  ⇔  t ≥ −ln(0.02 (1 − e^-10) + e^-10) = 3.9098 s:
    # the first sample inside is t = 3.91 s; the window 1.5 × 3.91 = 5.865 → 6 s
    edge = -math.log(0.02 * (1 - math.exp(-10)) + math.exp(-10))
    assert edge == pytest.approx(3.9098, abs=1e-4)
    resp = _Response(t, x)
    assert plots.response_settling(resp) == pytest.approx(math.ceil(edge * 100) / 100)
    assert plots.default_window(resp) == (0.0, 6.0)
    assert plots.window_text(resp, (0.0, 6.0)) == "0–6 s of 10 s"


@pytest.mark.parametrize("values", [
    lambda t: np.sin(3 * t),                      # never settles: moving to the end
    lambda t: np.exp(0.2 * t),                    # grows
    lambda t: np.full_like(t, 0.5),               # nothing moves
    lambda t: np.where(t > 5, np.inf, np.exp(-t)),   # overflowed
])
def test_no_settling_in_the_record_draws_the_whole_record(values):
    t = np.arange(0, 1001) * 0.01
    resp = _Response(t, values(t)[:, None])
    assert plots.default_window(resp) == (0.0, 10.0)


def test_iii_sensors_opens_run2_on_its_own_settling_not_the_whole_record(models):
    """The issue: III-sensors opened RUN2 on "0–10 s, the whole record" though its estimate
    converges in about 0.2 s.  Its window now ends at 1.5 × its own settling, recomputed here
    per panel (the displacements, the velocities, the inputs, the estimation errors)."""
    resp = run(models["III-sensors"])["RUN2"]
    t = resp.t
    units = resp.state_units
    groups = [[resp.x[:, i] for i in range(len(units)) if units[i] == u] for u in ("m", "m/s")]
    groups += [[resp.u[:, i] for i in range(resp.u.shape[1])]]
    groups += [[resp.estimation_error[:, i] for i in range(len(units)) if units[i] == u]
               for u in ("m", "m/s")]
    settle = max(_settling_by_loop(t, g) for g in groups)
    assert plots.response_settling(resp) == pytest.approx(settle, abs=1e-12)
    assert 0.1 < settle < 1.5                         # not the 10 s record
    lo, hi = plots.default_window(resp)
    assert lo == 0.0 and hi == plots.nice_up(1.5 * settle) and hi < 10.0
    assert plots.window_text(resp, (lo, hi)).endswith("s of 10 s")


def test_model_iii_run2_window_is_its_own_settling_rounded_up(models):
    resp = run(models["III"])["RUN2"]
    units = resp.state_units
    groups = [[resp.x[:, i] for i in range(len(units)) if units[i] == u] for u in ("m", "m/s")]
    groups += [[resp.u[:, i] for i in range(resp.u.shape[1])]]
    settle = max(_settling_by_loop(resp.t, g) for g in groups)
    # the slowest closed-loop pair −1 ± 0.5j: an envelope e^-t, 2 % after about 4–8 s
    assert 4.0 < settle < 8.0
    assert plots.default_window(resp) == (0.0, plots.nice_up(1.5 * settle))
