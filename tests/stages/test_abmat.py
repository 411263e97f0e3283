"""ABMAT: the thesis's Table 4.1.2 (A of Models I–IV) and §4.1.1's damping coefficients, against
the printed digits and the hand formulas (eq. 3.2, 3.12, 4.2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.thesis_data import MASS, SPRING, TABLE_4_1_2, hand_damping
from thesis1.stages import run


def _printed_decimals(value: float, model: str, i: int, j: int) -> int:
    # Table 4.1.2 prints 2 decimals for 0, ±1 and −20000 and 3 for the damping terms.
    return 3 if (i, j) in ((1, 1), (1, 3), (3, 1), (3, 3)) else 2


@pytest.mark.parametrize("name", ["I", "II", "III", "IV"])
def test_table_4_1_2_dynamic_matrix(models, name):
    """Every entry of Table 4.1.2 to one unit of its last printed digit — except Model I's
    A[4,4], which the thesis misprints (−423.840 for −429.840)."""
    A = run(models[name], until="ABMAT")["ABMAT"].A
    printed = np.array(TABLE_4_1_2[name])
    for i in range(4):
        for j in range(4):
            if (name, i, j) == ("I", 3, 3):
                continue
            unit = 10.0 ** -_printed_decimals(printed[i, j], name, i, j)
            # The thesis mostly truncates (−45.6226 → −45.622) but not always
            # (−3438.72296 → −3438.723): one unit of the last digit covers both.
            assert abs(A[i, j] - printed[i, j]) <= unit, (name, i, j, A[i, j])


def test_model_I_A44_is_misprinted_in_table_4_1_2(models):
    A = run(models["I"], until="ABMAT")["ABMAT"].A
    # §4.1.1's text gives a_y2 = 429.840 for the y direction: −c_yy/M, not the table's −423.840.
    assert A[3, 3] == pytest.approx(-429.840, abs=1e-3)
    assert abs(A[3, 3] - TABLE_4_1_2["I"][3][3]) == pytest.approx(6.0, abs=1e-3)


@pytest.mark.parametrize("name", ["I", "II", "III", "IV"])
def test_abmat_against_hand_formulas(models, name):
    """A recomputed from eq. 3.4 (non-dimensional form), eq. 3.12 and eq. 4.2 by hand."""
    cxx, cxy, cyy = hand_damping(name)
    expected = np.array([[0, 1, 0, 0], [-SPRING / MASS, -cxx / MASS, 0, -cxy / MASS],
                         [0, 0, 0, 1], [0, -cxy / MASS, -SPRING / MASS, -cyy / MASS]])
    result = run(models[name], until="ABMAT")["ABMAT"]
    np.testing.assert_allclose(result.A, expected, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(result.B, [[0, 0], [1 / MASS, 0], [0, 0], [0, 1 / MASS]])
    d = result.damping
    assert (d.cxx, d.cxy, d.cyx, d.cyy) == pytest.approx((cxx, cxy, cxy, cyy), rel=1e-12)


def test_attitude_angle_in_degrees_does_not_reproduce_table_4_1_2(models):
    """THESIS1 passed 45 to COS/SIN as radians; 45° gives another (equally valid) A."""
    deg = models["I"].with_values(angle_unit="deg")
    A = run(deg, until="ABMAT")["ABMAT"].A
    cxx, _, _ = hand_damping("I", phi=math.radians(45))
    assert A[1, 1] == pytest.approx(-cxx / MASS, rel=1e-12)
    assert abs(A[1, 1] - TABLE_4_1_2["I"][1][1]) > 30
    # The rotation is orthogonal: the eigenvalues do not depend on the angle.
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(A)),
                               np.sort_complex(run(models["I"], until="EIGEN")["EIGEN"]
                                               .eigenvalues), rtol=1e-9)


def test_section_4_1_1_uncoupled_coefficients(models):
    """§4.1.1: a_x2 = 85.532 and a_y2 = 429.840 — the x and y damping terms of A."""
    A = run(models["I"], until="ABMAT")["ABMAT"].A
    assert math.trunc(-A[1, 1] * 1000) / 1000 == 85.532
    assert math.trunc(-A[3, 3] * 1000) / 1000 == 429.840
    assert -A[1, 0] == 20000.0 and -A[3, 2] == 20000.0
