"""LQR's weights checked (the model layer's part of method "lqr"): Q and R as matrices, and
why the Riccati equation of :mod:`thesis1.placement.lqr` would have no stabilising solution —
Q not symmetric positive semi-definite, R not positive definite, (A, B) not stabilisable, (Q, A)
not detectable (the PBH tests on the eigenvalues with Re ≥ 0)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..numbers import pole_text

__all__ = ["weight_matrices", "lqr_problems", "SYMMETRY_TOL"]

#: Q and R are symmetric when |M − Mᵀ| ≤ this × max |M|.
SYMMETRY_TOL = 1e-12


def weight_matrices(Q: Any, R: Any, n: int, m: int) -> tuple[np.ndarray, np.ndarray]:
    """Q (n × n) and R (m × m) as arrays: a list is a diagonal, None the identity."""
    def as_matrix(M, size, name):
        if M is None:
            return np.eye(size)
        M = np.asarray(M, dtype=float)
        if M.ndim == 1:
            M = np.diag(M)
        if M.shape != (size, size):
            raise ValueError(f"{name} must be {size} × {size} (or a list of {size}), "
                             f"got shape {M.shape}")
        return M
    return as_matrix(Q, n, "Q"), as_matrix(R, m, "R")


def _unstable_modes_seen(A: np.ndarray, M: np.ndarray, side: str) -> list[complex]:
    """The eigenvalues λ of A with Re λ ≥ 0 that fail the PBH test: rank [A − λI, M] < n
    (``side`` "right": stabilisability of (A, M = B)) or rank [A − λI; M] < n ("below":
    detectability of (M = Q, A))."""
    n = A.shape[0]
    a = max(float(np.linalg.norm(A)), 1e-300)
    Mn = M / max(float(np.linalg.norm(M)), 1e-300)        # each block on its own scale
    bad = []
    for lam in np.linalg.eigvals(A):
        if lam.real < -1e-12 * a:
            continue
        Al = (A - lam * np.eye(n)) / a
        P = np.hstack([Al, Mn]) if side == "right" else np.vstack([Al, Mn])
        s = np.linalg.svd(P, compute_uv=False)
        if s[n - 1] <= 1e-10 and not any(abs(lam - z) <= 1e-9 * a for z in bad):
            bad.append(complex(lam))
    return bad


def lqr_problems(A, B, Q, R) -> tuple[str, str] | None:
    """Why LQR cannot be solved on (A, B, Q, R): (the key, one line), or None."""
    A, B = np.asarray(A, float), np.asarray(B, float)
    for name, M, definite in (("Q", Q, False), ("R", R, True)):
        if not np.all(np.isfinite(M)):
            return name, "must be finite"
        big = float(np.abs(M).max()) if M.size else 0.0
        if np.abs(M - M.T).max() > SYMMETRY_TOL * max(big, 1e-300):
            return name, "must be symmetric"
        ev = np.linalg.eigvalsh(0.5 * (M + M.T))
        if definite and not ev.min() > 1e-12 * max(big, 1e-300):
            return name, (f"must be positive definite (smallest eigenvalue "
                          f"{ev.min():.3g})")
        if not definite and ev.min() < -1e-12 * max(big, 1e-300):
            return name, (f"must be positive semi-definite (smallest eigenvalue "
                          f"{ev.min():.3g})")
    bad = _unstable_modes_seen(A, B, "right")
    if bad:
        return "B", (f"(A, B) is not stabilisable: the eigenvalue(s) "
                     f"{pole_text(bad)} (Re ≥ 0) cannot be moved")
    bad = _unstable_modes_seen(A, Q, "below")
    if bad:
        return "Q", (f"(Q, A) is not detectable: Q does not see the eigenvalue(s) "
                     f"{pole_text(bad)} (Re ≥ 0)")
    return None
