"""thesis1.present.format: E15.8, engineering notation, table numbers, round-off, names."""

from __future__ import annotations

import math
from decimal import Decimal

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from thesis1.present.format import (ROUNDOFF, eng, fit_decimals, format_number, fortran_e,
                                    matrix_cells, printable, without_roundoff)


# -- E15.8 ---------------------------------------------------------------------------------

@pytest.mark.parametrize("x, text", [
    (-20000.0, "-0.20000000E+05"),               # the dynamic matrix's −k_s/M (Table 4.1.2)
    (0.04, "0.40000000E-01"),                    # 1/M of the input matrix
    (0.0, "0.00000000E+00"),
    (-0.0, "0.00000000E+00"),
    (123.456789012, "0.12345679E+03"),
    (9.9999999999, "0.10000000E+02"),            # rounding carries into the exponent
    (5e-324, "0.49406565E-323"),                 # the smallest subnormal
    (1.7976931348623157e308, "0.17976931E+309"),
    (math.inf, "inf"), (-math.inf, "-inf"), (math.nan, "nan"),
])
def test_fortran_e(x, text):
    assert fortran_e(x) == text.rjust(15)


@settings(max_examples=300, deadline=None)
@given(st.floats(allow_nan=False, allow_infinity=False))
def test_fortran_e_is_eight_correctly_rounded_digits(x):
    s = fortran_e(x).strip()
    mantissa, exp = s.split("E")
    assert len(mantissa.lstrip("-")) == 10 and mantissa.lstrip("-").startswith("0.")
    value = Decimal(mantissa) * Decimal(10) ** int(exp)
    if x == 0:
        assert value == 0
        return
    # within half a unit of the eighth digit of the exact binary value
    ulp = Decimal(10) ** (int(exp) - 8)
    assert abs(value - Decimal(x)) <= ulp / 2
    assert Decimal("0.1") <= abs(Decimal(mantissa)) < 1


# -- engineering notation ------------------------------------------------------------------

@pytest.mark.parametrize("x, decimals, text", [
    (-176.5578, 3, "-176.558e+00"),
    (499784.0, 3, "499.784e+03"),
    (5.868, 3, "5.868e+00"),
    (999.9996, 3, "1.000e+03"),                  # rounding reaches the next power of 1000
    (9.997409174127119e-06, 2, "10.00e-06"),
    (0.0, 2, "0.00e+00"),
    (5e-324, 3, "4.941e-324"),
    (-1e5, 0, "-100e+03"),
    (math.inf, 3, "inf"), (math.nan, 3, "nan"),
])
def test_eng(x, decimals, text):
    assert eng(x, decimals) == text


@settings(max_examples=300, deadline=None)
@given(st.floats(allow_nan=False, allow_infinity=False).filter(lambda v: v != 0),
       st.integers(0, 6))
def test_eng_mantissa_and_power(x, decimals):
    s = eng(x, decimals)
    mantissa, exp = s.split("e")
    assert int(exp) % 3 == 0
    assert len(mantissa.lstrip("-").split(".")[0]) in (1, 2, 3)
    assert (len(mantissa.split(".")[1]) if "." in mantissa else 0) == decimals
    # the mantissa is x / 10^exp rounded to `decimals` decimals
    exact = Decimal(x).scaleb(-int(exp))
    assert abs(Decimal(mantissa) - exact) <= Decimal(1).scaleb(-decimals) / 2


# -- table numbers ---------------------------------------------------------------------------

def test_format_number_spells_out_what_is_not_a_number():
    assert format_number(36.6308, ".4g") == "36.63"
    assert format_number(math.inf) == "inf"
    assert format_number(-math.inf) == "-inf"
    assert format_number(math.nan) == "-"
    assert format_number(None) == "-"


# -- round-off and zeros -----------------------------------------------------------------------

def test_roundoff_is_shown_as_the_zero_it_stands_for():
    # Model I's T-matrix as computed: 25·I with round-off of 1e-13 … 1e-17 (TMAT)
    T = np.array([[25.0, 0.0, -3.1229291e-14, 1.140699e-17],
                  [0.0, 25.0, -2.2813979e-13, -3.6132476e-14],
                  [0.0, 0.0, 25.0, 0.0], [0.0, 0.0, 0.0, 25.0]])
    clean = without_roundoff(T)
    assert np.array_equal(clean, 25.0 * np.eye(4))
    assert not np.signbit(clean).any()                  # no −0
    assert T[0, 2] != 0                                  # the input is not changed


def test_roundoff_is_relative_to_its_row_and_column():
    # a rotor's B (1/M = 0.04) beside a tiny entry 1e-15 above the threshold 1e-12·0.04
    B = np.array([[0.04, 5e-13], [1e-14, 0.04]])
    clean = without_roundoff(B)
    assert clean[0, 1] == 5e-13 and clean[1, 0] == 0.0
    assert ROUNDOFF * 0.04 == pytest.approx(4e-14)
    tiny = np.array([[1e-20, 3e-21]])                    # small, but all of one scale
    assert np.array_equal(without_roundoff(tiny), tiny)
    with_nan = np.array([[np.nan, 1.0, 1e-15]])
    out = without_roundoff(with_nan)
    assert np.isnan(out[0, 0]) and out[0, 1] == 1.0 and out[0, 2] == 0.0


def test_a_structural_entry_is_never_hidden_by_the_scale_of_other_rows():
    # Model III with M = 1e-9 kg (issue 19): ẋ = v's 1 beside k_s/M = 5e14 and c/M ≈ 2e11;
    # a matrix-wide threshold (1e-12 · 5e14 = 500) printed row 1 as 0 0 0 0
    A = np.array([[0.0, 1.0, 0.0, 0.0], [-5e14, -2.3e11, 0.0, -1.3e11],
                  [0.0, 0.0, 0.0, 1.0], [0.0, -1.3e11, -5e14, -1.2e12]])
    assert np.array_equal(without_roundoff(A), A)
    # round-off in a row of ones is still round-off there
    A[0, 3] = 3e-13
    assert without_roundoff(A)[0, 3] == 0.0
    # a lone entry of a row whose column is large: kept (it is its row's scale)
    assert without_roundoff(np.array([[1e-14, 0.0], [0.04, 0.04]]))[0, 0] == 1e-14


def test_zeros_are_written_0_on_the_units_digit():
    cells = matrix_cells(np.array([[-20000.0, 0.0], [1.0, 0.04]]), 2)
    assert cells == [["-20.00e+03", "0       "], ["1.00e+00", "40.00e-03"]]
    width = max(len(c) for row in cells for c in row)
    column = [row[1].rjust(width) for row in cells]
    # the 0 sits where the units digit of 40.00e-03 is
    assert column[0].index("0") == column[1].index(".") - 1


def test_one_precision_for_several_matrices():
    A = np.array([[0.0, 1.0, 0.0, 0.0], [-20000.0, -0.234700, 0.0, -0.125189],
                  [0.0, 0.0, 0.0, 1.0], [0.0, -0.125189, -20000.0, -1.179016]])
    B = np.array([[0.0, 0.0], [0.04, 0.0], [0.0, 0.0], [0.0, 0.04]])
    width = 52
    d_a, d_b = fit_decimals(A, width), fit_decimals(B, width)
    assert (d_a, d_b) == (3, 5)                          # alone, B would get more digits
    assert fit_decimals([A, B], width) == d_a
    # the fitted precision is the largest that fits: one more decimal does not
    cells = matrix_cells(A, d_a)
    w = max(len(c) for row in cells for c in row)
    assert 4 * (w + 1) - 1 <= width
    wider = matrix_cells(A, d_a + 1)
    assert 4 * (max(len(c) for row in wider for c in row) + 1) - 1 > width


# -- names -------------------------------------------------------------------------------------

@pytest.mark.parametrize("raw, shown", [
    ("III", "III"),
    ("Ротор", "Ротор"),
    ("a b/c", "a b/c"),
    ("x\nRESULT: ok", "x\\nRESULT: ok"),
    ("x\r RESULT: ok", "x\\r RESULT: ok"),
    ("\x1b[32mok\x1b[0m", "\\x1b[32mok\\x1b[0m"),
    ("abc\u202edef", "abc\\u202edef"),                 # a right-to-left override
    ("a\u2028b", "a\\u2028b"),                          # a line separator
    ("tab\there", "tab\\there"),
])
def test_printable_escapes_what_would_move_the_cursor(raw, shown):
    assert printable(raw) == shown
    assert "\n" not in printable(raw) and "\r" not in printable(raw)


# -- matrix literals (the app's `y`) ----------------------------------------------------------

def test_matrix_literal_reads_back_bit_for_bit_in_numpy_and_matlab():
    from thesis1.present.format import matrix_literal

    rng = np.random.default_rng(7)
    K = rng.normal(size=(3, 5)) * 10.0 ** rng.integers(-12, 12, size=(3, 5))
    K[0, 0], K[1, 1], K[2, 2] = 1e-300, -0.0, 0.1 + 0.2          # tiny, signed zero, 0.30…04
    ns = {"np": np}
    exec(matrix_literal(K, "numpy", "K"), ns)
    assert np.array_equal(ns["K"], K) and np.signbit(ns["K"][1, 1])
    text = matrix_literal(K, "matlab", "K")
    assert text.startswith("K = [") and text.endswith("];") and text.count(";") == 3
    rows = [[float(v) for v in row.split()] for row in text[len("K = ["):-2].split(";")]
    assert np.array_equal(np.array(rows), K)
    assert "0.30000000000000004" in text                          # nothing rounded


def test_matrix_literal_writes_non_finite_values_and_refuses_an_unknown_style():
    from thesis1.present.format import matrix_literal

    v = np.array([[np.nan, np.inf, -np.inf]])
    assert matrix_literal(v) == "np.array([[np.nan, np.inf, -np.inf]])"
    assert matrix_literal(v, "matlab") == "[NaN Inf -Inf]"
    with pytest.raises(ValueError, match="style must be one of numpy, matlab, got 'julia'"):
        matrix_literal(v, "julia")
