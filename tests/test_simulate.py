"""RUN1 and RUN2: exact propagation against scipy's solve_ivp, THESIS1's defaults, overflow."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from thesis_data import K1_PRINTED
from thesis1.simulate import propagate
from thesis1.stages import run


def reference_solution(A, x0, t, forcing=None):
    f = np.zeros(len(x0)) if forcing is None else forcing
    sol = solve_ivp(lambda _t, x: A @ x + f, (t[0], t[-1]), x0, t_eval=t, method="DOP853",
                    rtol=1e-13, atol=1e-30)
    assert sol.success
    return sol.y.T


def test_run1_agrees_with_solve_ivp(models):
    r = run(models["I"], until="RUN1")
    resp = r["RUN1"]
    expected = reference_solution(r["ABMAT"].A, resp.x0, resp.t)
    scale = np.abs(expected).max(axis=0)
    assert np.max(np.abs(resp.x - expected) / scale) < 1e-9


def test_run2_agrees_with_solve_ivp(models):
    r = run(models["III"], 2)
    resp = r["RUN2"]
    n = 201                                     # the first 20 s, where the states are large
    expected = reference_solution(r["COE"].A_closed, resp.x0, resp.t[:n])
    scale = np.abs(expected).max(axis=0)
    assert np.max(np.abs(resp.x[:n] - expected) / scale) < 1e-9


def test_propagate_with_a_constant_input_against_solve_ivp():
    rng = np.random.default_rng(3)
    A = rng.normal(size=(4, 4)) - 2 * np.eye(4)
    f = rng.normal(size=4)
    x0 = rng.normal(size=4)
    traj = propagate(A, x0, 0.05, 2000, forcing=f)
    expected = reference_solution(A, x0, traj.t, f)
    assert np.max(np.abs(traj.x - expected)) < 1e-10 * np.abs(expected).max()
    # The steady state of ẋ = A x + f.
    np.testing.assert_allclose(traj.x[-1], -np.linalg.solve(A, f), atol=1e-5)


def test_thesis_defaults_and_the_swapped_start(models):
    """RUN1: dt 0.01 s, 30 steps, x0 = (c sin φ, 0, c cos φ, 0); RUN2: dt 0.1 s, 5000 steps,
    x0 = (c cos φ, 0, c sin φ, 0) — THESIS1 swaps sin and cos between the two."""
    r = run(models["III"])
    c, phi = 0.0009, 45.0                       # φ as THESIS1 used it: 45 rad
    r1, r2 = r["RUN1"], r["RUN2"]
    assert (r1.dt, r1.steps, len(r1.t)) == (0.01, 30, 31)
    assert (r2.dt, r2.steps, len(r2.t)) == (0.1, 5000, 5001)
    np.testing.assert_allclose(r1.x0, [c * math.sin(phi), 0, c * math.cos(phi), 0])
    np.testing.assert_allclose(r2.x0, [c * math.cos(phi), 0, c * math.sin(phi), 0])
    assert r2.t[-1] == pytest.approx(500.0)


def test_run2_control_effort_is_K_x(models):
    r = run(models["III"], 2)
    resp = r["RUN2"]
    u = resp.x @ r["GAIN"].K.T
    np.testing.assert_allclose(resp.u, u)
    np.testing.assert_allclose(resp.u_peak, np.abs(u).max(axis=0))
    # At t = 0 the effort is K x0 exactly.
    np.testing.assert_allclose(resp.u[0], r["GAIN"].K @ resp.x0)


def test_overriding_run_settings(models):
    m = models["III"].with_values(run1={"dt": 0.002, "steps": 7, "x0": [1e-4, 0, 0, 0]})
    r1 = run(m, until="RUN1")["RUN1"]
    assert len(r1.t) == 8 and r1.t[-1] == pytest.approx(0.014)
    np.testing.assert_array_equal(r1.x0, [1e-4, 0, 0, 0])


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
    w = bad["RUN2"].warnings
    assert len(w) == 1 and w[0].startswith("RUN2: the response overflows at t = ")
    assert "unstable poles: 1.885±3.945j" in w[0]
    assert any("RUN2: the response overflows" in x for x in bad.warnings)
    assert bad.ok          # the poles were placed as asked: the check passes, RUN2 warns


def test_expm_agrees_with_scipy():
    """thesis1's numpy-only expm (Higham 2005; Al-Mohy & Higham 2009 scaling) against scipy's."""
    import math

    from scipy.linalg import expm as scipy_expm

    from thesis1.simulate import _C27, expm

    assert _C27 == pytest.approx(math.factorial(13) ** 2 /
                                 (math.factorial(26) * math.factorial(27)), rel=1e-15)
    rng = np.random.default_rng(11)
    for n in (1, 2, 4, 7):
        for scale in (1e-3, 1.0, 30.0):
            A = rng.normal(size=(n, n)) * scale
            np.testing.assert_allclose(expm(A), scipy_expm(A), rtol=1e-12,
                                       atol=1e-13 * np.abs(scipy_expm(A)).max())
    np.testing.assert_array_equal(expm(np.zeros((3, 3))), np.eye(3))


def test_expm_of_the_rotor_is_not_overscaled(models):
    """The rotor's A·dt has ‖A‖₁ ≈ 200 but spectral radius 1.4: scaling by ‖A‖ alone would
    square six times and lose two digits; the ‖A^k‖^{1/k} scaling keeps e^{A dt} to 1e-14."""
    from scipy.linalg import expm as scipy_expm

    from thesis1.simulate import expm

    for name in ("I", "II", "III", "IV"):
        A = run(models[name], until="ABMAT")["ABMAT"].A * 0.01
        E = scipy_expm(A)
        assert np.abs(expm(A) - E).max() <= 1e-14 * np.abs(E).max(), name


def test_overflow_is_judged_relative_to_the_start():
    """x0 = (1e101, 0) on a stable system is a large start, not an overflow (issue 12.6): the
    response decays like e^{−t/2} and is propagated to the end; an unstable one still stops."""
    from thesis1.simulate import propagate

    A = np.array([[0.0, 1.0], [-1.0, -1.0]])
    traj = propagate(A, [1e101, 0.0], 0.1, 100)
    assert traj.overflow_at is None and len(traj.t) == 101
    from scipy.linalg import expm as scipy_expm

    assert np.allclose(traj.x[-1], scipy_expm(A * 10.0) @ [1e101, 0.0], rtol=1e-10)
    grow = propagate(np.array([[0.0, 1.0], [1.0, 0.0]]), [1e101, 0.0], 1.0, 1000)
    # e^t passes 1e100 × 1e101 (the scale of x0 times OVERFLOW_LIMIT) at t = ln(1e100) ≈ 230.3
    assert grow.overflow_at == 231.0


def test_an_ill_conditioned_stable_loop_does_not_make_up_an_overflow():
    """direct on Model III, set 2: κ(V) ≈ 4.5e9 but every pole is stable. Filling the samples
    by squaring (Φ^{2k} = (Φ^k)²) amplified rounding past 1e100 at t = 53 s; successive
    products follow the solution — checked against a 50-digit e^{A t} x0 (mpmath) — to the 1 %
    that e^{A dt} itself allows at this conditioning, which RUN2 says."""
    import mpmath as mp

    from thesis1.model import bundled_models_path, load_models
    from thesis1.stages import run

    III = next(m for m in load_models(bundled_models_path()) if m.name == "III")
    r = run(III.with_values(method="direct"), 2)
    resp, A = r["RUN2"], r["COE"].A_closed
    assert resp.trajectory.overflow_at is None and len(resp.t) == 5001
    mp.mp.dps = 50
    Am, x0 = mp.matrix(A.tolist()), mp.matrix(resp.x0.tolist())
    scale = np.abs(resp.x).max()
    for k in (10, 50, 100, 200):
        exact = mp.expm(Am * mp.mpf(k) / 10) * x0
        exact = np.array([float(exact[i]) for i in range(4)])
        assert np.abs(resp.x[k] - exact).max() < 0.02 * scale
    assert np.abs(resp.x[-1]).max() < 1e-12 * scale
    assert any(w.startswith("RUN2: e^(A dt) is ill-conditioned (condition number ")
               for w in resp.warnings)
    # the thesis's own gain: no such warning
    assert not any("ill-conditioned" in w for w in run(III, 2)["RUN2"].warnings)


def test_expm_condition_against_the_frechet_derivative_of_scipy():
    """κ_exp(X) = ‖L(X)‖ ‖X‖ / ‖e^X‖: the estimate (a few random directions) is a lower bound
    within a small factor of scipy's expm_cond (the exact Kronecker form)."""
    from scipy.linalg import expm_cond

    from thesis1.simulate import expm_condition

    rng = np.random.default_rng(5)
    for X in (rng.standard_normal((4, 4)), np.array([[0.0, 1.0], [0.0, 0.0]]) * 0.05,
              np.array([[-1.0, 1e4], [0.0, -2.0]])):
        exact = expm_cond(X)
        estimate = expm_condition(X)
        assert exact / 10 <= estimate <= exact * 1.0001


def test_overflow_is_found_at_its_sample_between_two_growth_checks():
    """x' = x from x0 = 1 passes OVERFLOW_LIMIT (1e100) at t = ln(1e100) = 230.2585…: with
    dt = 0.01 the first sample past it is k = 23026, which the block propagation (blocks of 316
    samples, growth checked every 8 blocks) must find exactly, keeping every sample before it."""
    import math

    from thesis1.simulate import OVERFLOW_LIMIT, propagate

    traj = propagate(np.array([[1.0]]), [1.0], 0.01, 100_000)
    first = math.floor(math.log(OVERFLOW_LIMIT) / 0.01) + 1
    assert first == 23026 and first % 316 and first % (8 * 316)   # inside a block and a check
    assert traj.overflow_at == pytest.approx(first * 0.01) and len(traj.t) == first
    assert traj.x[-1, 0] <= OVERFLOW_LIMIT < math.exp(first * 0.01)
    assert np.allclose(traj.x[:, 0], np.exp(traj.t), rtol=1e-9)
