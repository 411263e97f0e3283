"""thesis1.simulate: exact propagation against scipy's solve_ivp, expm against scipy's, the
condition estimate against scipy's expm_cond, overflow judged and found at its sample. (RUN1 and
RUN2 through the stages: tests/stages/test_run1.py, test_run2.py.)"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.reference import reference_solution
from thesis1.simulate import propagate
from thesis1.stages import run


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


def test_expm_of_the_rotor_is_accurate_to_its_conditioning(models):
    """The rotor's A·dt has ‖A‖₁ ≈ 200 but spectral radius 1.4 (the ‖A^k‖^{1/k} scaling squares
    less than ‖A‖ would). e^{A dt} against a 40-digit one (mpmath) to within κ_exp·u, the
    accuracy its conditioning allows (1.3e-13 – 4.4e-13 here; measured 2e-16 – 1.3e-14, the
    last digits differing between OpenBLAS kernels)."""
    import mpmath as mp

    from thesis1.simulate import expm, expm_condition

    mp.mp.dps = 40
    for name in ("I", "II", "III", "IV"):
        A = run(models[name], until="ABMAT")["ABMAT"].A * 0.01
        exact = np.array(mp.expm(mp.matrix(A.tolist())).tolist(), dtype=float)
        bound = expm_condition(A) * 2.0 ** -53
        assert np.abs(expm(A) - exact).max() <= bound * np.abs(exact).max(), name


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


def test_the_schur_path_is_taken_only_when_e_to_the_A_dt_is_ill_conditioned(models):
    """The thesis's closed loops (κ_exp ≈ 0.5–25) are propagated by plain powers of Φ, with no
    accuracy estimate; a non-normal A (κ_exp ≈ 5e7) goes through the Schur basis and its
    samples follow a 50-digit e^{A t} x0 (mpmath) to within the accuracy it states."""
    import mpmath as mp

    from thesis1.simulate import SCHUR_CONDITION

    r = run(models["III"], 2)
    plain = propagate(r["COE"].A_closed, r["RUN2"].x0, 0.1, 500)
    assert plain.condition < 100 and plain.accuracy is None
    A = np.array([[-1.0, 3e4, 0.0], [0.0, -2.0, 3e4], [0.0, 0.0, -3.0]])
    x0 = np.array([0.0, 0.0, 1e-8])
    traj = propagate(A, x0, 0.05, 200)
    assert traj.condition > SCHUR_CONDITION and traj.accuracy is not None
    mp.mp.dps = 50
    Phi = mp.expm(mp.matrix(A.tolist()) * mp.mpf(0.05))
    cur, exact = mp.matrix(x0.tolist()), [x0]
    for _ in range(200):
        cur = Phi * cur
        exact.append([float(cur[i]) for i in range(3)])
    exact = np.array(exact)
    error = np.abs(traj.x - exact).max() / np.abs(exact).max()
    # the estimate assumes the Schur form's normwise backward error, which reaches the zeros
    # below this A's diagonal: it overstates (about 2e-3) an error that is at round-off here
    assert error < 1e-13 and error <= traj.accuracy < 1e-2


def test_expm_condition_needs_no_random_generator_and_is_the_same_each_call():
    """The probe directions are fixed pseudo-random matrices: computing κ_exp loads no
    numpy.random (a batch run pays ~17 ms to import it), and the estimate repeats exactly."""
    import subprocess
    import sys

    code = ("import sys, numpy as np\n"
            "from thesis1.simulate import expm_condition\n"
            "X = np.array([[-1.0, 1e4], [0.0, -2.0]])\n"
            "a, b = expm_condition(X), expm_condition(X)\n"
            "assert a == b and a > 1e3, (a, b)\n"
            "print('numpy.random' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_the_probe_directions_are_spread_like_uniform_draws():
    """SplitMix64's entries: uniform on [−1, 1) (mean ≈ 0, variance ≈ 1/3 over 10⁴
    entries), different for each sample index, and never two equal rows."""
    from thesis1.simulate import probe

    P = probe(100, 0)
    assert P.min() >= -1.0 and P.max() < 1.0
    assert abs(P.mean()) < 0.02 and abs(P.var() - 1 / 3) < 0.02
    assert not np.array_equal(probe(100, 1), P)
    assert len({row.tobytes() for row in P}) == 100
