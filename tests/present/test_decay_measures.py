"""Issue 20 item 7: a response without a reference step (from x0) reports how it decays — its
peak |x − x∞| and the envelope's 2 % settling — in place of an overshoot (III's x grows from
473 to 820 µm; it used to show "0.0337 % overshoot"); the STEP MEASURES table fits 80 columns.

The figures are checked against closed forms of a damped oscillator and against an
independent propagation (scipy's expm on a finer grid)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize

from thesis1.step_info import decay_measures
from thesis1.model import parse_models
from thesis1.present.results import sections, to_json
from thesis1.present.stage_sections import measures_subject, measures_table
from thesis1.present.text import run_text
from thesis1.stages import run

SIGMA, OMEGA = 0.5, 2.0          # closed-loop poles −σ ± jω

OSCILLATOR = f"""
[[model]]
name = "osc"
A = [[0, 1], [0, 0]]
B = [[0], [1]]
poles = ["{-SIGMA}+{OMEGA}j", "{-SIGMA}-{OMEGA}j"]
run2 = {{ dt = 0.01, steps = 2000, x0 = [0, 1] }}
"""


def _x(t):
    """x(t) of ẍ + 2σẋ + (σ² + ω²) x = 0 from x(0) = 0, ẋ(0) = 1: e^{−σt} sin(ωt) / ω."""
    return np.exp(-SIGMA * t) * np.sin(OMEGA * t) / OMEGA


def _last_exit(f, band, t_end, h=1e-4):
    """The last time |f| leaves the band: a fine grid, then brentq in the last cell."""
    t = np.arange(0.0, t_end, h)
    k = int(np.flatnonzero(np.abs(f(t)) > band)[-1])
    return scipy.optimize.brentq(lambda s: abs(f(s)) - band, t[k], t[k + 1], xtol=1e-13)


@pytest.fixture(scope="module")
def oscillator():
    return run(parse_models(OSCILLATOR, "osc.toml")[0])


def test_the_oscillator_decays_as_its_closed_form(oscillator):
    resp = oscillator["RUN2"]
    m = resp.measures
    assert m.from_x0 and measures_subject(m) == "states from x0"
    x, v = m.signals
    # peak of |x| where ẋ = 0: tan ωt* = ω/σ, |x(t*)| = e^{−σt*}/√(σ² + ω²)  (by hand)
    t_star = math.atan(OMEGA / SIGMA) / OMEGA
    peak = math.exp(-SIGMA * t_star) / math.hypot(SIGMA, OMEGA)
    assert x.decay.peak == pytest.approx(peak, rel=1e-6)
    assert x.decay.peak_time == pytest.approx(t_star, abs=1e-4)
    # the envelope's 2 % settling: the last time |x| leaves 0.02·peak, found on the closed
    # form; it lies within half a period before the envelope e^{−σt}/ω reaches the band
    settle = _last_exit(_x, 0.02 * peak, 20.0)
    assert x.decay.settling_time == pytest.approx(settle, abs=1e-3)
    envelope = math.log(1 / OMEGA / (0.02 * peak)) / SIGMA
    assert envelope - math.pi / OMEGA <= x.decay.settling_time <= envelope
    # ẋ starts at its peak 1
    assert v.decay.peak == pytest.approx(1.0, rel=1e-12) and v.decay.peak_time == 0.0
    # nothing to overshoot or rise to
    assert all(s.overshoot is None and s.rise_time is None and s.peak_time is None
               for s in m.signals)


def test_model_iii_reports_the_growth_of_x_not_an_overshoot(models):
    r = run(models["III"])
    resp = r["RUN2"]
    x = resp.measures.signals[0]
    # THESIS1's RUN2 start (c cos φ, 0, c sin φ, 0), φ = 45 rad as it passed it to COS
    assert x.initial == pytest.approx(abs(0.0009 * math.cos(45.0)), rel=1e-12)   # 473 µm
    # an independent propagation, 100 times finer than RUN2's 0.1 s, to 6 s
    h = resp.dt / 100
    Phi = scipy.linalg.expm(r["COE"].A_closed * h)
    z, xs = np.array(resp.x0, dtype=float), [resp.x0[0]]
    for _ in range(int(round(6.0 / h))):
        z = Phi @ z
        xs.append(z[0])
    xs = np.abs(np.array(xs))
    k = int(np.argmax(xs))
    assert x.decay.peak == pytest.approx(xs[k], rel=1e-5)          # 822 µm
    assert x.decay.peak_time == pytest.approx(k * h, abs=2e-3)      # 1.78 s
    assert x.overshoot is None and x.rise_time is None
    data = to_json(resp)["measures"]["signals"][0]
    assert data["overshoot"] is None and data["rise_time"] is None
    assert data["decay"] == {"peak": x.decay.peak, "peak_time": x.decay.peak_time,
                             "settling_time": x.decay.settling_time}
    text = next(s.value for s in sections(resp) if s.heading == "STEP MEASURES")
    assert "overshoot" not in text.splitlines()[1]
    assert text.splitlines()[1].split() == ["state", "initial", "peak", "|x|", "at", "t",
                                            "settled", "2%", "final"]
    assert text.splitlines()[2].split()[:5] == ["x", "m", f"{x.initial:.4g}",
                                                f"{x.decay.peak:.4g}",
                                                f"{x.decay.peak_time:.4g}"]


def test_a_reference_step_keeps_its_step_measures(models):
    m = run(models["double-integrator-specs"])["RUN2"].measures
    assert not m.from_x0 and m.signals[0].decay is None
    assert m.signals[0].overshoot == pytest.approx(0.1, abs=1e-6)
    lines = measures_table(m).splitlines()
    assert lines[1].split() == ["signal", "initial", "final", "overshoot", "rise", "10-90%",
                                "settle", "2%", "ss", "error"]
    assert lines[2].split() == ["y1", "0", "1", "10", "%", "1.084", "s", "3.503", "s", "0"]


def test_decay_measures_of_a_signal_that_never_leaves_its_steady_state():
    t = np.linspace(0, 1, 11)
    assert decay_measures(t, np.zeros(11), 0.0) is None
    assert decay_measures(t, np.ones(11), math.nan) is None
    d = decay_measures(t, np.exp(-t), 0.0)
    assert d.peak == 1.0 and d.peak_time == 0.0 and d.settling_time == math.inf   # e^{-1} > 2 %


def test_step_measures_fit_80_columns(models):
    """Every line of STEP MEASURES (and of the specs table), as the listing prints it, in 80
    columns — for every bundled model and pole set."""
    for m in models.values():
        for k in range(len(m.pole_sets)):
            r = run(m, k + 1)
            if "RUN2" not in r:
                continue
            text = run_text(r, plots=False)
            block = text.split("***  STEP MEASURES  ***\n")[1].split("\n\n")[0]
            lines = block.splitlines()[1:]
            assert lines and all(len(line) <= 80 for line in lines), (m.name, k, max(
                lines, key=len))


def test_specs_without_a_reference_step_say_they_are_not_measured():
    """A decay has no overshoot or rise time: the specs rows stay empty, and a note says why
    (they used to compare the specified rise time with the 90–10 % fall of x1)."""
    model = parse_models('[[model]]\nname = "s"\nA = [[0, 1, 0], [0, 0, 1], [0, 0, 0]]\n'
                         'B = [[0], [0], [1]]\nC = [[1, 0, 0]]\n'
                         'specs = { zeta = 0.6, rise_time = 1.0 }\n', "s.toml")[0]
    m = run(model)["RUN2"].measures
    assert m.from_x0 and [r.achieved for r in m.specs] == [None, None, None]
    assert [(n.stage, n.code) for n in m.notes] == [("RUN2", "specs-need-step")]
    lines = measures_table(m).splitlines()
    assert lines[-2:] == [" (the specs are figures of a step response: not measured without a "
                          "reference", "  step (run2.reference, with C))"]
    assert all(len(line) <= 78 for line in lines)
