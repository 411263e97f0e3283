"""The pole-placement methods of chapter 2: each against an independent derivation.

Every expected number here comes from outside the code under test: the lecture's K, the
thesis's equations worked by hand (companion-form row structure, eq. 2.34 by determinant),
scipy's own place_poles, or eigenvalues recomputed with numpy.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.thesis_data import MASS, SECOND_SET, SPRING, hand_damping
from thesis1.bearing import state_matrices
from thesis1.placement import PlacementError, place
from thesis1.placement.ackermann import ackermann_gain
from thesis1.placement.direct import (choose_q, default_q, direct_gain, numerator_coefficients,
                                    objective_value, single_input_gain)
from thesis1.placement.modal import modal_gain

FAST = settings(max_examples=25, deadline=None)


def rotor(models, name):
    return state_matrices(models[name].rotor)


def relative_errors(A, B, K, poles):
    """Each desired pole's relative distance to its closed-loop eigenvalue under the pairing
    that minimises the largest relative miss (ties: the least total), by brute force over
    permutations (n ≤ 5 here) — the oracle of thesis1.poles.match_poles."""
    from itertools import permutations

    eig = np.linalg.eigvals(np.asarray(A) + np.asarray(B) @ np.asarray(K))
    poles = np.asarray(poles, dtype=complex)
    best = None
    for perm in permutations(range(len(eig))):
        scale = np.where(np.abs(poles) > 0, np.abs(poles), 1.0)
        err = np.abs(eig[list(perm)][:len(poles)] - poles) / scale
        if best is None or (err.max(), err.sum()) < (best.max(), best.sum()):
            best = err
    return best


def krylov_rank_ok(A, b, tol=1e-10):
    """(A, b) controllable: the column-normalised Krylov matrix has full numerical rank."""
    cols = [b / np.linalg.norm(b)]
    for _ in range(A.shape[0] - 1):
        v = A @ cols[-1]
        cols.append(v / np.linalg.norm(v))
    s = np.linalg.svd(np.column_stack(cols), compute_uv=False)
    return s[-1] / s[0] > tol


@st.composite
def conjugate_poles(draw, n):
    """n distinct stable poles, closed under conjugation (real parts 0.8 apart per group)."""
    poles = []
    group = 0
    while len(poles) < n:
        re = -(0.5 + 0.8 * group + draw(st.floats(0.0, 0.5)))
        group += 1
        if n - len(poles) >= 2 and draw(st.booleans()):
            im = draw(st.floats(0.2, 3.0))
            poles += [complex(re, im), complex(re, -im)]
        else:
            poles.append(complex(re, 0))
    return poles


@st.composite
def systems(draw, m_values=(1,)):
    n = draw(st.integers(2, 5))
    m = draw(st.sampled_from([k for k in m_values if k <= n]))
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n))
    B = rng.normal(size=(n, m))
    return A, B, draw(conjugate_poles(n))


# --------------------------------------------------------------------------------- ackermann

def test_ackermann_gives_the_lecture_double_integrator_gain():
    # Lecture: z'' = u, poles −1 and −2: K = [2, 3] in u = −K z, i.e. [−2, −3] in u = K z.
    K = ackermann_gain(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]), [-1, -2])
    assert np.allclose(K, [[-2.0, -3.0]], rtol=0, atol=1e-14)


@FAST
@given(systems(m_values=(1,)))
def test_ackermann_equals_luenberger_for_single_input(system):
    A, B, poles = system
    s = np.linalg.svd(np.column_stack([np.linalg.matrix_power(A, k) @ B[:, 0]
                                       for k in range(A.shape[0])]), compute_uv=False)
    if s[-1] / s[0] < 1e-6:                      # too close to uncontrollable to compare
        return
    K_ack = place("ackermann", A, B, poles).K
    K_lue = place("luenberger", A, B, poles).K
    assert np.allclose(K_ack, K_lue, rtol=1e-6, atol=1e-8 * np.abs(K_lue).max())
    assert relative_errors(A, B, K_ack, poles).max() < 1e-6


def test_ackermann_equals_luenberger_on_the_lecture_two_disk(models):
    m = models["two-disk"]
    A, B = np.array(m.A), np.array(m.B)
    poles = m.pole_sets[0]
    assert np.allclose(place("ackermann", A, B, poles).K, place("luenberger", A, B, poles).K,
                       rtol=1e-10)


def test_ackermann_refuses_multi_input_and_names_direct(models):
    A, B = rotor(models, "III")
    with pytest.raises(PlacementError) as e:
        place("ackermann", A, B, SECOND_SET)
    assert str(e.value) == ("ackermann: single input only (B has m = 2 columns); use method "
                            "'direct' (K = q p, §2.3.4) for m > 1")


# --------------------------------------------------------------------------------- direct

def test_eq_2_34_numerators_are_adj_sI_minus_A_times_b():
    """W (s^{n-1}, …, 1)ᵀ = adj(sI − A) b = det(sI − A) (sI − A)⁻¹ b at a few points s."""
    rng = np.random.default_rng(7)
    A = rng.normal(size=(4, 4))
    b = rng.normal(size=4)
    W = numerator_coefficients(A, b)
    for s in (0.3, -1.7, 2.0 + 1.0j):
        M = s * np.eye(4) - A
        adj_b = np.linalg.det(M) * np.linalg.solve(M, b)
        powers = np.array([s ** k for k in range(3, -1, -1)])
        assert np.allclose(W @ powers, adj_b, rtol=1e-10)


def test_eq_2_34_coefficients_match_for_the_p_found():
    """p g(s) = F(s) − H(s) coefficient by coefficient, H and F by numpy's np.poly."""
    rng = np.random.default_rng(3)
    A = rng.normal(size=(5, 5))
    b = rng.normal(size=5)
    poles = [-1, -2, -3, complex(-1, 2), complex(-1, -2)]
    p = single_input_gain(A, b, poles)
    F = np.poly(A)
    H = np.poly(A + np.outer(b, p))
    assert np.allclose(H, np.real(np.poly(poles)), rtol=1e-8)
    assert np.allclose(p @ numerator_coefficients(A, b), (F - H)[1:], rtol=1e-8)


@FAST
@given(systems(m_values=(2, 3)), st.integers(0, 10**6))
def test_direct_places_the_requested_poles_with_K_equal_q_p(system, qseed):
    A, B, poles = system
    q = np.random.default_rng(qseed).normal(size=B.shape[1])
    b = B @ (q / np.linalg.norm(q))
    if not krylov_rank_ok(A, b, 1e-5):
        return
    placement = place("direct", A, B, poles, q=q)
    K = placement.K
    assert np.linalg.matrix_rank(K, tol=1e-10 * np.abs(K).max()) == 1
    assert np.allclose(placement.q, q / np.linalg.norm(q))
    errors = relative_errors(A, B, K, poles)
    assert errors.max() < 1e-5
    assert placement.max_pole_error == pytest.approx(errors.max(), rel=1e-3, abs=1e-10)


def test_direct_equals_ackermann_for_single_input(models):
    m = models["two-disk"]
    A, B = np.array(m.A), np.array(m.B)
    assert np.allclose(place("direct", A, B, m.pole_sets[0]).K,
                       ackermann_gain(A, B, m.pole_sets[0]), rtol=1e-9)


def test_direct_on_model_III_reports_the_pole_error_it_really_reaches(models):
    """The fragile single-input route: the error reported is the one numpy measures, and it is
    far from machine precision (x and y couple only through c_xy)."""
    A, B = rotor(models, "III")
    for poles in models["III"].pole_sets:
        placement = place("direct", A, B, poles)
        errors = relative_errors(A, B, placement.K, poles)
        assert placement.max_pole_error == pytest.approx(errors.max(), rel=1e-6)
        assert 1e-9 < placement.max_pole_error < 1e-1
        # K = q p is an order of magnitude larger than THESIS1's K, whose ‖K‖ ≈ √2 k_s.
        assert placement.norm_K > 5 * math.sqrt(2) * SPRING


def test_q_search_beats_the_default_q_on_model_III(models):
    A, B = rotor(models, "III")
    for poles in models["III"].pole_sets:
        choice = choose_q(A, B, poles)
        default_norm = np.linalg.norm(direct_gain(A, B, poles, [1.0, 1.0]))
        found_norm = np.linalg.norm(direct_gain(A, B, poles, choice.q))
        assert choice.default_value == pytest.approx(default_norm, rel=1e-9)
        assert choice.value == pytest.approx(found_norm, rel=1e-9)
        assert found_norm < default_norm
        # no angle of a fine independent grid does better
        grid = [np.linalg.norm(direct_gain(A, B, poles, [math.cos(t), math.sin(t)]))
                for t in np.linspace(0, math.pi, 181)[:-1]]
        assert found_norm <= min(grid) * (1 + 1e-9)
        assert abs(np.linalg.norm(choice.q) - 1) < 1e-12


def test_q_search_on_the_condition_number(models):
    A, B = rotor(models, "III")
    poles = SECOND_SET
    choice = choose_q(A, B, poles, objective="condition")
    K = direct_gain(A, B, poles, choice.q)
    _, V = np.linalg.eig(A + B @ K)
    V = V / np.linalg.norm(V, axis=0)
    s = np.linalg.svd(V, compute_uv=False)
    # κ(V) ≈ 4.5e9: the eigenvectors themselves are known to a few digits only
    assert choice.value == pytest.approx(s[0] / s[-1], rel=1e-2)
    assert 1e9 < choice.value < choice.default_value


@FAST
@given(systems(m_values=(2, 3)))
def test_q_search_never_loses_to_the_default_nor_controllability(system):
    A, B, poles = system
    choice = choose_q(A, B, poles)
    assert krylov_rank_ok(A, B @ choice.q)
    assert choice.value <= choice.default_value * (1 + 1e-12)
    assert choice.value == pytest.approx(
        np.linalg.norm(direct_gain(A, B, poles, choice.q)), rel=1e-9)


def test_q_search_avoids_a_default_q_that_loses_controllability():
    """A diagonal A: (A, b) is controllable iff every b_i ≠ 0.  With this B,
    B (1, 1)/√2 ∝ (0, 0, 1, 1): the default q loses controllability."""
    A = np.diag([-1.0, -2.0, -3.0, -4.0])
    B = np.array([[1.0, -1.0], [2.0, -2.0], [1.0, 0.0], [0.0, 1.0]])
    assert not krylov_rank_ok(A, B @ default_q(2))
    choice = choose_q(A, B, [-5, -6, -7, -8])
    assert math.isinf(choice.default_value) and math.isinf(choice.gain)
    assert krylov_rank_ok(A, B @ choice.q)
    placement = place("direct", A, B, [-5, -6, -7, -8])
    (note,) = placement.notes
    assert note.code == "q-chosen" and math.isinf(note["default_value"])
    np.testing.assert_allclose(note["q"], choice.q, rtol=0, atol=0)
    assert relative_errors(A, B, placement.K, [-5, -6, -7, -8]).max() < 1e-8


def test_q_search_for_three_inputs_beats_default_and_random_directions():
    rng = np.random.default_rng(11)
    A = rng.normal(size=(6, 6))
    B = rng.normal(size=(6, 3))
    poles = [-1, -2, -3, -4, complex(-1, 1), complex(-1, -1)]
    choice = choose_q(A, B, poles)
    others = [objective_value(A, B, poles, rng.normal(size=3)) for _ in range(200)]
    assert choice.value < choice.default_value
    assert choice.value <= min(others) * (1 + 1e-9)


def test_direct_refuses_an_uncontrollable_q():
    A = np.diag([-1.0, -2.0, -3.0, -4.0])
    B = np.array([[1.0, -1.0], [2.0, -2.0], [1.0, 0.0], [0.0, 1.0]])
    with pytest.raises(PlacementError, match=r"^direct: \(A, B q\) is not controllable for "
                                             r"q = \(0\.707107, 0\.707107\); choose another q$"):
        place("direct", A, B, [-5, -6, -7, -8], q=[1, 1])


# --------------------------------------------------------------------------------- robust

@pytest.mark.parametrize("name", ["I", "III", "IV"])
def test_robust_is_scipy_place_poles_with_the_thesis_sign(models, name):
    from scipy.signal import place_poles

    A, B = rotor(models, name)
    for poles in models[name].pole_sets:
        expected = -place_poles(A, B, poles).gain_matrix
        assert np.allclose(place("robust", A, B, poles).K, expected, rtol=1e-12)


def test_robust_refuses_a_pole_repeated_more_than_rank_B_times_before_scipy_does():
    from scipy.signal import place_poles

    A = np.diag([-1.0, -2.0, -3.0])
    B = np.array([[1.0], [1.0], [1.0]])
    with pytest.raises(ValueError):              # scipy's own refusal, the oracle
        place_poles(A, B, [-4, -4, -4])
    with pytest.raises(PlacementError) as e:
        place("robust", A, B, [-4, -4, -4])
    assert str(e.value) == ("robust: a pole repeated more times than rank B = 1 cannot be "
                            "placed (-4 is asked 3 times); use method 'luenberger'")


# --------------------------------------------------------------------------------- modal

def test_modal_is_exact_when_B_n_is_invertible():
    """m = n: B_n = M⁻¹ B is square, eq. 2.31 is an exact inverse and A + B K = M Λ' M⁻¹."""
    A = np.array([[0.0, 1.0, 0.0], [-2.0, -0.3, 0.5], [0.0, 0.0, -4.0]])
    B = np.eye(3)
    poles = [complex(-1, 2), complex(-1, -2), -3]
    placement = place("modal", A, B, poles)
    assert relative_errors(A, B, placement.K, poles).max() < 1e-12
    assert placement.max_pole_error < 1e-12
    assert placement.notes[-1].code == "modal-places-every-pole"
    lam, M = np.linalg.eig(A)
    assert np.allclose(np.linalg.solve(M, (A + B @ placement.K) @ M),
                       np.diag(np.linalg.solve(M, (A + B @ placement.K) @ M).diagonal()),
                       atol=1e-10)


def test_modal_misses_on_model_III_and_says_where_each_pole_lands(models):
    A, B = rotor(models, "III")
    placement = place("modal", A, B, SECOND_SET)
    eig = np.linalg.eigvals(A + B @ placement.K)
    errors = relative_errors(A, B, placement.K, SECOND_SET)
    assert placement.max_pole_error == pytest.approx(errors.max(), rel=1e-9)
    assert placement.max_pole_error > 0.5                  # a miss, not a rounding error
    codes = [n.code for n in placement.notes]
    assert codes == ["modal-realified", "modal-approximate"]    # four real poles, two pairs
    misses = placement.notes[1]["misses"]
    assert len(misses) == len(placement.poles)
    for (d, landed, e), d0, e0 in zip(misses, placement.poles, placement.pole_errors):
        assert d == d0 and e == e0
        assert np.min(np.abs(eig - landed)) < 1e-9
    # the pseudo-inverse solution of eq. 2.31, recomputed by hand with the same pairing
    K, K_complex, realified = modal_gain(A, B, SECOND_SET)
    assert realified and np.allclose(placement.K, K_complex.real)


def test_modal_pseudo_inverse_is_eq_2_31(models):
    """K = (B_nᴴ B_n)⁻¹ B_nᴴ (Λ' − Λ) M⁻¹ with complex pairs matched to complex pairs: for
    Model I's first set (one pair, two reals; A has one pair, two reals) K is real."""
    A, B = rotor(models, "I")
    poles = models["I"].pole_sets[0]
    K, K_complex, realified = modal_gain(A, B, poles)
    assert not realified
    lam, M = np.linalg.eig(A)
    Mi = np.linalg.inv(M)
    Bn = Mi @ B
    target = np.empty(4, dtype=complex)
    cpx = np.flatnonzero(np.abs(lam.imag) > 1)
    real = sorted(np.flatnonzero(np.abs(lam.imag) <= 1), key=lambda i: -lam[i].real)
    pos, neg = [i for i in cpx if lam[i].imag > 0], [i for i in cpx if lam[i].imag < 0]
    target[pos], target[neg] = complex(-1, 0.5), complex(-1, -0.5)
    target[real[0]], target[real[1]] = -1.25, -1.5
    expected = np.linalg.solve(Bn.conj().T @ Bn, Bn.conj().T) @ np.diag(target - lam) @ Mi
    assert np.allclose(K_complex, expected, rtol=1e-9)


def test_modal_refuses_a_defective_A():
    with pytest.raises(PlacementError, match=r"^modal: A is not diagonalizable"):
        place("modal", [[0, 1], [0, 0]], [[0], [1]], [-1, -2])


# --------------------------------------------------------------------------------- luenberger

def test_luenberger_is_the_engine_and_cancels_the_retainer_spring(models):
    """THESIS1's K for Model III, set 2, derived by hand from the companion form: the first
    row turns the x equation into ẍ = y (it cancels k_s, c_xx and c_xy and adds M y), the
    second puts the desired coefficients a_1 … a_4 into ÿ:
        K = [[k_s, c_xx, M, c_xy], [−M a4, c_yx − M a3, k_s − M a2, c_yy − M a1]]."""
    from thesis1.stages import run

    cxx, cxy, cyy = hand_damping("III")
    a = np.poly(SECOND_SET)
    expected = np.array([[SPRING, cxx, MASS, cxy],
                         [-MASS * a[4], cxy - MASS * a[3], SPRING - MASS * a[2],
                          cyy - MASS * a[1]]])
    A, B = rotor(models, "III")
    K = place("luenberger", A, B, SECOND_SET).K
    assert np.allclose(K, expected, rtol=1e-9)
    assert np.array_equal(K, run(models["III"], 2)["GAIN"].K)
    assert K[0, 0] == pytest.approx(500000.0, rel=1e-12)
    assert np.allclose(K, [[500000, 5.8675, 25, 3.1297], [-3000, -3846.87, 498225, -320.513]],
                       rtol=2e-5)


# --------------------------------------------------------------------------------- registry

@pytest.mark.parametrize("call, message", [
    (lambda: place("akermann", [[0.0]], [[1.0]], [-1]),
     "unknown method 'akermann' (did you mean 'ackermann'?); methods: luenberger, ackermann, "
     "direct, modal, robust, output, lqr"),
    (lambda: place("robust", np.eye(2), [[1.0], [0.0]], [-1, -2, -3]),
     "robust: expected 1 poles (the controllable part: 1 of 2 states) or 2, got 3"),
    (lambda: place("robust", np.diag([1.0, 2.0]), [[1.0], [1.0]], [-1, -2, -3]),
     "robust: expected 2 poles (one per state), got 3"),
    (lambda: place("modal", np.eye(2), [[1.0], [1.0]], [-1, -2, -3, -4]),
     "modal: expected 1 poles (the controllable part: 1 of 2 states) or 2, got 4"),
    (lambda: place("direct", np.eye(2), np.eye(2), [complex(-1, 1), -1]),
     "the poles are not closed under conjugation: (-1+1j) has no partner (-1-1j)"),
    (lambda: place("robust", np.eye(2), np.eye(2), [-1, -2], q=[1, 0]),
     "q is for method 'direct', not 'robust'"),
    (lambda: place("direct", np.eye(2), [[1.0, 0.0]], [-1, -2]),
     "B must have 2 rows and at least one column, got shape (1, 2)"),
])
def test_place_bad_input_is_one_line(call, message):
    with pytest.raises(PlacementError) as e:
        call()
    assert str(e.value) == message


def test_gain_stage_dispatches_the_models_method(models):
    from thesis1.stages import run

    III = models["III"]
    A, B = rotor(models, "III")
    for method in ("direct", "modal", "robust"):
        r = run(III.with_values(method=method), 2)
        g = r["GAIN"]
        assert g.method == method and g.K_hat.size == 0 and g.difference.size == 0
        assert np.allclose(g.K, place(method, A, B, SECOND_SET).K, rtol=1e-9)
        coe = r["COE"]
        # COE judges by the worse of the exact miss and a unit roundoff's movement (issue 25
        # §1); in double the exact miss is eig's plus eig's own bound, where it reaches 1e-9
        # the 34-digit eigenvalues' (eig's figure kept as eig_error)
        eig_figure = relative_errors(A, B, g.K, SECOND_SET).max()
        assert coe.max_pole_error == max(coe.max_exact_error, coe.max_rounding_error)
        if coe.high_precision:
            assert coe.eig_error == pytest.approx(eig_figure, rel=1e-6)
        else:
            assert coe.max_exact_error >= eig_figure * (1 - 1e-6)
    given = III.with_values(method="direct", direct={"q": [0.0, 1.0]})
    g = run(given, 2)["GAIN"]
    assert np.allclose(g.K[0], 0)
    assert [(n.code, n["q"]) for n in g.notes if n.code == "q-given"] == [("q-given", (0.0, 1.0))]
    # a method that does not apply is bad input (exit 2), refused before anything runs
    from thesis1.model import ModelError

    with pytest.raises(ModelError) as e:
        III.with_values(method="ackermann")
    assert str(e.value) == ("model 'III': method: ackermann: single input only (B has m = 2 "
                            "columns); use method 'direct' (K = q p, §2.3.4) for m > 1")


def test_robust_is_bounded_in_time():
    """Tits–Yang is given a fixed amount of work, ⌊1,500,000 / n³⌋ iterations (1 at n = 96;
    tests/placement/test_robust.py), and beyond 96 states it is refused up front."""
    from thesis1.model.schema import ROBUST_MAX_STATES, method_not_applicable
    from thesis1.placement.robust import iteration_count

    assert iteration_count(96) == 1 and iteration_count(64) == 5 and iteration_count(40) == 23
    assert method_not_applicable("robust", 4, list(-np.arange(1.0, 97))) is None
    assert method_not_applicable("robust", 4, list(-np.arange(1.0, 98))) == (
        "97 poles: one Tits–Yang iteration takes minutes beyond 96 states; use method "
        "'luenberger' with desired_form = \"blocks\"")
    assert ROBUST_MAX_STATES == 96
