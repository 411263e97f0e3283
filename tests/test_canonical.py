"""Numerical honesty: the companion form says when it loses digits, with the figure.

The figures asserted here are recomputed independently of thesis1 (numpy's cond of the
Vandermonde matrix, T rebuilt from eq. 2.61–2.63 by hand, the closed-loop eigenvalues paired by
sorting), and the controllability of the stiff systems is checked by the PBH test, not by the
crate search under test.  The speed/accuracy curves themselves are in benchmarks/
(bench_numerics.py, bench_placement.py): tests do not time anything.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from thesis1 import canonical
from thesis1.model import Model, load_models
from thesis1.poles import CONDITION_WARNING, POLE_WARNING
from thesis1.stages import run
from thesis1.present.stage_sections import coe_verdict

from tests.findings_helpers import codes

HINT = "blocks"             # try desired_form = "blocks", then method = "robust"
MODELS_TOML = Path(__file__).resolve().parent.parent / "data" / "models.toml"


def system_model(A, B, poles, **kw) -> Model:
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    return Model(name="sys", pole_sets=(tuple(complex(p) for p in poles),),
                 A=tuple(map(tuple, A.tolist())), B=tuple(map(tuple, B.tolist())), **kw)


def vandermonde_case(n: int):
    """ẋ = diag(1 … n) x + 1·u: P = [b, A b, …] is the Vandermonde matrix of 1 … n (eq. 2.55)."""
    lam = np.arange(1.0, n + 1)
    return np.diag(lam), np.ones((n, 1)), -lam


def independent_T(A, b):
    """T of eq. 2.61–2.63 for one input: e = last row of P⁻¹, T = [e; e A; …; e A^{n−1}]."""
    n = A.shape[0]
    P = np.vander(np.diag(A), increasing=True)
    e = np.linalg.inv(P)[-1]
    return np.vstack([e @ np.linalg.matrix_power(A, j) for j in range(n)])


def relative_errors_by_sorting(actual, desired):
    """Pole errors for real, well separated poles: pair the sorted lists."""
    a = np.sort(np.real(actual))
    d = np.sort(np.real(desired))
    assert np.max(np.abs(np.imag(actual))) < 1e-3 * np.max(np.abs(d))
    return np.abs(a - d) / np.abs(d)


# ---------------------------------------------------------------------------------------------
# The warnings carry the figure and the suggestion
# ---------------------------------------------------------------------------------------------

def test_ill_conditioned_P_and_T_are_reported_with_their_condition_numbers():
    A, B, poles = vandermonde_case(12)
    r = run(system_model(A, B, poles), until="TMAT")     # what COM and TMAT say; nothing after
    cond_P = np.linalg.cond(np.vander(np.arange(1.0, 13), increasing=True))
    cond_T = np.linalg.cond(independent_T(A, B))
    assert cond_P > CONDITION_WARNING and cond_T > CONDITION_WARNING
    digits_P = min(16, math.floor(math.log10(cond_P)))
    (p,) = r["COM"].warnings
    assert (p.stage, p.code, p["digits"], p["hint"]) == ("COM", "ill-conditioned-P", digits_P,
                                                         HINT)
    assert p["cond"] == pytest.approx(cond_P, rel=0.05)
    # T is itself computed in floating point from an ill-conditioned P: compare the figure
    # to one significant digit of the exponent.
    (t,) = r["TMAT"].warnings
    assert (t.stage, t.code, t["hint"]) == ("TMAT", "ill-conditioned-T", HINT)
    assert abs(math.log10(t["cond"]) - math.log10(cond_T)) < 0.5
    assert t["digits"] == min(16, math.floor(math.log10(t["cond"])))
    assert {("COM", "ill-conditioned-P"), ("TMAT", "ill-conditioned-T")} <= set(codes(r.warnings))


def exact_errors(A, B, K, poles, digits=60):
    """Each pole's relative miss by the eigenvalues of A + B K computed in 60 digits (the
    oracle; COE itself uses 34), paired by sorting."""
    import mpmath

    with mpmath.workdps(digits):
        M = mpmath.matrix(np.asarray(A).tolist()) + mpmath.matrix(np.asarray(B).tolist()) * \
            mpmath.matrix(np.asarray(K).tolist())
        ev = [complex(z) for z in mpmath.eig(M, left=False, right=False)]
    return relative_errors_by_sorting(np.array(ev), poles)


def test_pole_error_above_1e9_is_reported_with_the_figure_and_the_digits():
    A, B, poles = vandermonde_case(8)
    r = run(system_model(A, B, poles))
    K = r["GAIN"].K
    coe = r["COE"]
    worst = exact_errors(A, B, K, poles).max()
    assert POLE_WARNING < worst < 0.1          # lost digits, but not a failed run
    # eig in double precision over-reports it (issue 19, item 5): COE's figure is the exact one
    eig_worst = relative_errors_by_sorting(np.linalg.eigvals(A + B @ K), poles).max()
    assert coe.high_precision and coe.eig_error == pytest.approx(eig_worst, rel=0.06)
    assert eig_worst > 10 * worst
    assert coe.max_exact_error == pytest.approx(worst, rel=1e-6)
    # the figure is the worse of that and the rounding-level movement
    assert coe.max_pole_error == max(coe.max_exact_error, coe.max_rounding_error)
    (w,) = coe.warnings
    digits = math.floor(-math.log10(coe.max_pole_error))
    assert (w.code, w["error"], w["limit"], w["digits"]) == (
        "pole-error", coe.max_pole_error, POLE_WARNING, digits)
    assert w["residual"] == coe.max_residual
    # an alternative is suggested only when it was tried and found better: here neither is
    assert w["better"] == () and list(w["tried"]) == list(coe.alternatives) != []
    assert all(e >= coe.max_pole_error * (1 - 1e-6) for _, e in coe.alternatives)
    assert coe.status == "warning"
    assert w in r.warnings


def test_text_and_json_outputs_carry_the_warning(tmp_path):
    from thesis1.present.json import json_document
    from thesis1.present.text import text_report

    A, B, poles = vandermonde_case(8)
    r = run(system_model(A, B, poles))
    text = text_report([r], plots=False)
    assert "COE: largest relative pole error" in text and "no alternative tried" in text
    doc = json_document([r])
    assert any(w["stage"] == "COE" and "largest relative pole error" in w["message"]
               for w in doc["runs"][0]["warnings"])


def test_well_conditioned_case_has_no_warning():
    A, B, poles = vandermonde_case(4)             # 11 digits left: no warning
    r = run(system_model(A, B, poles))
    assert r.warnings == []
    assert r["COE"].max_pole_error < POLE_WARNING == 1e-9


def test_eig_over_reporting_is_not_a_lost_digit():
    """vandermonde_case(5): eig reports ~1e-9 (above or below it, by the CPU's kernel), but the
    exact closed loop of that K is 11 digits right (60-digit oracle): COE passes it, and where
    eig's own figure is above 1e-9 it checks in 34 digits and says both."""
    A, B, poles = vandermonde_case(5)
    r = run(system_model(A, B, poles))
    K = r["GAIN"].K
    eig_worst = relative_errors_by_sorting(np.linalg.eigvals(A + B @ K), poles).max()
    assert exact_errors(A, B, K, poles).max() < 1e-10
    coe = r["COE"]
    assert coe.status == "ok"
    if eig_worst > 1e-9:
        assert coe.high_precision and coe.eig_error > 1e-9
        assert "eig in double precision reported" in coe_verdict(coe)
    assert ("COE", "pole-error") not in codes(r.warnings)


def test_robust_method_is_not_told_to_use_robust():
    A, B, poles = vandermonde_case(8)
    r = run(system_model(A, B, poles, method="robust"))
    assert r["COM"].warnings == () and r["TMAT"].warnings == ()
    # its lost digits are said with the exact figure, and no other method is suggested
    # unless it was tried and found better (issue 19, item 5)
    coe = r["COE"]
    if coe.warnings:
        (w,) = coe.warnings
        assert w.code == "pole-error" and w["better"] == () and w["tried"] == ()
        assert coe.max_exact_error == pytest.approx(
            exact_errors(A, B, r["GAIN"].K, poles).max(), rel=1e-6)


@pytest.mark.parametrize("pole_set", [1, 2])
def test_thesis_models_have_no_numerical_warnings(pole_set):
    for model in load_models(MODELS_TOML)[:4]:
        r = run(model, pole_set)
        # RUN1's 0.01 s against 135–141 rad/s (Models I–III) is coarse sampling, not numerics
        # (tests/present/test_plots.py pins that warning); MARGINS's tiny gain margins are the
        # thesis K's robustness, not numerics (tests/stages/test_margins.py pins them)
        numerical = [f for f in codes(r.warnings)
                     if f != ("RUN1", "coarse-sampling") and f[0] != "MARGINS"]
        assert numerical == [], (model.name, numerical)
        assert r["COE"].max_pole_error < POLE_WARNING


# ---------------------------------------------------------------------------------------------
# The staircase rank tests: the same crate in exact arithmetic, the right one on stiff systems
# ---------------------------------------------------------------------------------------------

def pbh_controllable(A, B) -> bool:
    """PBH: rank [A − λI, B] = n at every eigenvalue λ (smallest singular value well above 0)."""
    n = A.shape[0]
    scale = max(np.linalg.norm(A, 2), np.linalg.norm(B, 2))
    for lam in np.linalg.eigvals(A):
        s = np.linalg.svd(np.hstack([A - lam * np.eye(n), B]), compute_uv=False)
        if s[-1] < 1e-10 * scale:
            return False
    return True


def stiff_system(n: int, m: int, seed: int):
    """Eigenvalues spread over five decades (−0.01 … −1000), random eigenvectors and B."""
    rng = np.random.default_rng(seed)
    lam = -np.logspace(-2, 3, n)
    V = rng.normal(size=(n, n))
    return V @ np.diag(lam) @ np.linalg.inv(V), rng.normal(size=(n, m))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_staircase_finds_stiff_systems_controllable_where_powers_do_not(seed):
    A, B = stiff_system(12, 2, seed)
    assert pbh_controllable(A, B)
    assert canonical.controllability_indices(A, B) == (6, 6)
    powers = canonical.controllability_indices(A, B, rank_test="powers")
    assert sum(powers) < 12          # the plain rank tests on A^j b_i call it uncontrollable


@pytest.mark.parametrize("n,m", [(4, 1), (6, 2), (7, 3), (8, 2)])
@pytest.mark.parametrize("selection", ["rows", "columns"])
def test_staircase_and_powers_agree_on_generic_systems(n, m, selection):
    rng = np.random.default_rng(100 * n + m)
    for _ in range(5):
        A, B = rng.normal(size=(n, n)), rng.normal(size=(n, m))
        stair = canonical.crate_search(A, B, selection)
        plain = canonical.crate_search(A, B, selection, rank_test="powers")
        assert stair.indices == plain.indices and stair.cells == plain.cells
        # generic indices: rows as even as possible (n/m rounded, first inputs longer);
        # columns: the first input takes all n states
        if selection == "rows":
            assert stair.indices == tuple(n // m + (i < n % m) for i in range(m))
        else:
            assert stair.indices == (n,) + (0,) * (m - 1)


@pytest.mark.parametrize("rank_test", ["staircase", "powers"])
def test_partially_controllable_system_has_the_known_rank(rank_test):
    # x = (4 states driven by 2 inputs, 2 states that neither B nor the first 4 reach): n̄ = 4, indices (2, 2) by rows, (4, 0) by columns.
    rng = np.random.default_rng(7)
    A = np.zeros((6, 6))
    A[:4, :4] = rng.normal(size=(4, 4))
    A[4:, 4:] = [[-1.0, 2.0], [-2.0, -1.0]]
    A[:4, 4:] = rng.normal(size=(4, 2))        # the controllable part may see the rest
    B = np.zeros((6, 2))
    B[:4] = rng.normal(size=(4, 2))
    assert canonical.controllability_indices(A, B, "rows", rank_test=rank_test) == (2, 2)
    assert canonical.controllability_indices(A, B, "columns", rank_test=rank_test) == (4, 0)


def test_thesis_rotor_indices_and_gain_are_unchanged():
    model = load_models(MODELS_TOML)[2]                     # Model III
    r = run(model)
    A, B = r["ABMAT"].A, r["ABMAT"].B
    assert canonical.controllability_indices(A, B) == (2, 2)
    assert canonical.controllability_indices(A, B, rank_test="powers") == (2, 2)
    # K places the first pole set exactly (closed-loop characteristic polynomial, eq. 2.51)
    desired = np.poly(model.pole_sets[0])
    assert np.allclose(np.poly(A + B @ r["GAIN"].K), desired.real, rtol=1e-9, atol=1e-9)
