"""The thesis's own tables and §4.1.1's readings, reproduced by ABMAT and EIGEN."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thesis_data import MASS, SPRING, TABLE_4_1_2, TABLE_4_1_3, hand_damping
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


@pytest.mark.parametrize("name", ["I", "II", "III", "IV"])
def test_table_4_1_3_eigenvalues(models, name):
    ev = run(models[name], until="EIGEN")["EIGEN"].eigenvalues
    remaining = list(ev)
    for printed in TABLE_4_1_3[name]:
        k = min(range(len(remaining)), key=lambda i: abs(remaining[i] - printed))
        z = remaining.pop(k)
        assert abs(z.real - complex(printed).real) <= 0.002, (name, printed, z)
        assert abs(z.imag - complex(printed).imag) <= 0.002, (name, printed, z)


def test_section_4_1_1_model_I_directions_and_settling_times(models):
    """§4.1.1: the complex pair belongs to x, the two real poles to y; 2 % settling times
    0.102 s (x) and 0.076 s (y)."""
    eig = run(models["I"], until="EIGEN")["EIGEN"]
    for mode in eig.modes:
        assert mode.direction == ("x" if mode.eigenvalue.imag != 0 else "y")
    ts = eig.settling_times
    # y: the slowest y pole is −52.13, 4/52.13 = 0.0767 s, which the thesis truncates to 0.076.
    assert ts["y"] == pytest.approx(4 / 52.1305, rel=1e-4)
    assert math.floor(ts["y"] * 1000) / 1000 == 0.076
    # x: exactly 4/39.795 = 0.1005 s; the thesis read σ ≈ −39 off Fig. 4.1.2 ("−39 ± i135"),
    # and 4/39 = 0.1026 truncates to its 0.102.
    assert ts["x"] == pytest.approx(4 / 39.7947, rel=1e-4)
    sigma_read = math.trunc(-max(m.eigenvalue.real for m in eig.modes if m.direction == "x"))
    assert sigma_read == 39
    assert math.floor(4 / sigma_read * 1000) / 1000 == 0.102
    # "the multiplication of these poles is 19746 and the addition is 78": the thesis's
    # −39 ± i135 is our x pair with both parts truncated to whole numbers.
    pair = next(m.eigenvalue for m in eig.modes if m.direction == "x" and m.eigenvalue.imag > 0)
    re_read, im_read = math.trunc(-pair.real), math.trunc(pair.imag)
    assert (re_read ** 2 + im_read ** 2, 2 * re_read) == (19746, 78)


def test_section_4_1_1_uncoupled_coefficients(models):
    """§4.1.1: a_x2 = 85.532 and a_y2 = 429.840 — the x and y damping terms of A."""
    A = run(models["I"], until="ABMAT")["ABMAT"].A
    assert math.trunc(-A[1, 1] * 1000) / 1000 == 85.532
    assert math.trunc(-A[3, 3] * 1000) / 1000 == 429.840
    assert -A[1, 0] == 20000.0 and -A[3, 2] == 20000.0


def test_modes_are_consistent_with_their_eigenvalue(models):
    for mode in run(models["II"], until="EIGEN")["EIGEN"].modes:
        z = mode.eigenvalue
        assert mode.natural_frequency == pytest.approx(abs(z))
        assert mode.damping_ratio == pytest.approx(-z.real / abs(z))
        assert mode.settling_time == pytest.approx(4 / -z.real)
