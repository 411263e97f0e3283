"""ATRA: Â = T A T⁻¹ and B̂ = T B (eq. 2.58) have the companion structure of eq. 2.64–2.65."""

from __future__ import annotations

import numpy as np


def test_atra_is_in_companion_form(case):
    A, B, _, r = case
    at, T = r["ATRA"], r["TMAT"].T
    assert np.allclose(at.A_hat @ T, T @ A, atol=1e-8 * np.linalg.norm(A))
    k = set(np.cumsum([p for p in r["COM"].indices if p]).tolist())
    n = A.shape[0]
    for row in range(1, n + 1):
        if row not in k:                   # eq. 2.64: the chain rows are unit rows …
            assert np.allclose(at.A_hat[row - 1], np.eye(n)[row], atol=1e-9)
            assert np.allclose(at.B_hat[row - 1], 0, atol=1e-9)   # … and see no input
    rows = sorted(k)
    Bm = at.B_hat[[x - 1 for x in rows]]
    assert np.allclose(np.tril(Bm, -1), 0, atol=1e-9) and np.allclose(np.diag(Bm), 1)
