"""COM against what §2.4 says it must give, computed here without thesis1.canonical: Q and the
controllability indices from the rank increments of [B, AB, …] (eq. 2.53–2.57). (TMAT, ATRA,
SEIG, DEIG, GAIN and COE are checked on the same random systems in their own files.)"""

from __future__ import annotations

import numpy as np

from thesis1.stages import run


def test_com_Q_and_the_indices_from_rank_increments(case):
    A, B, _, r = case
    n, m = B.shape
    com = r["COM"]
    Q = np.column_stack([np.linalg.matrix_power(A, j) @ B[:, i]
                         for i in range(m) for j in range(n)])
    assert np.allclose(com.Q, Q)
    # Kronecker: #{i : p_i ≥ k} = rank[B … A^{k−1}B] − rank[B … A^{k−2}B] (rows scheme)
    ranks = [0] + [np.linalg.matrix_rank(np.column_stack(
        [np.linalg.matrix_power(A, j) @ B for j in range(k)])) for k in range(1, n + 1)]
    for k in range(1, n + 1):
        assert sum(p >= k for p in com.indices) == ranks[k] - ranks[k - 1]
    P = np.column_stack([np.linalg.matrix_power(A, j) @ B[:, i]
                         for i, p in enumerate(com.indices) for j in range(p)])
    assert np.allclose(com.P, P)


def test_validation_and_com_share_one_system_and_one_crate():
    """The System is built once, when the model is validated, and the pipeline uses that same
    object and the crate search validation made (issue 8.2)."""
    from thesis1.model import bundled_models_path, load_models

    model = next(m for m in load_models(bundled_models_path()) if m.name == "III")
    r = run(model, 2)
    assert r.system is model.system
    assert r["COM"].crate is model.system.crate(model.selection)
    assert r["ABMAT"].A is model.system.A
