"""GAIN: the thesis's gains for Model III, the hand derivation for every rotor, the lecture's
gains, and eq. 2.74 on random multi-input systems."""

from __future__ import annotations

import numpy as np
import pytest

from tests.thesis_data import (FIRST_SET, K1_PRINTED, K2_PRINTED, MASS, SPRING, hand_damping,
                         system_model)
from thesis1.stages import run
from thesis1.present.results import sections, to_json


def rotor_gain_by_hand(model: str, poles) -> np.ndarray:
    """The companion-form gain of the rotor, derived on paper (independent of thesis1).

    With indices (2, 2) the first input closes x → ẋ → ẍ = y: u_x = k_s x + c_xx ẋ + M y + c_xy ẏ
    cancels the spring and damping of x and makes ẍ = y, so x'''' = ÿ.  The second input then
    sets ÿ = −a_4 x − a_3 ẋ − a_2 y − a_1 ẏ (Δ(s) = s⁴ + a_1 s³ + … + a_4):
    u_y = [−M a_4, c_yx − M a_3, k_s − M a_2, c_yy − M a_1] · (x, ẋ, y, ẏ).
    """
    cxx, cxy, cyy = hand_damping(model)
    a = np.real(np.poly(poles))
    return np.array([[SPRING, cxx, MASS, cxy],
                     [-MASS * a[4], cxy - MASS * a[3], SPRING - MASS * a[2], cyy - MASS * a[1]]])


@pytest.mark.parametrize("name", ["I", "II", "III", "IV"])
@pytest.mark.parametrize("pole_set", [1, 2])
def test_gain_matches_the_hand_derivation(models, name, pole_set):
    r = run(models[name], pole_set)
    assert r["COM"].indices == (2, 2)           # THESIS1's ID1 = ID2 = 2
    expected = rotor_gain_by_hand(name, models[name].pole_sets[pole_set - 1])
    np.testing.assert_allclose(r["GAIN"].K, expected, rtol=1e-9, atol=1e-6)
    assert r["GAIN"].K[0, 0] == SPRING           # the gain cancels the retainer spring


def test_model_III_K2_against_the_thesis(models):
    """K2 of §4.1.1 to its printed two decimals, but for the last entry: the thesis prints
    −320.05 where the method (and the hand derivation) gives −320.51."""
    K = run(models["III"], 2)["GAIN"].K
    printed = np.array(K2_PRINTED)
    for i in range(2):
        for j in range(4):
            if (i, j) == (1, 3):
                continue
            assert abs(K[i, j] - printed[i, j]) < 0.01, (i, j, K[i, j])
    assert K[1, 3] == pytest.approx(-320.513, abs=1e-3)
    assert abs(K[1, 3] - printed[1, 3]) == pytest.approx(0.463, abs=1e-3)


def test_model_III_printed_K1_does_not_place_the_first_set(models):
    """The thesis's K1 makes A + B K unstable (a pair near 1.88 ± 3.95j); thesis1's K1 places
    the first set exactly, and its first row is the thesis's."""
    r = run(models["III"], 1)
    A, B = r["ABMAT"].A, r["ABMAT"].B
    ev = np.linalg.eigvals(A + B @ np.array(K1_PRINTED))
    assert ev.real.max() > 1.5
    pair = ev[np.argmax(ev.real)]
    assert pair.real == pytest.approx(1.885, abs=0.01) and abs(pair.imag) == pytest.approx(
        3.945, abs=0.01)
    K1 = r["GAIN"].K
    np.testing.assert_allclose(K1[0], K1_PRINTED[0], atol=0.01)
    np.testing.assert_allclose(K1[1], rotor_gain_by_hand("III", FIRST_SET)[1], rtol=1e-9)
    # COE's figure: the worse of the exact miss and what a unit roundoff of A, B, K does
    # (issue 25 §1: 4e-10 here; eig's own 6e-15 was luck) — ok, 9 digits
    assert r["COE"].status == "ok" and r["COE"].max_pole_error < 1e-9
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(A + B @ K1)),
                               np.sort_complex(np.array(FIRST_SET, dtype=complex)), atol=1e-9)


def test_lecture_double_integrator(models):
    """Lecture: poles −1, −2 give K = [2, 3] in u = −K z, so [−2, −3] in u = K x; k_r = 2."""
    r = run(models["double-integrator"])
    np.testing.assert_allclose(r["GAIN"].K, [[-2.0, -3.0]], atol=1e-12)
    assert r["COE"].k_r[0, 0] == pytest.approx(2.0, abs=1e-12)
    # The reference step: y = z1 settles at the reference 1 (lecture: y_r = 1).
    run2 = r["RUN2"]
    assert run2.y[-1, 0] == pytest.approx(1.0, abs=1e-2)
    # Closed form for poles −1, −2 from rest with k_r = 2: y(t) = 1 − 2e^{−t} + e^{−2t}.
    t = run2.t
    np.testing.assert_allclose(run2.y[:, 0], 1 - 2 * np.exp(-t) + np.exp(-2 * t), atol=1e-12)


def test_lecture_two_disk(models):
    """Lecture: open-loop eigenvalues 0, 0, −0.05 ± i; k_r = 44.44 for the second disk."""
    r = run(models["two-disk"])
    ev = r["EIGEN"].eigenvalues
    np.testing.assert_allclose(np.sort_complex(ev),
                               np.sort_complex([0, 0, -0.05 + 0.99875j, -0.05 - 0.99875j]),
                               atol=1e-4)
    k_r = r["COE"].k_r[0, 0]
    assert round(k_r, 2) == 44.44
    # Independently: the steady state of (A + B K) x + B k_r = 0 has the second disk at 1.
    Acl = r["ABMAT"].A + r["ABMAT"].B @ r["GAIN"].K
    x_ss = np.linalg.lstsq(Acl, -r["ABMAT"].B[:, 0] * k_r, rcond=None)[0]
    assert x_ss[2] == pytest.approx(1.0, abs=1e-9)
    # …and the simulated response approaches it (poles at −1: e^{−10} left after 10 s).
    assert r["RUN2"].y[-1, 0] == pytest.approx(1.0, abs=2e-3)
    # K = −(the lecture's K): the closed loop has the requested characteristic polynomial.
    np.testing.assert_allclose(np.poly(Acl), np.poly([-2, -1, -1 + 1j, -1 - 1j]).real,
                               atol=1e-9)


def test_gain_sign_convention_is_the_thesis(models):
    """u = K x + v (eq. 2.69): the closed loop is A + B K, not A − B K."""
    r = run(models["III"], 2)
    assert r["COE"].A_closed == pytest.approx(r["ABMAT"].A + r["ABMAT"].B @ r["GAIN"].K)


def test_stage_matrices_fit_together(models):
    """T P = the identity on the chains (eq. 2.49), Â = T A T⁻¹ in companion form (eq. 2.65)."""
    r = run(models["III"], 2)
    T, A, B = r["TMAT"].T, r["ABMAT"].A, r["ABMAT"].B
    np.testing.assert_allclose(r["ATRA"].A_hat @ T, T @ A, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(r["ATRA"].B_hat, T @ B, atol=1e-12)
    A_hat = r["ATRA"].A_hat
    # Rows 1 and 3 (not k_i) are shifted unit rows: ż1 = z2, ż3 = z4.
    np.testing.assert_allclose(A_hat[0], [0, 1, 0, 0], atol=1e-9)
    np.testing.assert_allclose(A_hat[2], [0, 0, 0, 1], atol=1e-9)
    np.testing.assert_allclose(r["ATRA"].B_hat[[0, 2]], 0, atol=1e-12)
    assert r["SEIG"].rows == (2, 4)
    # The desired companion matrix of the second set: s⁴ + 14 s³ + 71 s² + 154 s + 120.
    np.testing.assert_allclose(r["DEIG"].desired[-1], [-120, -154, -71, -14])
    np.testing.assert_allclose(r["DEIG"].desired_rows[0], [0, 0, 1, 0])
    # Closing the loop in z: Â + B̂ K̂ is the desired companion matrix (eq. 2.71).
    np.testing.assert_allclose(A_hat + r["ATRA"].B_hat @ r["GAIN"].K_hat, r["DEIG"].desired,
                               atol=1e-6)


def test_gain_says_its_sign_and_the_lectures_K(models):
    """The double integrator states the lecture's convention: GAIN shows K = [2, 3] of
    u = −K z beside the thesis's [−2, −3] of u = K x + v; the rotor says why DIFFERENCE and
    GAIN MATRIX coincide (B̂ₘ = I: T = M·I and B = [0, 1/M]ᵀ per input)."""
    r = run(models["double-integrator"])
    g = r["GAIN"]
    assert np.allclose(g.K, [[-2.0, -3.0]]) and np.allclose(g.K_lecture, [[2.0, 3.0]])
    headings = [s.heading for s in sections(g)]
    assert "GAIN IN THE LECTURE'S SIGN (u = -K x)" in headings
    assert to_json(g)["K_lecture"] == [[2.0, 3.0]]
    notes = [s.value for s in sections(g) if s.heading == "NOTE"]
    assert notes[0].startswith("sign convention: u = K x + v (eq. 2.69)")
    rotor = run(models["III"], 2)["GAIN"]
    assert np.array_equal(rotor.difference, rotor.K_hat[:, :4]) and rotor.B_m_identity
    assert "K_lecture" not in to_json(rotor)
    assert any("DIFFERENCE and the GAIN MATRIX are the same" in s.value
               for s in sections(rotor) if s.heading == "NOTE")
    # two inputs with a coupled crate: B̂ₘ is unit upper triangular, not I (Luenberger's form)
    from tests.thesis_data import system_model

    rng = np.random.default_rng(3)
    g = run(system_model(rng.standard_normal((5, 5)), rng.standard_normal((5, 2)),
                         [-1, -2, -3, -4, -5]))["GAIN"]
    assert not g.B_m_identity
    assert not any("are the same" in s.value for s in sections(g) if s.heading == "NOTE")


def test_gain_solves_eq_2_74_and_K_is_K_hat_T(case):
    _, _, _, r = case
    s, d, g = r["SEIG"], r["DEIG"], r["GAIN"]
    n_bar = r["COM"].rank
    assert np.allclose(s.A_rows[:, :n_bar] + s.B_rows @ g.K_hat[:, :n_bar], d.desired_rows)
    assert np.allclose(g.K, g.K_hat @ r["TMAT"].T)
