"""COE's own check (issue 19, item 5): the exact closed loop where eig over-reports, the
alternatives only when tried and better, and no placed pole paired with an uncontrollable
eigenvalue that stays."""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.poles import Requested
from thesis1.stages.coe import _pair_outside, high_precision_eigenvalues, pole_residuals


def test_a_placed_pole_is_not_paired_with_a_staying_eigenvalue():
    # −1.001 was placed but landed at −1.003; the uncontrollable −1 stays. Pairing over all the
    # eigenvalues takes −1 for it (error 1e-3, smaller) and hides the real miss (2e-3).
    eig = np.array([-1.003, -2.0, -3.0, -1.0], dtype=complex)
    req = Requested(placed=(-1.001, -2.0, -3.0), met=(), unreachable=())
    matched, errors = _pair_outside(eig, req.placed, np.array([-1.0]), req)
    assert matched[0] == -1.003
    assert errors[0] == pytest.approx(0.002 / 1.001, rel=1e-12)
    # given n poles, the one met by the uncontrollable eigenvalue takes it
    req = Requested(placed=(-1.001, -2.0, -3.0), met=(-1.0,), unreachable=())
    matched, errors = _pair_outside(eig, (-1.001, -2.0, -3.0, -1.0), np.array([-1.0]), req)
    assert matched.tolist() == [-1.003, -2.0, -3.0, -1.0] and errors[3] == 0.0


def test_high_precision_eigenvalues_and_residuals():
    # a companion matrix with roots 1 … 8 (Wilkinson-like): its exact eigenvalues are the
    # integers, which 34 digits resolve where double-precision eig loses about 6 digits
    c = np.poly(np.arange(1.0, 9.0))
    A = np.diag(np.ones(7), 1)
    A[-1] = -c[1:][::-1]
    B = np.zeros((8, 1))
    K = np.zeros((1, 8))
    exact = high_precision_eigenvalues(A, B, K)
    assert np.max(np.abs(np.sort(exact.real) - np.arange(1.0, 9.0))) < 1e-12
    r = pole_residuals(A, list(np.arange(1.0, 9.0)))
    assert r.max() < 1e-12            # each integer is an eigenvalue to rounding (backward)
    assert pole_residuals(A, [1.5]).min() > 1e-12
