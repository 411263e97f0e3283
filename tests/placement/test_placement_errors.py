"""A placement method that cannot place says why as a code and its figures (PlacementError),
GAIN stops with that code, and its words are the method's own line."""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.findings import Stopped
from thesis1.placement import PlacementError, place
from thesis1.present.findings import finding_text

A3 = np.diag([-1.0, -1.0, -2.0])                # a repeated eigenvalue, one input: rank 2
B3 = np.ones((3, 1))
JORDAN = np.array([[0.0, 1.0], [0.0, 0.0]])      # not diagonalizable

CASES = [
    ("modal", JORDAN, np.array([[0.0], [1.0]]), [-1, -2], {}, "modal-not-diagonalizable"),
    ("luenberger", A3, B3, [-1, -2, -3, -4], {}, "placement-poles"),
    ("direct", A3, B3, [-5, -6, -7, -8], {}, "placement-poles"),
    ("output", np.diag([1.0, 2, 3, 4]), np.eye(4)[:, :1], [-1, -2], {"C": np.eye(4)[:2]},
     "output-CV-singular"),
    ("lqr", np.eye(2), np.zeros((2, 1)), [-1, -2], {}, "placement-failed"),
]


@pytest.mark.parametrize("method, A, B, poles, kw, code", CASES, ids=[c[0] for c in CASES])
def test_the_code_and_its_words_are_the_methods_line(method, A, B, poles, kw, code):
    with pytest.raises(PlacementError) as info:
        place(method, A, B, poles, **kw)
    e = info.value
    assert e.code == code
    assert finding_text(Stopped("GAIN", e.code, e.values)) == str(e)


def test_the_figures_are_data():
    with pytest.raises(PlacementError) as info:
        place("modal", JORDAN, np.array([[0.0], [1.0]]), [-1, -2])
    e = info.value
    assert e.values["limit"] == 1e7 and e.values["cond"] > 1e7       # M is singular: cond huge
    with pytest.raises(PlacementError) as info:
        place("direct", A3, B3, [-5, -6, -7, -8])
    assert dict(info.value.values) == {"method": "direct", "split": "pole-count", "n_bar": 2,
                                       "n": 3, "given": 4}
