"""Ackermann's procedure for a single-input system (§2.3.1).

With u = K x (eq. 2.9), the closed loop A + b K has the characteristic polynomial Δ(λ) of
the desired poles when (eq. 2.22)

    K = −(0, …, 0, 1) Q⁻¹ Δ(A),   Q = (b, A b, …, A^{n−1} b)  (eq. 2.12),

h = (0, …, 0, 1) Q⁻¹ being the last row of Q⁻¹ (eq. 2.16) and Δ(A) the desired polynomial
evaluated at A (Cayley–Hamilton, eq. 2.19–2.21).  Only h is needed, so Q is never inverted:
h solves Qᵀ hᵀ = e_n.
"""

from __future__ import annotations

import numpy as np

from .errors import PlacementError

__all__ = ["ackermann_gain", "last_row_of_inverse"]


def last_row_of_inverse(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """h = (0, …, 0, 1) Q⁻¹ for Q = (b, A b, …, A^{n−1} b) (eq. 2.12, 2.16)."""
    n = A.shape[0]
    cols = [b]
    for _ in range(n - 1):
        cols.append(A @ cols[-1])
    Q = np.column_stack(cols)
    e_n = np.zeros(n)
    e_n[-1] = 1.0
    try:
        return np.linalg.solve(Q.T, e_n)
    except np.linalg.LinAlgError:
        raise PlacementError("ackermann: Q = (b, A b, …) is singular: (A, b) is not "
                             "controllable", "ackermann-singular-Q") from None


def ackermann_gain(A, B, poles) -> np.ndarray:
    """K (1 × n) of u = K x by Ackermann's formula, eq. 2.22.

    Parameters
    ----------
    A : (n, n) array
    B : (n, 1) array — a single input; for m > 1 use ``direct`` (K = q p reduces (A, B) to
        the single-input pair (A, B q), §2.3.4)
    poles : n desired poles

    Returns
    -------
    K : (1, n) array, u = K x

    Notes
    -----
    Δ(A) is applied to h row by row (Horner's scheme on h: h Δ(A) = Σ a_k h A^{n−k}), so no
    power of A is formed.
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n = A.shape[0]
    if B.ndim == 1:
        B = B.reshape(-1, 1)
    if B.shape[1] != 1:
        raise PlacementError(f"ackermann: single input only (B has m = {B.shape[1]} columns); "
                             f"use method 'direct' (K = q p, §2.3.4) for m > 1")
    if len(poles) != n:
        raise PlacementError(f"ackermann: expected {n} poles, got {len(poles)}")
    h = last_row_of_inverse(A, B[:, 0])
    a = np.real(np.poly(np.asarray(poles, dtype=complex)))   # [1, a_1, …, a_n], eq. 2.14
    row = np.zeros(n)
    for coefficient in a:                                     # ((h a0) A + h a1) A + …
        row = row @ A + coefficient * h
    return -row.reshape(1, n)
