"""COM, TMAT, ATRA, SEIG, DEIG and GAIN one by one, each against what §2.4 says it must give,
computed here without thesis1.canonical: rank increments of [B, AB, …] for the indices, the
companion structure of Â and B̂ (eq. 2.64–2.65), eq. 2.74 as a residual."""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.stages import run
from thesis_data import system_model


@pytest.fixture(scope="module", params=[(5, 2, 3), (6, 3, 4), (4, 1, 5)])
def case(request):
    n, m, seed = request.param
    rng = np.random.default_rng(seed)
    A, B = rng.standard_normal((n, n)), rng.standard_normal((n, m))
    poles = -np.arange(1.0, n + 1)
    return A, B, poles, run(system_model(A, B, poles))


def test_com_Q_and_the_indices_from_rank_increments(case):
    A, B, _, r = case
    n, m = B.shape
    com = r["COM"]
    Q = np.column_stack([np.linalg.matrix_power(A, j) @ B[:, i]
                         for i in range(m) for j in range(n)])
    assert np.allclose(com.Q, Q)
    # Kronecker: #{i : p_i ≥ k} = rank[B … A^{k−1}B] − rank[B … A^{k−2}B] (rows scheme)
    ranks = [0] + [np.linalg.matrix_rank(np.column_stack(
        [np.linalg.matrix_power(A, j) @ B for j in range(k)])) for k in range(1, n + 1)]
    for k in range(1, n + 1):
        assert sum(p >= k for p in com.indices) == ranks[k] - ranks[k - 1]
    P = np.column_stack([np.linalg.matrix_power(A, j) @ B[:, i]
                         for i, p in enumerate(com.indices) for j in range(p)])
    assert np.allclose(com.P, P)


def test_tmat_e_rows_pick_the_last_vector_of_each_chain(case):
    _, _, _, r = case
    com, tm = r["COM"], r["TMAT"]
    k = np.cumsum([p for p in com.indices if p])
    # e_i = row k_i of P⁻¹ (eq. 2.62): e_i P is the unit row k_i
    assert np.allclose(tm.e @ com.P, np.eye(len(com.P))[k - 1], atol=1e-9)


def test_atra_is_in_companion_form(case):
    A, B, _, r = case
    at, T = r["ATRA"], r["TMAT"].T
    assert np.allclose(at.A_hat @ T, T @ A, atol=1e-8 * np.linalg.norm(A))
    k = set(np.cumsum([p for p in r["COM"].indices if p]).tolist())
    n = A.shape[0]
    for row in range(1, n + 1):
        if row not in k:                   # eq. 2.64: the chain rows are unit rows …
            assert np.allclose(at.A_hat[row - 1], np.eye(n)[row], atol=1e-9)
            assert np.allclose(at.B_hat[row - 1], 0, atol=1e-9)   # … and see no input
    rows = sorted(k)
    Bm = at.B_hat[[x - 1 for x in rows]]
    assert np.allclose(np.tril(Bm, -1), 0, atol=1e-9) and np.allclose(np.diag(Bm), 1)


def test_seig_rows_are_the_cumulative_indices(case):
    _, _, _, r = case
    assert list(r["SEIG"].rows) == np.cumsum([p for p in r["COM"].indices if p]).tolist()
    assert np.array_equal(r["SEIG"].A_rows, r["ATRA"].A_hat[[k - 1 for k in r["SEIG"].rows]])


def test_deig_companion_has_the_poles_and_their_coefficients(case):
    _, _, poles, r = case
    d = r["DEIG"]
    assert np.allclose(d.coefficients, np.poly(poles))
    assert np.allclose(sorted(np.linalg.eigvals(d.desired).real), sorted(poles), rtol=1e-8)
    assert np.allclose(d.desired[-1], -np.poly(poles)[1:][::-1])


def test_gain_solves_eq_2_74_and_K_is_K_hat_T(case):
    _, _, _, r = case
    s, d, g = r["SEIG"], r["DEIG"], r["GAIN"]
    n_bar = r["COM"].rank
    assert np.allclose(s.A_rows[:, :n_bar] + s.B_rows @ g.K_hat[:, :n_bar], d.desired_rows)
    assert np.allclose(g.K, g.K_hat @ r["TMAT"].T)


def test_coe_reports_what_the_eigenvalues_say_and_blocks_do_better(case):
    A, B, poles, r = case
    eig = np.linalg.eigvals(A + B @ r["GAIN"].K)
    worst = max(min(abs(eig - p)) / abs(p) for p in poles)   # nearest: a lower bound
    assert r["COE"].max_pole_error >= worst * (1 - 1e-9) or r["COE"].high_precision
    # ok exactly when the reported error (eig's, or where eig over-reports the 34-digit
    # eigenvalues' — issue 19, item 5) is within 1e-9
    coe = r["COE"]
    assert (coe.status == "ok") == (coe.max_pole_error <= 1e-9)
    if coe.high_precision:
        assert coe.eig_error > 1e-9
    blocks = run(system_model(A, B, poles, desired_form="blocks"))
    assert blocks["COE"].max_pole_error <= max(r["COE"].max_pole_error, 1e-12)


def test_validation_and_com_share_one_system_and_one_crate():
    """The System is built once, when the model is validated, and the pipeline uses that same
    object and the crate search validation made (issue 8.2)."""
    from thesis1.models import bundled_models_path, load_models

    model = next(m for m in load_models(bundled_models_path()) if m.name == "III")
    r = run(model, 2)
    assert r.system is model.system
    assert r["COM"].crate is model.system.crate(model.selection)
    assert r["ABMAT"].A is model.system.A
