"""Step measures (overshoot, 10–90 % rise, 2 % settling, peak |u|, steady-state error) against
closed forms, RUN2's measures of the states from x0 and of unstable or unsettled loops, and the
comparison of observer speeds (noise gains against scipy, the CLI option)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
import scipy.optimize

from tests.thesis_data import MODELS_TOML
from thesis1.analysis.measures import noise_dc_gain, noise_h2, observer_speeds, parse_speeds
from thesis1.step_info import signal_measures
from thesis1.cli import main
from thesis1.model import parse_models
from thesis1.stages import run
from thesis1.present.results import sections


def second_order(zeta, wn):
    beta = math.sqrt(1 - zeta ** 2)
    return lambda t: 1 - np.exp(-zeta * wn * t) * (np.cos(wn * beta * t)
                                                     + zeta / beta * np.sin(wn * beta * t))


@pytest.mark.parametrize("zeta", [0.2, 0.5, 0.7])
def test_second_order_step_against_its_closed_form(zeta):
    wn = 3.0
    y = second_order(zeta, wn)
    t = np.arange(0, 12.0, 0.01)
    m = signal_measures(t, y(t), final=1.0, target=1.0, label="y1")
    beta = math.sqrt(1 - zeta ** 2)
    assert m.overshoot == pytest.approx(math.exp(-math.pi * zeta / beta), abs=2e-6)
    assert m.peak_time == pytest.approx(math.pi / (wn * beta), abs=1e-3)
    t10 = scipy.optimize.brentq(lambda s: y(s) - 0.1, 0, math.pi / (wn * beta))
    t90 = scipy.optimize.brentq(lambda s: y(s) - 0.9, 0, math.pi / (wn * beta))
    assert m.rise_time == pytest.approx(t90 - t10, abs=1e-4)
    # settling: the last time |y − 1| = 0.02, found on a 1000× finer grid then by brentq
    fine = np.linspace(0, 12.0, 1_200_001)
    k = np.flatnonzero(np.abs(y(fine) - 1) > 0.02)[-1]
    last = scipy.optimize.brentq(lambda s: abs(y(s) - 1) - 0.02, fine[k], fine[k + 1])
    assert m.settling_time == pytest.approx(last, abs=2e-3)
    assert m.steady_state_error == 0.0 and m.initial == 0.0


def test_first_order_step_has_no_overshoot():
    tau = 0.5
    t = np.arange(0, 5.0, 0.001)
    m = signal_measures(t, 2.0 * (1 - np.exp(-t / tau)), final=2.0, target=2.5)
    assert m.overshoot == 0.0 and m.peak_time is None
    assert m.rise_time == pytest.approx(tau * math.log(9), abs=1e-5)
    assert m.settling_time == pytest.approx(tau * math.log(50), abs=1e-5)
    assert m.steady_state_error == pytest.approx(0.5)


def test_a_decay_from_x0_and_a_transient_around_zero():
    t = np.arange(0, 10.0, 0.001)
    # x(t) = x0 e^{-t} cos(2t): a "step" from 3 to 0; the undershoot beyond 0 is the overshoot
    x = 3.0 * np.exp(-t) * np.cos(2 * t)
    m = signal_measures(t, x, final=0.0, target=0.0, label="x")
    tp = (math.pi - math.atan(0.5)) / 2                         # where x' = 0 after x < 0
    assert m.overshoot == pytest.approx(math.exp(-tp) * -math.cos(2 * tp), abs=1e-6)
    # v(t) = e^{-t} sin 2t starts at its final value: no overshoot or rise, settling on its peak
    v = np.exp(-t) * np.sin(2 * t)
    mv = signal_measures(t, v, final=0.0, target=0.0)
    assert mv.overshoot is None and mv.rise_time is None
    band = 0.02 * np.abs(v).max()
    k = np.flatnonzero(np.abs(v) > band)[-1]
    assert mv.settling_time == pytest.approx(t[k], abs=2e-3)


def test_a_signal_not_settled_in_the_run_and_one_without_steady_state():
    t = np.arange(0, 1.0, 0.01)
    m = signal_measures(t, 1 - np.exp(-t), final=1.0, target=1.0)
    assert m.settling_time == math.inf and m.rise_time is None    # 90 % not reached by t = 1
    none = signal_measures(t, np.exp(t), final=math.nan, target=0.0)
    assert none.overshoot is none.settling_time is none.steady_state_error is None


def test_run2_measures_the_states_of_a_regulator(models):
    """Model III from THESIS1's x0: each state, peak |u| per input in N; the measures
    recomputed here from RUN2's own samples."""
    r = run(models["III"])
    resp = r["RUN2"]
    m = resp.measures
    assert m.from_x0
    assert [(s.label, s.unit) for s in m.signals] == [("x", "m"), ("x'", "m/s"), ("y", "m"),
                                                      ("y'", "m/s")]
    # peak |u| = max_k |K x_k|, x_k = e^{(A + B K) k dt} x0 stepped by scipy's expm
    K = r["GAIN"].K
    Phi = scipy.linalg.expm(r["COE"].A_closed * resp.dt)
    x_k, peak = np.array(resp.x0, dtype=float), np.abs(K @ resp.x0)
    for _ in range(len(resp.t) - 1):
        x_k = Phi @ x_k
        peak = np.maximum(peak, np.abs(K @ x_k))
    np.testing.assert_allclose(m.u_peak, peak, rtol=1e-9)
    assert m.input_units == ("N", "N")
    x = m.signals[0]
    assert x.initial == resp.x0[0] and x.final == 0.0 and x.steady_state_error == 0.0
    dev = np.abs(resp.x[:, 0])
    k = np.flatnonzero(dev > 0.02 * abs(resp.x0[0]))[-1]
    assert resp.t[k] <= x.settling_time <= resp.t[k + 1]
    text = next(s.value for s in sections(resp) if s.heading == "STEP MEASURES")
    assert f"peak |u|: u1 = {peak[0]:.6g} N, u2 = {peak[1]:.6g} N" in text
    assert f"{peak[0]:.6g}, {peak[1]:.6g}" == "411.066, 382.714"


def test_an_unstable_loop_has_no_step_measures():
    m = parse_models('[[model]]\nname = "u"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n'
                     'poles = [1, -2]\nrun2 = { dt = 0.01, steps = 100 }\n')[0]
    meas = run(m)["RUN2"].measures
    assert all(s.overshoot is None and s.settling_time is None for s in meas.signals)
    assert meas.notes[0].code == "no-steady-state" and meas.notes[0].stage == "RUN2"


# -- observer speeds ---------------------------------------------------------------------------

def test_noise_gains_against_scipy():
    rng = np.random.default_rng(7)
    F = rng.standard_normal((4, 4)) - 4 * np.eye(4)
    assert np.all(np.linalg.eigvals(F).real < 0)
    L = rng.standard_normal((4, 2))
    # G(0) = ∫ e^{Ft} L dt (= −F⁻¹ L), by quadrature of scipy's expm
    G0, _ = scipy.integrate.quad_vec(lambda t: scipy.linalg.expm(F * t) @ L, 0, 40.0,
                                     epsabs=1e-13)
    assert noise_dc_gain(F, L) == pytest.approx(np.linalg.norm(G0, 2), rel=1e-9)
    X = scipy.linalg.solve_continuous_lyapunov(F, -L @ L.T)
    assert noise_h2(F, L) == pytest.approx(math.sqrt(np.trace(X)), rel=1e-10)
    assert noise_h2(np.diag([1.0, -1.0]), np.ones((2, 1))) == math.inf


def test_observer_speeds_on_model_iii_with_sensors(models):
    comp = observer_speeds(models["III-sensors"], [2, 5, 10])
    labels = [r.label for r in comp.rows]
    assert labels == ["none", "given", "2", "5", "10"]
    by = {r.label: r for r in comp.rows}
    for s in (2, 5, 10):
        row = by[f"{s:g}"]
        again = run(models["III-sensors"].with_values(observer={"speed": s}))
        assert row.norm_L == pytest.approx(np.linalg.norm(again["OBS"].L), rel=1e-14)
        # the observer it measured places s·p: A − L C's eigenvalues, computed here
        A, C = again["ABMAT"].A, again["ABMAT"].C
        placed = np.linalg.eigvals(A - again["OBS"].L @ C)
        for p in comp.poles:
            assert np.min(np.abs(placed - s * p)) < 1e-9 * abs(s * p)
        assert row.u_peak == pytest.approx(np.abs(again["RUN2"].u).max(), rel=1e-14)
        F, L = again["OBS"].A_observer, again["OBS"].L      # H2 = √tr X, F X + X Fᵀ = −L Lᵀ
        X = scipy.linalg.solve_continuous_lyapunov(F, -L @ L.T)
        assert row.noise_h2 == pytest.approx(math.sqrt(np.trace(X)), rel=1e-9)
    # a faster observer settles its estimate sooner
    assert by["2"].estimate_settling > by["5"].estimate_settling > by["10"].estimate_settling
    # the given observer poles keep the rotor's 141 rad/s: a far smaller gain than any speed
    assert by["given"].norm_L < by["10"].norm_L / 10
    assert by["none"].L is None and math.isnan(by["none"].norm_L)
    from thesis1.present.compare import speeds_text

    text = speeds_text(comp)
    assert text.splitlines()[1].split() == ["speed", "‖L‖", "noise", "DC", "noise", "H2",
                                            "estimate", "ts", "response", "ts", "peak", "|u|",
                                            "status"]


def test_observer_speeds_from_rest_use_the_error_dynamics(models):
    """The double integrator tracks r from x = x̂ = 0: the error stays 0 in RUN2, so the
    estimate's settling is that of e' = (A − L C) e from RUN1's x0 = (1, 0)."""
    comp = observer_speeds(models["double-integrator"], [5])
    row = next(r for r in comp.rows if r.label == "5")
    F = np.array([[0.0, 1.0], [0.0, 0.0]]) - row.L @ np.array([[1.0, 0.0]])
    t = np.arange(0, 10.0 + 1e-9, 0.05)[:141]
    e = np.array([scipy.linalg.expm(F * s) @ [1.0, 0.0] for s in t])
    norms = np.linalg.norm(e, axis=1)
    k = np.flatnonzero(norms > 0.02 * norms.max())[-1]
    assert t[k] <= row.estimate_settling <= t[k + 1]
    assert any(n.code == "estimate-from-x0" for n in row.notes)


def test_parse_speeds():
    assert parse_speeds("2, 5,10") == (2.0, 5.0, 10.0)
    with pytest.raises(ValueError, match="got 'x'"):
        parse_speeds("2,x")
    with pytest.raises(ValueError, match="positive number, got '-1'"):
        parse_speeds("-1")


def test_cli_compare_observer_speeds(capsys):
    code = main(["compare", str(MODELS_TOML), "--model", "III-sensors",
                 "--observer-speeds", "2,5", "--format", "json"])
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    doc = json.loads(out)
    rows = doc["observer_speeds"][0]["rows"]
    assert [r["label"] for r in rows] == ["none", "given", "2", "5"]
    assert len(rows[3]["L"]) == 4 and len(rows[3]["L"][0]) == 2
    code = main(["compare", str(MODELS_TOML), "--model", "III", "--observer-speeds", "5"])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert err == (f"thesis1: {MODELS_TOML}: model 'III': --observer-speeds: no output matrix "
                   f"C: no observer to compare\n")
    with pytest.raises(SystemExit) as e:
        main(["compare", str(MODELS_TOML), "--observer-speeds", "2,x"])
    assert e.value.code == 2
    assert capsys.readouterr().err.endswith(
        "argument --observer-speeds: expected positive numbers separated by commas, got 'x'\n")
