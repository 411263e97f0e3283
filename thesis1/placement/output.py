"""Output feedback u = K₀ y + v = K₀ C x + v (§2.2, eq. 2.6–2.7): p = rank C poles placed.

The closed loop is ẋ = (A + B K₀ C) x + B v (eq. 2.7).  Exactly p = rank C of its poles can
always be placed [21, 22]; the other n − p land where they land (the thesis: "determining K₀
such that arbitrary pole placement is achieved is not easy").

The construction is the eigenvector one: for each pole λ_i the pairs (v_i, w_i) with

    (A − λ_i I) v_i + B w_i = 0                         (A + B K₀ C) v_i = λ_i v_i

form the null space N(λ_i) of [A − λ_i I, B] (m-dimensional for a controllable pair); with
w_i = K₀ C v_i for every i,

    K₀ [C v_1, …, C v_p] = [w_1, …, w_p],   K₀ = W (C V)⁻¹.

A conjugate pair λ, λ̄ gives the real columns Re v, Im v (and Re w, Im w), so K₀ is real.  In
N(λ_i) the direction z_i with the largest ‖C v‖ per unit ‖(v, w)‖ (the first right singular
vector of C N_v(λ_i)) is a candidate, with the next ones; for a pair also the mixes
z₁ ± j z₂ of the first two, which give Re v and Im v independent images C v (without them the
rotor's displacement sensors see C Re v ∥ C Im v).  The choice with the best-conditioned C V
is kept.
"""

from __future__ import annotations

from itertools import product

import numpy as np

from .errors import PlacementError

__all__ = ["output_gain", "output_rank"]


def _null_space(M: np.ndarray) -> np.ndarray:
    """An orthonormal basis of the null space of M (by the SVD, numpy only: the batch mode
    does not import scipy)."""
    _, s, Vh = np.linalg.svd(M)
    tol = max(M.shape) * np.finfo(float).eps * (s[0] if len(s) else 0.0)
    rank = int(np.sum(s > tol))
    return Vh[rank:].conj().T


def output_rank(C: np.ndarray) -> int:
    """p = rank C (the number of poles output feedback can place)."""
    return int(np.linalg.matrix_rank(np.asarray(C, dtype=float)))


def _units(poles) -> list[tuple[complex, bool]]:
    """The poles as (λ, is_pair): real poles alone, a conjugate pair once (+Im)."""
    rest = [complex(p) for p in poles]
    out = []
    while rest:
        p = rest.pop(0)
        if abs(p.imag) <= 1e-12 * max(1.0, abs(p)):
            out.append((complex(p.real, 0.0), False))
            continue
        j = min(range(len(rest)), key=lambda k: abs(rest[k] - p.conjugate()))
        rest.pop(j)
        out.append((p if p.imag > 0 else p.conjugate(), True))
    return out


def output_gain(A, B, C, poles) -> tuple[np.ndarray, float]:
    """K₀ (m × p) of u = K₀ y with p = rank C of the eigenvalues of A + B K₀ C at ``poles``.

    Returns K₀ and cond(C V), the conditioning of the solve K₀ = W (C V)⁻¹.

    Raises
    ------
    PlacementError
        The pole count is not p, C has dependent rows, or no choice of eigenvectors gives an
        invertible C V (a pole that is an uncontrollable or unobservable mode, say).
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    C = np.asarray(C, dtype=float)
    n, m = B.shape
    p = output_rank(C)
    if C.shape[0] != p:
        raise PlacementError(f"output: C has {C.shape[0]} rows but rank {p}: drop the "
                             f"dependent outputs")
    poles = [complex(z) for z in poles]
    if len(poles) != p:
        raise PlacementError(f"output: expected p = rank C = {p} poles (output feedback "
                             f"places exactly p, eq. 2.7), got {len(poles)}")
    units = _units(poles)
    candidates = []                       # per unit: the directions to try, best first
    for lam, pair in units:
        shift = lam if pair else lam.real                 # real pole: a real null space
        N = _null_space(np.hstack([A - shift * np.eye(n), B]))      # (n + m) × k
        if N.shape[1] == 0:
            raise PlacementError(f"output: [A − λI, B] has full rank at λ = {lam:g}: "
                                 f"(A, B) cannot take that pole", "output-full-rank",
                                 pole=complex(lam))
        _, s, Vh = np.linalg.svd(C @ N[:n], full_matrices=False)
        dirs = [N @ Vh[k].conj() for k in range(len(s))]
        if pair and len(dirs) > 1:
            # Re v and Im v must give independent C v: mix two directions a quarter turn
            # apart (x and y displacements in quadrature, for the rotor's sensors)
            dirs = [dirs[0] + 1j * dirs[1], dirs[0] - 1j * dirs[1]] + dirs
        candidates.append(dirs)
    best = None
    for choice in product(*[range(len(c)) for c in candidates]):
        V, W = [], []
        for (lam, pair), dirs, k in zip(units, candidates, choice):
            vw = dirs[k]
            v, w = vw[:n], vw[n:]
            if pair:
                V += [v.real, v.imag]
                W += [w.real, w.imag]
            else:
                V.append(np.real(v))
                W.append(np.real(w))
        CV = C @ np.column_stack(V)
        cond = float(np.linalg.cond(CV))
        if best is None or cond < best[0]:
            best = (cond, CV, np.column_stack(W))
        if cond < 10:
            break
    cond, CV, W = best
    if not np.isfinite(cond) or cond > 1e14:
        raise PlacementError(f"output: C V is singular (cond {cond:.1e}) for every choice of "
                             f"eigenvectors: these poles cannot be placed by u = K₀ y",
                             "output-CV-singular", cond=cond)
    K0 = np.linalg.solve(CV.T, W.T).T
    return K0, cond
