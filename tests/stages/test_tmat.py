"""TMAT: the rows e_i of P⁻¹ (eq. 2.62) and T (eq. 2.63), against what §2.4 says they must be
(computed here without thesis1.canonical)."""

from __future__ import annotations

import numpy as np


def test_tmat_e_rows_pick_the_last_vector_of_each_chain(case):
    _, _, _, r = case
    com, tm = r["COM"], r["TMAT"]
    k = np.cumsum([p for p in com.indices if p])
    # e_i = row k_i of P⁻¹ (eq. 2.62): e_i P is the unit row k_i
    assert np.allclose(tm.e @ com.P, np.eye(len(com.P))[k - 1], atol=1e-9)
