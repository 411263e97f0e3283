"""states = "nondimensional" (issue 19, item 1): the rotor in eq. 3.14's states x/c, ẋ/(cω),
y/c, ẏ/(cω) and inputs f/(M c ω²), checked against eq. 3.14 written out by hand from the
damping coefficients, and K_physical checked on the physical A, B."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from thesis1.present.results import to_json
from thesis1.model import ModelError, parse_models
from thesis1.stages import run
from tests.thesis_data import FIRST_SET, MODEL_III_ROTOR_TOML, SECOND_SET


def model_iii(extra: str = ""):
    text = (f'[[model]]\nname = "III"\n{MODEL_III_ROTOR_TOML}{extra}\n'
            f'pole_sets = [["-1+0.5j", "-1-0.5j", -1.25, -1.5], [-2, -3, -4, -5]]\n')
    return parse_models(text)[0]


def worst_relative_miss(eigenvalues, poles) -> float:
    """The bottleneck pairing done independently (scipy's assignment on the relative misses)."""
    e = np.asarray(eigenvalues, dtype=complex)
    p = np.asarray(poles, dtype=complex)
    cost = np.abs(e[None, :] - p[:, None]) / np.maximum(np.abs(p[:, None]), 1e-300)
    r, c = linear_sum_assignment(cost)
    return float(cost[r, c].max())


def test_the_matrices_are_eq_3_14_written_out():
    m = model_iii('states = "nondimensional"')
    s = m.system
    d = s.damping
    M, ks = 25.0, 5.0e5
    w = math.sqrt(ks / M)
    # eq. 3.14: A = ω L [[0, 1/L, 0, 0], [-k̄s/L, -Cxx, 0, -Cxy], …] with k̄s = ks/(Mω²),
    # L Cij ω = cij/M (the non-dimensional Cij = cij / (π η R (l/c)³), L = π η R (l/c)³/(Mω))
    kbar = ks / (M * w * w)
    A = np.array([[0, w, 0, 0], [-w * kbar, -d.cxx / M, 0, -d.cxy / M],
                  [0, 0, 0, w], [0, -d.cyx / M, -w * kbar, -d.cyy / M]])
    B = np.array([[0, 0], [w, 0], [0, 0], [0, w]])
    np.testing.assert_allclose(s.A, A, rtol=1e-14, atol=0)
    np.testing.assert_allclose(s.B, B, rtol=1e-14, atol=0)
    assert s.state_units == ("-", "-", "-", "-")
    assert s.scaling.omega == pytest.approx(w, rel=1e-15)


def test_same_eigenvalues_and_cond_a_in_both_forms():
    phys, nd = model_iii(), model_iii('states = "nondimensional"')
    e0 = np.linalg.eigvals(phys.system.A)
    r = run(nd)
    e = r["EIGEN"].eigenvalues
    assert worst_relative_miss(e, e0) < 1e-12
    a = r["ABMAT"]
    # cond(A) independently: the singular values of the physical A, and of eq. 3.14's A
    sv = np.linalg.svd(phys.system.A, compute_uv=False)
    assert a.condition_A_physical == pytest.approx(sv[0] / sv[-1], rel=1e-9)
    assert 1.9e4 < a.condition_A_physical < 2.1e4          # the 2·10⁴
    assert a.condition_A == a.condition_A_nondimensional < 10
    svn = np.linalg.svd(nd.system.A, compute_uv=False)
    assert a.condition_A == pytest.approx(svn[0] / svn[-1], rel=1e-9)
    # the physical model states the same two figures
    b = run(phys, until="ABMAT")["ABMAT"]
    assert b.condition_A == pytest.approx(a.condition_A_physical, rel=1e-9)
    assert b.condition_A_nondimensional == pytest.approx(a.condition_A, rel=1e-9)


@pytest.mark.parametrize("pole_set, poles", [(1, FIRST_SET), (2, SECOND_SET)])
def test_k_physical_places_the_poles_on_the_physical_a_b(pole_set, poles):
    phys, nd = model_iii(), model_iii('states = "nondimensional"')
    r = run(nd, pole_set)
    assert r.ok, r.warnings
    g = r["GAIN"]
    Kp = g.K_physical
    A, B = phys.system.A, phys.system.B                   # m, m/s, N
    assert worst_relative_miss(np.linalg.eigvals(A + B @ Kp), poles) < 1e-9
    # the non-dimensional loop too
    assert worst_relative_miss(np.linalg.eigvals(nd.system.A + nd.system.B @ g.K), poles) < 1e-9
    # f = Kp x with x = D⁻¹ x_n and f = M c ω² u_n: Kp = M c ω² K D
    c, M, w = 0.0009, 25.0, math.sqrt(5.0e5 / 25.0)
    D = np.diag([1 / c, 1 / (c * w), 1 / c, 1 / (c * w)])
    np.testing.assert_allclose(Kp, M * c * w * w * g.K @ D, rtol=1e-14)
    assert "K_physical" in to_json(g)


def test_time_stays_in_seconds_and_the_start_is_scaled():
    nd = model_iii('states = "nondimensional"')
    phys = model_iii()
    r, r0 = run(nd, until="RUN1"), run(phys, until="RUN1")
    np.testing.assert_allclose(r["RUN1"].t, r0["RUN1"].t, rtol=0, atol=0)
    c, w = 0.0009, math.sqrt(5.0e5 / 25.0)
    D = np.array([1 / c, 1 / (c * w), 1 / c, 1 / (c * w)])
    np.testing.assert_allclose(r["RUN1"].x, r0["RUN1"].x * D, rtol=1e-9, atol=1e-12)


def test_reference_frequency_and_its_errors():
    m = model_iii('states = "nondimensional"\nreference_frequency = 100.0')
    assert m.system.scaling.omega == 100.0
    assert m.system.A[0, 1] == pytest.approx(100.0)
    with pytest.raises(ModelError, match="reference_frequency: must be positive, got -1"):
        model_iii('states = "nondimensional"\nreference_frequency = -1')
    with pytest.raises(ModelError, match="states: .*nondimensional"):
        model_iii('states = "scaled"')
    text = MODEL_III_ROTOR_TOML.replace("spring_stiffness = 5.0e5", "spring_stiffness = 0")
    with pytest.raises(ModelError, match="reference_frequency: missing"):
        parse_models(f'[[model]]\nname = "R"\n{text}states = "nondimensional"\n'
                     f'poles = [-1, -2, -3, -4]\n')
    # in physical states without k_s, ABMAT has no default ω: cond(A) alone
    r = run(parse_models(f'[[model]]\nname = "R"\n{text}poles = [-1, -2, -3, -4]\n')[0],
            until="ABMAT")
    assert r.error is None and r["ABMAT"].condition_A_nondimensional is None


def test_a_spring_so_soft_that_the_default_omega_underflows():
    """k_s = 5e-324 (found by the TOML fuzz test): √(k_s/M) is 0 in doubles, 1/(c ω) is not
    finite — in physical states ABMAT states cond(A) alone, and the non-dimensional states are
    refused with the reason, never a ZeroDivisionError."""
    text = MODEL_III_ROTOR_TOML.replace("spring_stiffness = 5.0e5", "spring_stiffness = 5e-324")
    assert math.sqrt(5e-324 / 25.0) == 0.0
    r = run(parse_models(f'[[model]]\nname = "R"\n{text}poles = [-1, -2, -3, -4]\n')[0],
            until="ABMAT")
    assert r.error is None and r["ABMAT"].condition_A_nondimensional is None
    with pytest.raises(ModelError, match="reference_frequency: the states x/c, x'/.cω. and "
                                         "the inputs f/.M c ω². of eq. 3.14 are not finite"):
        parse_models(f'[[model]]\nname = "R"\n{text}states = "nondimensional"\n'
                     f'poles = [-1, -2, -3, -4]\n')


def test_an_omega_whose_scale_underflows_is_refused_in_one_line():
    """ω = 5e-324 with c = 0.0009: c ω is 0 in doubles, so 1/(c ω) has no value — refused
    with the reason (it was a ZeroDivisionError, a traceback)."""
    assert 0.0009 * 5e-324 == 0.0
    with pytest.raises(ModelError) as e:
        model_iii('states = "nondimensional"\nreference_frequency = 5e-324')
    assert str(e.value) == ("model 'III': reference_frequency: the states x/c, x'/(cω) and "
                            "the inputs f/(M c ω²) of eq. 3.14 are not finite doubles with "
                            "this ω; give another ω in rad/s")
