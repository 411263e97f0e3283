"""LQR beside pole placement: K of u = K x minimising ∫ (xᵀ Q x + uᵀ R u) dt, from the
continuous algebraic Riccati equation.

    Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q = 0,      K = −R⁻¹ Bᵀ P

(the sign of u = K x + v, closed loop A + B K; the usual u = −K_lqr x has K_lqr = R⁻¹ Bᵀ P).  P
is ``scipy.linalg.solve_continuous_are``'s.  The poles are not asked for: LQR chooses them, and
with a diagonal R each loop keeps a gain margin from 1/2 to ∞ and a phase margin of at least
60° (Safonov & Athans 1977), which MARGINS shows beside the placed designs'.

Q (n × n, symmetric positive semi-definite) and R (m × m, symmetric positive definite) are
matrices or, for a diagonal, lists; by default Q = I and R = I.  (A, B) must be stabilisable
and (Q, A) detectable (no unstable mode unseen by Q): :func:`lqr_problems` says which fails.

>>> K = lqr_gain([[0, 1], [0, 0]], [[0], [1]], None, None)   # z'' = u, Q = I, R = 1
>>> K.round(6)                                # u = −z − √3 ż: the textbook's K_lqr = [1, √3]
array([[-1.      , -1.732051]])
"""

from __future__ import annotations

import numpy as np

from ..model.lqr import SYMMETRY_TOL, lqr_problems, weight_matrices
from .errors import PlacementError

__all__ = ["lqr_gain", "weight_matrices", "lqr_problems", "riccati", "SYMMETRY_TOL"]


def riccati(A, B, Q, R) -> np.ndarray:
    """P of Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q = 0 (``scipy.linalg.solve_continuous_are``;
    imported here: a batch run of the other methods imports no scipy)."""
    import scipy.linalg

    try:
        return scipy.linalg.solve_continuous_are(np.asarray(A, float), np.asarray(B, float),
                                                 Q, R)
    except (np.linalg.LinAlgError, ValueError) as e:
        raise PlacementError(f"lqr: the Riccati equation has no stabilising solution: "
                             f"{e}", "riccati-no-solution", reason=str(e)) from None


def lqr_gain(A, B, Q=None, R=None) -> np.ndarray:
    """K = −R⁻¹ Bᵀ P of u = K x + v (Q, R: matrices, lists for diagonals, None for I)."""
    A, B = np.asarray(A, float), np.asarray(B, float)
    if B.ndim == 1:
        B = B.reshape(-1, 1)
    n, m = A.shape[0], B.shape[1]
    try:
        Q, R = weight_matrices(Q, R, n, m)
    except ValueError as e:
        raise PlacementError(f"lqr: {e}") from None
    problem = lqr_problems(A, B, Q, R)
    if problem is not None:
        raise PlacementError(f"lqr: {problem[0]}: {problem[1]}")
    P = riccati(A, B, Q, R)
    return -np.linalg.solve(R, B.T @ P)
