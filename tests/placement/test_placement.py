"""The general engine: any n and m, repeated poles, partial controllability (hypothesis)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.signal import place_poles

from thesis1.canonical import crate_search
from thesis1.stages import run
from thesis1.present.results import to_json
from tests.thesis_data import system_model


def ackermann_by_hand(A, b, poles):
    """K of u = K x for a single input by Ackermann's formula (eq. 2.22):
    K = −e_nᵀ Q⁻¹ Δ(A), with Q = [b, A b, …] — written here independently of thesis1."""
    n = A.shape[0]
    Q = np.column_stack([np.linalg.matrix_power(A, k) @ b for k in range(n)])
    a = np.real(np.poly(poles))
    delta = sum(a[k] * np.linalg.matrix_power(A, n - k) for k in range(n + 1))
    e_n = np.zeros(n)
    e_n[-1] = 1
    return -(e_n @ np.linalg.solve(Q, delta))


def random_poles(rng, n):
    poles = []
    while len(poles) < n:
        if n - len(poles) >= 2 and rng.random() < 0.4:
            re, im = -rng.uniform(0.5, 3), rng.uniform(0.2, 2)
            poles += [complex(re, im), complex(re, -im)]
        else:
            poles.append(-rng.uniform(0.5, 4))
    return poles


def backward_error(Acl, p):
    """σ_min(p I − A_cl) / ‖A_cl‖: how far A_cl is from a matrix having p as an eigenvalue.

    Unlike |λ − p| it does not grow with the sensitivity of the eigenvalue, so it judges what
    the construction reached rather than what eig() can resolve."""
    n = Acl.shape[0]
    s = np.linalg.svd(p * np.eye(n) - Acl, compute_uv=False)
    return s[-1] / max(np.linalg.norm(Acl, 2), abs(p), 1.0)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(2, 8), m=st.integers(1, 3), seed=st.integers(0, 2 ** 31 - 1),
       selection=st.sampled_from(["rows", "columns"]))
def test_random_controllable_systems(n, m, seed, selection):
    m = min(m, n)
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n))
    B = rng.normal(size=(n, m))
    poles = random_poles(rng, n)
    model = system_model(A, B, poles, selection=selection)
    r = run(model)
    assert r.error is None
    assert r["COM"].rank == n
    K = r["GAIN"].K
    Acl = A + B @ K
    for p in poles:
        assert backward_error(Acl, p) < 1e-7, (p, backward_error(Acl, p))
    if m == 1:
        # One input: K is unique; it must be Ackermann's (and scipy's, with its sign).
        K_ack = ackermann_by_hand(A, B[:, 0], poles)
        scale = np.linalg.norm(K_ack)
        assert np.linalg.norm(K[0] - K_ack) <= 1e-6 * scale * max(1.0, np.linalg.cond(
            r["COM"].P))
        K_scipy = place_poles(A, B, poles).gain_matrix
        assert np.linalg.norm(K[0] + K_scipy[0]) <= 1e-5 * scale * max(1.0, np.linalg.cond(
            r["COM"].P))
    # By rows every input is used at power 0; the indices add up to n.
    assert sum(r["COM"].indices) == n
    if selection == "rows":
        # B has full column rank, so the row search selects every b_i at power 0.
        assert min(r["COM"].indices) >= 1


def test_crate_by_rows_is_independent_of_input_order():
    """Table 2.4.2: the lengths found by the row search do not change when inputs permute."""
    rng = np.random.default_rng(7)
    A = rng.normal(size=(7, 7))
    B = rng.normal(size=(7, 3))
    B[:, 2] = A @ B[:, 0]          # b3 = A b1, so A b1 is dependent at the second row
    p = crate_search(A, B, "rows").indices
    q = crate_search(A, B[:, [2, 0, 1]], "rows").indices
    assert sorted(p) == sorted(q)
    # Row I: b1 b2 b3 (3); row A: A b1 = b3 is dependent, A b2, A b3 (5); row A²: A²b2, A²b3.
    assert p == (1, 3, 3)
    assert crate_search(A, B, "rows").cells[1] == ("0", "x", "x")
    # The column search follows b1 to the end first (Table 2.4.1).
    assert crate_search(A, B, "columns").indices[0] == 7


def test_repeated_poles_beyond_the_rank_of_B(models):
    """A quadruple pole: scipy refuses multiplicity > rank B; the companion form does not."""
    with pytest.raises(ValueError):
        place_poles(np.eye(2), np.eye(2)[:, :1], [-1, -1])
    r = run(models["III"], poles=[-2, -2, -2, -2])
    Acl = r["COE"].A_closed
    # (A + B K + 2 I)^4 = 0: the closed loop's characteristic polynomial is (s + 2)^4.
    N = Acl + 2 * np.eye(4)
    assert np.linalg.norm(np.linalg.matrix_power(N, 4)) < 1e-6 * np.linalg.norm(N, 2) ** 4
    np.testing.assert_allclose(r["DEIG"].coefficients, [1, 8, 24, 32, 16])
    # The eigenvalues of a defective matrix are sensitive: |λ + 2| ~ eps^(1/4) is all eig()
    # can resolve, and COE says what it finds.
    assert r["COE"].max_pole_error < 1e-2


def test_repeated_single_input_poles_match_ackermann():
    A = np.array([[0.0, 1, 0], [0, 0, 1], [-1, -2, -3]])
    b = np.array([[0.0], [0], [1]])
    r = run(system_model(A, b, [-1, -1, -1]))
    np.testing.assert_allclose(r["GAIN"].K[0], ackermann_by_hand(A, b[:, 0], [-1, -1, -1]),
                               atol=1e-12)
    np.testing.assert_allclose(r["GAIN"].K[0], [1 - 1, 2 - 3, 3 - 3], atol=1e-12)


def partially_controllable(seed, n_c=3, n_u=2, m=2):
    """A system whose uncontrollable part is known by construction, hidden by a similarity."""
    rng = np.random.default_rng(seed)
    Ac = rng.normal(size=(n_c, n_c))
    Au = np.diag(-rng.uniform(0.5, 2.0, size=n_u))
    A0 = np.block([[Ac, rng.normal(size=(n_c, n_u))], [np.zeros((n_u, n_c)), Au]])
    B0 = np.vstack([rng.normal(size=(n_c, m)), np.zeros((n_u, m))])
    S = rng.normal(size=(n_c + n_u, n_c + n_u)) + 3 * np.eye(n_c + n_u)
    return S @ A0 @ np.linalg.inv(S), S @ B0, np.diag(Au)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_partially_controllable_system(seed):
    A, B, unc = partially_controllable(seed)
    desired = [-1.0, -2.0, -3.0]
    r = run(system_model(A, B, desired))
    com = r["COM"]
    assert com.rank == 3 and not com.controllable
    np.testing.assert_allclose(np.sort(com.uncontrollable_eigenvalues.real), np.sort(unc),
                               rtol=1e-8)
    ev = np.sort_complex(np.linalg.eigvals(A + B @ r["GAIN"].K))
    np.testing.assert_allclose(ev.real, np.sort(np.concatenate([desired, unc])), atol=1e-7)
    assert r.ok and r["COE"].max_pole_error < 1e-8
    assert "uncontrollable_eigenvalues" in to_json(com)
    # Giving all n poles works too, when n − n̄ of them are the uncontrollable eigenvalues.
    r2 = run(system_model(A, B, desired + list(unc)))
    np.testing.assert_allclose(r2["GAIN"].K, r["GAIN"].K, rtol=1e-9, atol=1e-9)


def test_wrong_pole_count_for_partially_controllable_system_is_refused():
    from thesis1.model import ModelError

    A, B, _ = partially_controllable(4)
    with pytest.raises(ModelError) as e:
        system_model(A, B, [-1.0, -2.0])
    assert str(e.value) == ("test.toml: model 's': poles: expected 3 poles (the controllable "
                            "part: 3 of 5 states) or 5, got 2")


def test_unused_input_gets_zero_gain():
    """By columns b1 alone may span the space: b2 plays no part and gets zero gain (§2.4.4)."""
    A = np.array([[0.0, 1, 0], [0, 0, 1], [-1, -2, -3]])
    B = np.array([[0.0, 1], [0, 0], [1, 0]])
    r = run(system_model(A, B, [-1, -2, -3], selection="columns"))
    assert r["COM"].indices == (3, 0)
    np.testing.assert_array_equal(r["GAIN"].K[1], 0)
    assert r["COE"].max_pole_error < 1e-12
    assert [(n.code, n["inputs"]) for n in r["GAIN"].notes] == [("unused-inputs", (2,))]
