"""RUN2: the closed-loop response against scipy's solve_ivp and a 50-digit reference (mpmath) on an
ill-conditioned loop, the control effort K x, overflow; and poles from specifications (the
lecture's second-order formulas): RUN2 measures what they give, and an independent simulation
(scipy.signal.lsim, and the closed form of the second-order step) agrees."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.optimize
import scipy.signal

from tests.reference import reference_solution
from thesis1.model import parse_models
from thesis1.stages import run
from thesis1.present.results import sections, summary, to_json
from tests.thesis_data import K1_PRINTED
from thesis1.simulate import propagate


def model(specs: str, A="[[0, 1], [0, 0]]", B="[[0], [1]]", C="[[1, 0]]",
          run2="{ dt = 0.01, steps = 800, reference = 1.0 }"):
    return parse_models(f'[[model]]\nname = "m"\nA = {A}\nB = {B}\nC = {C}\n'
                        f'specs = {specs}\nrun2 = {run2}\n')[0]


def step_of(r):
    """The reference step of the closed loop, simulated by scipy: (A + B K, B k_r, C, 0)."""
    s = r.system
    Acl = s.A + s.B @ r["GAIN"].K
    sys = scipy.signal.StateSpace(Acl, s.B @ r["COE"].k_r, s.C, np.zeros((1, 1)))
    t = np.linspace(0.0, r["RUN2"].t[-1], 80001)
    _, y, _ = scipy.signal.lsim(sys, np.ones_like(t), t)
    return t, y


def settling_of(t, y, final=1.0, band=0.02):
    """The last time |y − final| > band·|final|, on a fine grid (the test's own measure)."""
    outside = np.flatnonzero(np.abs(y - final) > band * abs(final))
    return float(t[outside[-1] + 1])


def test_double_integrator_overshoot_10_settling_4(models):
    m = models["double-integrator-specs"]
    zeta = -math.log(0.1) / math.sqrt(math.pi ** 2 + math.log(0.1) ** 2)
    wn = 4 / (zeta * 4.0)
    sigma, wd = zeta * wn, wn * math.sqrt(1 - zeta ** 2)
    assert sigma == pytest.approx(1.0, rel=1e-15) and wd == pytest.approx(1.36438, abs=5e-6)
    r = run(m)
    assert r.ok
    np.testing.assert_allclose(sorted(r["DEIG"].poles, key=lambda p: p.imag),
                               [complex(-sigma, -wd), complex(-sigma, wd)], rtol=1e-14)
    np.testing.assert_allclose(sorted(r["COE"].eigenvalues, key=lambda p: p.imag),
                               [-1 - 1.364j, -1 + 1.364j], atol=5e-4)
    # the step as RUN2 measures it …
    y1 = r["RUN2"].measures.signals[0]
    assert y1.label == "y1" and y1.final == pytest.approx(1.0, rel=1e-14)
    assert y1.overshoot == pytest.approx(0.10, abs=0.005)
    assert y1.settling_time == pytest.approx(3.5, abs=0.05)
    assert y1.steady_state_error == pytest.approx(0.0, abs=1e-14)
    # … against scipy's simulation measured here, on a grid 100 times finer …
    t, y = step_of(r)
    assert y1.overshoot == pytest.approx(y.max() - 1.0, abs=2e-5)
    assert y1.settling_time == pytest.approx(settling_of(t, y), abs=2e-3)
    # … and against the closed form y = 1 − e^{−σt}(cos ωd t + σ/ωd sin ωd t)
    assert y1.overshoot == pytest.approx(math.exp(-math.pi * sigma / wd), abs=1e-5)
    err = lambda s: math.exp(-sigma * s) * math.hypot(1.0, sigma / wd)  # the envelope
    dev = lambda s: -math.exp(-sigma * s) * (math.cos(wd * s) + sigma / wd * math.sin(wd * s))
    # the last crossing of |y − 1| = 0.02: on the downswing after the second extremum
    last = scipy.optimize.brentq(lambda s: abs(dev(s)) - 0.02, 3.2, 3.8)
    assert err(last) > 0.02 and y1.settling_time == pytest.approx(last, abs=1e-3)


def test_spec_against_achieved_side_by_side(models):
    r = run(models["double-integrator-specs"])
    rows = {row.quantity: row for row in r["RUN2"].measures.specs}
    assert list(rows) == ["overshoot", "settling time", "rise time"]
    os_, ts, tr = rows["overshoot"], rows["settling time"], rows["rise time"]
    assert (os_.spec, os_.given, os_.met) == (0.1, True, True)
    assert os_.achieved == pytest.approx(0.1, abs=0.005)
    assert (ts.spec, ts.given, ts.met) == (4.0, True, True)
    assert ts.achieved == pytest.approx(3.5, abs=0.05)
    # the rise time was not specified: the second-order figure τ_r(ζ)/ωn, found here by brentq
    zeta = -math.log(0.1) / math.sqrt(math.pi ** 2 + math.log(0.1) ** 2)
    wn = 1 / zeta
    beta = math.sqrt(1 - zeta ** 2)
    y = lambda s: 1 - math.exp(-zeta * s) * (math.cos(beta * s) + zeta / beta * math.sin(beta * s))
    tau = (scipy.optimize.brentq(lambda s: y(s) - 0.9, 0, math.pi / beta)
           - scipy.optimize.brentq(lambda s: y(s) - 0.1, 0, math.pi / beta))
    assert tr.given is False and tr.spec == pytest.approx(tau / wn, rel=1e-9)
    assert tr.achieved == pytest.approx(tau / wn, rel=2e-3)
    text = next(s.value for s in sections(r["RUN2"])
                if s.heading == "SPECIFICATIONS AGAINST ACHIEVED")
    assert "overshoot                10 %" in text and "* implied by ζ and ωn" in text
    assert r["RUN2"].warnings == ()
    assert to_json(r["RUN2"])["measures"]["specs"][0] == {
        "quantity": "overshoot", "unit": "", "spec": 0.1, "given": True,
        "achieved": os_.achieved, "signal": "y1", "met": True}


def test_a_zero_the_formulas_ignore_misses_the_specs_and_says_so():
    """y = x1 + x2 puts a zero at −1 beside the poles −1 ± 1.364j: the step overshoots 43 %
    and settles in 4.3 s, not the 10 % and 4 s asked for; RUN2 warns with both figures."""
    r = run(model("{ overshoot = 0.1, settling_time = 4.0 }", C="[[1, 1]]",
                  run2="{ dt = 0.01, steps = 1500, reference = 1.0 }"))
    t, y = step_of(r)
    overshoot, settling = y.max() - 1.0, settling_of(t, y)
    assert overshoot > 0.1 + 0.005 and settling > 4.0 * 1.05      # the oracle: real misses
    rows = {row.quantity: row for row in r["RUN2"].measures.specs}
    assert rows["overshoot"].met is False and rows["settling time"].met is False
    assert rows["overshoot"].achieved == pytest.approx(overshoot, abs=2e-5)
    assert rows["settling time"].achieved == pytest.approx(settling, abs=2e-3)
    assert [(f.stage, f.code, dict(f.values)) for f in r["RUN2"].warnings] == [
        ("RUN2", "spec-missed", {"quantity": "overshoot", "unit": "", "signal": "y1",
                                 "achieved": rows["overshoot"].achieved, "spec": 0.1}),
        ("RUN2", "spec-missed", {"quantity": "settling time", "unit": "s", "signal": "y1",
                                 "achieved": rows["settling time"].achieved, "spec": 4.0})]
    assert all(w in r.warnings for w in r["RUN2"].warnings)
    assert r.ok                                  # the poles are placed: COE's check passes


def test_zeta_and_wn_and_the_rise_time():
    r = run(model("{ zeta = 0.5, wn = 2.0 }"))
    np.testing.assert_allclose(sorted(r["DEIG"].poles, key=lambda p: p.imag),
                               [complex(-1, -math.sqrt(3)), complex(-1, math.sqrt(3))],
                               rtol=1e-14)
    rows = r["RUN2"].measures.specs
    assert all(not row.given for row in rows) and r["RUN2"].warnings == ()
    os_ = rows[0]
    assert os_.spec == pytest.approx(math.exp(-math.pi * 0.5 / math.sqrt(0.75)), rel=1e-14)
    assert os_.achieved == pytest.approx(os_.spec, abs=1e-4)
    # a rise time asked for: ωn = τ_r(ζ)/t_r, and the step rises in t_r (measured by scipy)
    r = run(model("{ overshoot = 0.05, rise_time = 1.0 }"))
    t, y = step_of(r)
    t10, t90 = t[np.argmax(y >= 0.1)], t[np.argmax(y >= 0.9)]
    assert t90 - t10 == pytest.approx(1.0, abs=1e-3)
    tr = next(row for row in r["RUN2"].measures.specs if row.quantity == "rise time")
    assert tr.given and tr.met and tr.achieved == pytest.approx(1.0, abs=2e-3)


def test_run2_agrees_with_solve_ivp(models):
    r = run(models["III"], 2)
    resp = r["RUN2"]
    n = 201                                     # the first 20 s, where the states are large
    expected = reference_solution(r["COE"].A_closed, resp.x0, resp.t[:n])
    scale = np.abs(expected).max(axis=0)
    assert np.max(np.abs(resp.x[:n] - expected) / scale) < 1e-9

def test_run2_control_effort_is_K_x(models):
    r = run(models["III"], 2)
    resp = r["RUN2"]
    u = resp.x @ r["GAIN"].K.T
    np.testing.assert_allclose(resp.u, u)
    np.testing.assert_allclose(resp.u_peak, np.abs(u).max(axis=0))
    # At t = 0 the effort is K x0 exactly.
    np.testing.assert_allclose(resp.u[0], r["GAIN"].K @ resp.x0)

def test_an_overflowing_response_stops_and_names_the_unstable_poles(models):
    """The thesis's printed K1 is unstable: over RUN2's 500 s the response overflows."""
    r = run(models["III"], 1)
    A_cl = r["ABMAT"].A + r["ABMAT"].B @ np.array(K1_PRINTED)
    traj = propagate(A_cl, r["RUN2"].x0, 0.1, 5000)
    assert traj.overflow_at is not None and traj.overflow_at < 500
    assert np.all(np.isfinite(traj.x)) and np.abs(traj.x).max() <= 1e100
    assert len(traj.t) == len(traj.x) == round(traj.overflow_at / 0.1)
    # Through the stages: a model whose poles are unstable overflows the same way.
    bad = run(models["III"], poles=[complex(1.885, 3.945), complex(1.885, -3.945), -1, -2])
    (w,) = bad["RUN2"].warnings
    assert (w.stage, w.code) == ("RUN2", "overflow")
    assert w["at"] == bad["RUN2"].trajectory.overflow_at < 500
    (z,) = w["unstable"]                     # one of the pair, +Im: the placed 1.885 ± 3.945j
    assert z == pytest.approx(complex(1.885, 3.945), rel=1e-9)
    assert w in bad.warnings
    assert bad.ok          # the poles were placed as asked: the check passes, RUN2 warns

@pytest.mark.parametrize("pole_set", [1, 2])
def test_an_ill_conditioned_stable_loop_is_propagated_to_its_stated_accuracy(pole_set):
    """direct on Model III: κ(V) ≈ 4e9–4e10, κ_exp(A dt) ≈ 4e8–2e9, every pole stable.
    Stepping a double-precision e^{A dt} amplified its rounding along the trace (5–50 % of the
    peak, different on every OpenBLAS kernel; by squaring it made up an overflow at t = 53 s).
    In the Schur basis the samples follow a 50-digit e^{A t} x0 (mpmath) to within the accuracy
    that RUN2 states — its estimate from rounding-level perturbations of A — and that figure
    is small (2e-2 would not let the plain propagation's 5–56 % through)."""
    import mpmath as mp

    from thesis1.model import bundled_models_path, load_models
    from thesis1.stages import run

    III = next(m for m in load_models(bundled_models_path()) if m.name == "III")
    r = run(III.with_values(method="direct"), pole_set)
    resp, A = r["RUN2"], r["COE"].A_closed
    assert resp.trajectory.overflow_at is None and len(resp.t) == 5001
    traj = propagate(A, resp.x0, resp.dt, resp.steps)
    np.testing.assert_array_equal(traj.x, resp.x)
    assert traj.condition > 1e8 and traj.accuracy is not None and traj.accuracy < 2e-2
    mp.mp.dps = 50
    Phi = mp.expm(mp.matrix(A.tolist()) * mp.mpf(resp.dt))
    cur, exact = mp.matrix(resp.x0.tolist()), [resp.x0]
    for _ in range(resp.steps):
        cur = Phi * cur
        exact.append([float(cur[i]) for i in range(4)])
    exact = np.array(exact)
    peak = np.abs(exact).max()
    error = np.abs(resp.x - exact).max() / peak
    assert error <= traj.accuracy
    assert np.abs(resp.x[-1]).max() < 1e-12 * peak
    # RUN2 says so, with the figure rounded up (one digit)
    stated = next(w for w in resp.warnings if w.code == "ill-conditioned-expm")
    assert stated.stage == "RUN2" and stated["condition"] == traj.condition
    assert stated["accuracy"] == traj.accuracy and error <= stated["accuracy"]
    # the thesis's own gain: no such warning
    assert not any(w.code == "ill-conditioned-expm" for w in run(III, 2)["RUN2"].warnings)


def test_the_estimation_error_norm_is_the_error_recomputed_from_its_own_decay():
    """With an observer (x̂(0) = 0, so e(0) = x0), e(t) = e^{(A − L C) t} x0: its norm at each
    sample, computed here by scipy's expm, is RUN2's estimation_error_norm (and the JSON's)."""
    from scipy.linalg import expm

    m = parse_models('[[model]]\nname = "o"\nA = [[0, 1], [-2, -3]]\nB = [[0], [1]]\n'
                     'C = [[1, 0]]\npoles = [-2, -3]\nobserver_poles = [-6, -7]\n'
                     'run1 = { x0 = [1, 0] }\nrun2 = { dt = 0.05, steps = 60, x0 = [1, 0.5] }\n'
                     )[0]
    r = run(m)
    resp, obs = r["RUN2"], r["OBS"]
    x0 = np.array([1.0, 0.5])
    want = [np.linalg.norm(expm(obs.A_observer * t) @ x0) for t in resp.t]
    np.testing.assert_allclose(resp.estimation_error_norm, want, rtol=1e-10, atol=1e-14)
    np.testing.assert_array_equal(to_json(resp)["estimation_error_norm"],
                                  resp.estimation_error_norm)
    assert run(model("{ zeta = 0.5, wn = 2.0 }"))["RUN2"].estimation_error_norm is None
