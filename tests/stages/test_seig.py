"""SEIG: the rows k_i of Â and B̂ (eq. 2.73) are those of the cumulative indices."""

from __future__ import annotations

import numpy as np


def test_seig_rows_are_the_cumulative_indices(case):
    _, _, _, r = case
    assert list(r["SEIG"].rows) == np.cumsum([p for p in r["COM"].indices if p]).tolist()
    assert np.array_equal(r["SEIG"].A_rows, r["ATRA"].A_hat[[k - 1 for k in r["SEIG"].rows]])
