"""thesis1.numbers: the one exact formatter (text that reads back as the same double, bit for
bit) and the one display formatter, and their users — poles written into a models file, the
app's menu and edit line, matrices copied as source."""

from __future__ import annotations

import math
import struct

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from thesis1.model import format_pole, parse_models, parse_pole
from thesis1.numbers import (complex_text, display_text, exact_complex_text, exact_pole_text,
                             exact_text)


def bits(x: float) -> bytes:
    return struct.pack("<d", x)


#: Every double but NaN, with the edges drawn often: ±0, subnormals, the extremes.
DOUBLES = st.one_of(
    st.floats(allow_nan=False),
    st.sampled_from([0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1.7976931348623157e308,
                     -1.7976931348623157e308, 1e16, 9007199254740993.0, 0.1 + 0.2, 1e-7, 1e22]),
    st.floats(min_value=-1e-300, max_value=1e-300),
    st.floats(min_value=1e300, allow_infinity=False))
#: A pole is finite (parse_pole refuses inf and NaN).
FINITE = DOUBLES.filter(math.isfinite)


@settings(max_examples=500, deadline=None)
@given(DOUBLES)
def test_exact_text_reads_back_bit_for_bit(x):
    for text in (exact_text(x), exact_text(x, point=True)):
        assert bits(float(text)) == bits(x)


@settings(max_examples=500, deadline=None)
@given(DOUBLES)
def test_exact_text_is_repr_without_a_trailing_point_zero(x):
    r = repr(x)
    assert exact_text(x, point=True) == r
    assert exact_text(x) == (r[:-2] if r.endswith(".0") else r)
    assert len(exact_text(x)) <= len(r)


@settings(max_examples=500, deadline=None)
@given(FINITE, FINITE.filter(lambda v: v != 0))
def test_a_complex_pole_reads_back_bit_for_bit(re_, im):
    z = complex(re_, im)
    text = exact_complex_text(z)
    for parsed in (complex(text), parse_pole(text), parse_pole(format_pole(z))):
        assert (bits(parsed.real), bits(parsed.imag)) == (bits(re_), bits(im))


@settings(max_examples=300, deadline=None)
@given(FINITE)
def test_a_real_pole_is_written_as_a_number_that_reads_back(x):
    assert exact_complex_text(complex(x, 0.0)) == exact_text(x)
    assert isinstance(format_pole(x), float)
    assert bits(parse_pole(format_pole(x)).real) == bits(x)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(DOUBLES, DOUBLES), min_size=1, max_size=6))
def test_a_pole_list_reads_back(pairs):
    poles = [complex(a, b) for a, b in pairs]
    back = [complex(t) for t in exact_pole_text(poles).split(", ")]
    assert [(bits(z.real), bits(z.imag)) for z in back] == [
        (bits(p.real), bits(p.imag) if p.imag != 0 else bits(0.0)) for p in poles]


@pytest.mark.parametrize("x,text", [(0.1 + 0.2, "0.30000000000000004"), (5e5, "500000"),
                                    (-2.5e-07, "-2.5e-07"), (1e16, "1e+16"), (-0.0, "-0"),
                                    (1.5, "1.5"), (math.inf, "inf"), (-math.inf, "-inf")])
def test_exact_text_examples(x, text):
    assert exact_text(x) == text


@pytest.mark.parametrize("z,text", [(complex(-1.1, 0.5), "-1.1+0.5j"),
                                    (complex(-1, -0.5), "-1-0.5j"),
                                    (complex(-0.0, 2.0), "-0+2j"),
                                    (complex(3e-320, -1e300), "3e-320-1e+300j"),
                                    (complex(2.0, -0.0), "2")])
def test_exact_complex_examples(z, text):
    assert exact_complex_text(z) == text


def test_display_rounds_to_the_digits_asked():
    assert display_text(0.30000000000000004) == "0.3"
    assert display_text(123456789.0) == "1.23457e+08"
    assert display_text(math.pi, 3) == "3.14"
    assert complex_text(complex(-1.23456789, 0.5)) == "-1.23457+0.5j"
    assert complex_text(complex(-1.23456789, -0.5), 3) == "-1.23-0.5j"
    assert complex_text(-2.0) == "-2"


def test_a_saved_pole_set_reads_back_as_the_same_model():
    poles = [complex(-0.1 - 0.2, 1 / 3), complex(-0.1 - 0.2, -1 / 3)]
    text = ('[[model]]\nname = "m"\nA = [[0, 1], [-2, -3]]\nB = [[0], [1]]\n'
            f"poles = [{', '.join(repr(format_pole(p)) for p in poles)}]\n").replace("'", '"')
    assert parse_models(text)[0].pole_sets == (tuple(poles),)


def test_the_menu_shows_exact_text_on_the_edit_line():
    from thesis1.app.edits import apply_edit
    from thesis1.app.menu_rows import RowKind, menu_rows

    text = ('[[model]]\nname = "m"\nA = [[0, 1], [-20000000.5, 0.30000000000000004]]\n'
            'B = [[0], [1]]\npoles = ["-0.30000000000000004+1e-20j", "-0.30000000000000004-1e-20j"]\n')
    model = parse_models(text)[0]
    rows = {r.key: r for r in menu_rows(model)}
    assert rows["A"].kind is RowKind.MATRIX and rows["A"].kind == "matrix"
    assert rows["A"].edit_text == "[[0, 1], [-20000000.5, 0.30000000000000004]]"
    assert rows["9-12"].kind is RowKind.POLES
    assert rows["9-12"].edit_text == "-0.30000000000000004+1e-20j, -0.30000000000000004-1e-20j"
    for row in (rows["A"], rows["9-12"]):        # the edit line as it starts reads back
        assert apply_edit(model, 1, row, row.edit_text) == model
