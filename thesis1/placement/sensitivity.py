"""How far the eigenvalues of a closed loop A + F₁ F₂ … move when its stored factors are rounded.

A gain is used in floating point: A, B and K (or L and C, or K₀ and C) are stored to 16 digits,
so what the gain really gives is the closed loop of *some* matrices within one rounding of the
stored ones.  Where the eigenvalues are ill-conditioned, a change of one unit in the last place
of those entries moves them far, and the miss of the exact closed loop of the stored matrices
(what 34-digit arithmetic computes) is luck.

**The figure: a first-order bound, componentwise and structured.**  Let λ be a simple
eigenvalue of M = A + Σ_k P_k, P_k = F_k1 F_k2 … F_kr a product of stored factors, with right
and left eigenvectors x and y (M x = λ x, yᴴ M = λ yᴴ).  Perturb every entry of every stored
matrix by a relative amount of at most u = 2⁻⁵³ (the unit roundoff: each stored double is
within u of any number that rounds to it): |δA| ≤ u|A|, |δF_ki| ≤ u|F_ki|.  To first order
(Wilkinson's perturbation of a simple eigenvalue, δλ = yᴴ δM x / yᴴ x; Golub & Van Loan,
*Matrix Computations*, 4th ed., §7.2.2; Higham, *Accuracy and Stability of Numerical
Algorithms*, 2nd ed., §7.2 for the componentwise form)

    |δλ| ≤ u ( |y|ᵀ |A| |x| + Σ_k Σ_i |yᴴ F_k1 … F_k,i−1| |F_ki| |F_k,i+1 … F_kr x| ) / |yᴴ x|,

and one choice of signs of the δ's attains it (up to √2 for a complex λ).  The products
yᴴ F_k1 … and … F_kr x are formed before the absolute values are taken: a gain of 10¹¹ that
places poles at −0.01 … −1000 (a random 12-state, 3-input system) has |B||K| ~ 10¹¹
while yᴴ B K x is moderate, and the bound on |A| + |B||K| (the plain componentwise condition
number) over-reports the movement there by 10¹¹.  The rounding of the product F₁ F₂ … itself
(forming A + B K, or u = K x in an implementation) is a relative error of the same order in the
factors and is covered by the same bound.

**In double precision** the eigenvalues are eig's and each carries its own error bound,
``eig_bound`` = u (‖D⁻¹MD‖_F ‖D⁻¹x‖ ‖D y‖ + |y|ᵀ k|F₁||F₂|… |x|) / |yᴴ x|: eig is backward
stable on the matrix it balances (its eigenvalue is exact for some D⁻¹MD + E, ‖E‖ of the order
of u ‖D⁻¹MD‖, D the balancing eig applies — LAPACK Users' Guide, 3rd ed., §4.8: the bound
ε‖A‖/s_i, s_i = |yᴴx|/‖x‖‖y‖), and forming M from its
factors rounds by k|F₁||F₂|… u componentwise (k the inner dimensions); a miss measured on
them is the exact closed loop's within that bound.  **Where it matters it is computed in
high precision** (``high=True``; COE asks for it up to :data:`HIGH_PRECISION_LIMIT` states
where the double figures reach its warning threshold): M is formed from the stored doubles
exactly and its eigenvalues and eigenvectors computed in :data:`HIGH_PRECISION_DIGITS`-digit
arithmetic (mpmath).  Those eigenvalues are the exact closed loop's (what double eig over- or
under-reports there), and the bound is evaluated on their eigenvectors.  Past
:data:`NONLINEAR` of a modulus the first-order bound no longer
describes the movement (a nearly defective pair moves as the square root of the perturbation,
and the bound may pass the eigenvalue's own size); there the figure of each such eigenvalue is
the bound capped at |λ| (a movement of 100 %: rounding decides the pole), raised to what is
measured where more: the eigenvalues of M for perturbed factors, again in 34 digits — for the
most sensitive eigenvalue, the two sign patterns that align each term with the real and the
imaginary direction, and two seeded random sign patterns — the largest movement over these
:data:`PERTURBATIONS` evaluations (the eigenvalues within :data:`NONLINEAR` keep their
bound).  Everything is a function of
the matrices alone (a fixed seed): one input, one figure.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..poles import POLE_WARNING, match_poles, sort_order

__all__ = ["ClosedLoop", "closed_loop", "TwoFigures", "mp_closed_loop", "first_order_movement",
           "UNIT_ROUNDOFF", "HIGH_PRECISION_LIMIT", "HIGH_PRECISION_DIGITS", "NONLINEAR",
           "PERTURBATIONS"]

#: u = 2⁻⁵³: the relative distance of a stored double from any number it rounds.
UNIT_ROUNDOFF = 2.0 ** -53
#: Up to this many states the closed loop is computed in high precision where it matters.
HIGH_PRECISION_LIMIT = 12
HIGH_PRECISION_DIGITS = 34
#: Past this relative bound the movement is measured by perturbed evaluations.
NONLINEAR = 1e-3
#: The perturbed evaluations made there (2 aligned with the worst eigenvalue, 2 random).
PERTURBATIONS = 4
_SEED = 20260525

Products = Sequence[Sequence[np.ndarray]]


@dataclass(frozen=True)
class ClosedLoop:
    """The eigenvalues of M = A + Σ products (THESIS1's order) and how far rounding moves them.

    ``eigenvalues`` are the exact closed loop's of the stored matrices (34 digits when
    ``high_precision``, else double eig's); ``movement`` is each one's absolute rounding-level
    movement (same order); ``eig_bound`` each one's own error bound (zero in high precision:
    34 digits leave far less than the doubles they are rounded to); ``method`` says how the
    movement was found (``"first-order"`` or ``"perturbed"``); ``eig_eigenvalues`` are double
    eig's, for the record."""

    eigenvalues: np.ndarray
    movement: np.ndarray
    eig_bound: np.ndarray
    high_precision: bool
    method: str
    eig_eigenvalues: np.ndarray


class TwoFigures:
    """What a check that judges by the worse of two figures has (COE, OBS): the per-pole
    ``exact_errors`` and ``rounding_errors`` (fields of the dataclass using it), their maxima,
    and whether rounding dominates past the warning threshold."""

    exact_errors: np.ndarray
    rounding_errors: np.ndarray

    @property
    def max_exact_error(self) -> float:
        return float(self.exact_errors.max()) if len(self.exact_errors) else 0.0

    @property
    def max_rounding_error(self) -> float:
        return float(self.rounding_errors.max()) if len(self.rounding_errors) else 0.0

    @property
    def fragile(self) -> bool:
        """Rounding-level changes of the stored matrices move the poles more than the exact
        loop misses them, beyond the warning threshold: the gain is numerically fragile."""
        return (self.max_rounding_error > self.max_exact_error
                and not self.max_rounding_error <= POLE_WARNING)


def _as_products(products: Products) -> list[list[np.ndarray]]:
    return [[np.atleast_2d(np.asarray(F, dtype=float)) for F in p] for p in products]


def first_order_movement(A: np.ndarray, products: Products, X: np.ndarray, Y: np.ndarray,
                         u: float = UNIT_ROUNDOFF) -> np.ndarray:
    """The first-order bound of the module docstring for each eigenvalue: X's columns the right
    eigenvectors, Y's the left ones (yᴴ M = λ yᴴ).  inf where yᴴ x = 0 (a defective
    eigenvalue)."""
    A = np.asarray(A, dtype=float)
    X = np.asarray(X, dtype=complex)
    Y = np.asarray(Y, dtype=complex)
    aX, aY = np.abs(X), np.abs(Y)
    total = np.einsum("ji,jk,ki->i", aY, np.abs(A), aX)
    for factors in _as_products(products):
        for i, F in enumerate(factors):
            left = Y.conj().T                       # rows: yᴴ
            for G in factors[:i]:
                left = left @ G
            right = X
            for G in reversed(factors[i + 1:]):
                right = G @ right
            total = total + np.einsum("il,lk,ki->i", np.abs(left), np.abs(F), np.abs(right))
    yx = np.abs(np.einsum("ji,ji->i", Y.conj(), X))
    with np.errstate(divide="ignore", invalid="ignore"):
        out = u * total / yx
    return np.where(np.isfinite(out), out, np.inf)


def _balancing(M: np.ndarray, sweeps: int = 64) -> np.ndarray:
    """The diagonal D (powers of 2) of Parlett & Reinsch's balancing — LAPACK's xGEBAL without
    its permutations, which eig applies before the QR algorithm — so that eig's backward
    error is u ‖D⁻¹ M D‖ rather than u ‖M‖.  numpy only (a batch run does not load scipy)."""
    n = M.shape[0]
    d = np.ones(n)
    A = np.abs(M).astype(float)
    np.fill_diagonal(A, 0.0)
    for _ in range(sweeps):
        done = True
        for i in range(n):
            c = float(np.sum(A[:, i] * d[i] / d))       # column i of D⁻¹ |M| D, off-diagonal
            r = float(np.sum(A[i, :] * d / d[i]))       # row i
            if c == 0.0 or r == 0.0:
                continue
            f, s = 1.0, c + r
            while c < r / 2.0:
                c, r, f = c * 2.0, r / 2.0, f * 2.0
            while c >= r * 2.0:
                c, r, f = c / 2.0, r * 2.0, f / 2.0
            if c + r < 0.95 * s:
                d[i] *= f
                done = False
        if done:
            break
    return d


def _double(M: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """eig's eigenvalues, right eigenvectors X and left ones Y = X⁻ᴴ (numpy only)."""
    with np.errstate(all="ignore"):
        w, X = np.linalg.eig(M)
        try:
            Y = np.linalg.inv(X).conj().T
        except np.linalg.LinAlgError:
            Y = np.full_like(X, np.nan)
    return w, X, Y


def _mp_context():
    import mpmath

    ctx = mpmath.mp.clone()          # a context of its own: the global precision is untouched
    ctx.dps = HIGH_PRECISION_DIGITS
    return ctx


def _mp_matrix(ctx, A: np.ndarray, products: list[list[np.ndarray]]):
    M = ctx.matrix(np.asarray(A, dtype=float).tolist())
    for factors in products:
        P = ctx.matrix(factors[0].tolist())
        for F in factors[1:]:
            P = P * ctx.matrix(F.tolist())
        M = M + P
    return M


def _real_where_real(w: np.ndarray) -> np.ndarray:
    """M is real: an imaginary part below 1e-16 of |λ| (the 34-digit QR's residue, beneath
    what a double of λ can hold) is zero."""
    w = w.copy()
    tiny = np.abs(w.imag) <= 1e-16 * np.abs(w)
    w[tiny] = w[tiny].real
    return w


def mp_closed_loop(A, products, vectors: bool):
    """Eigenvalues (and right, left eigenvector columns) of A + Σ products, formed exactly from
    the doubles and solved in 34 digits, rounded to complex doubles; None if mpmath fails."""
    ctx = _mp_context()
    try:
        M = _mp_matrix(ctx, A, products)
        n = M.rows
        if not vectors:
            ev = ctx.eig(M, left=False, right=False)
            return _real_where_real(np.array([complex(z) for z in ev], dtype=complex))
        ev, EL, ER = ctx.eig(M, left=True, right=True)
    except (ZeroDivisionError, ValueError, ArithmeticError):
        return None
    w = _real_where_real(np.array([complex(z) for z in ev], dtype=complex))
    X = np.array([[complex(ER[j, i]) for i in range(n)] for j in range(n)], dtype=complex)
    # mpmath's left eigenvectors are rows with EL M = E EL: y = conj(row)
    Y = np.array([[complex(EL[i, j]) for i in range(n)] for j in range(n)],
                 dtype=complex).conj()
    return w, X, Y


def _signs(Y: np.ndarray, X: np.ndarray, A, products, i: int, direction: complex
           ) -> tuple[np.ndarray, list[list[np.ndarray]]]:
    """The signs of δA and of each δF that align every first-order term of eigenvalue i with
    ``direction`` (1 or 1j) — the perturbation that attains the bound's real or imaginary part."""
    y, x = Y[:, i], X[:, i]
    c = np.conj(direction) * np.conj(np.vdot(y, x)) / max(abs(np.vdot(y, x)), 1e-300)
    sA = np.sign(np.real(c * np.outer(y.conj(), x)))
    out = []
    for factors in products:
        signs = []
        for k, F in enumerate(factors):
            left = y.conj()
            for G in factors[:k]:
                left = left @ G
            right = x
            for G in reversed(factors[k + 1:]):
                right = G @ right
            signs.append(np.sign(np.real(c * np.outer(left, right))))
        out.append(signs)
    return sA, out


def _perturbed_movement(A, products, w, X, Y, worst: int, u: float) -> np.ndarray | None:
    """The largest movement of each eigenvalue over :data:`PERTURBATIONS` 34-digit
    evaluations of the closed loop of factors perturbed by u in every entry."""
    rng = np.random.default_rng(_SEED)
    patterns = [_signs(Y, X, A, products, worst, d) for d in (1.0, 1j)]
    for _ in range(PERTURBATIONS - len(patterns)):
        patterns.append((rng.choice([-1.0, 1.0], size=np.shape(A)),
                         [[rng.choice([-1.0, 1.0], size=F.shape) for F in p] for p in products]))
    moved = np.zeros(len(w))
    for sA, sF in patterns:
        Ap = A * (1 + u * sA)
        Pp = [[F * (1 + u * s) for F, s in zip(p, ss)] for p, ss in zip(products, sF)]
        ev = mp_closed_loop(Ap, Pp, vectors=False)
        if ev is None:
            return None
        hit, _ = match_poles(ev, list(w))
        moved = np.maximum(moved, np.abs(hit - w))
    return moved


def closed_loop(A: np.ndarray, products: Products, *, high: bool = False,
                u: float = UNIT_ROUNDOFF) -> ClosedLoop:
    """The eigenvalues of M = A + Σ_k F_k1 F_k2 … (``products``: the signed stored factors,
    e.g. ``[(B, K)]``, ``[(-L, C)]``, ``[(B, K0, C)]``) and their rounding-level movement
    (module docstring); ``high`` computes them in 34 digits (the caller keeps it to
    :data:`HIGH_PRECISION_LIMIT` states: a 12-state matrix takes about a second)."""
    A = np.asarray(A, dtype=float)
    prods = _as_products(products)
    M = A.copy()
    for factors in prods:
        P = factors[0]
        for F in factors[1:]:
            P = P @ F
        M = M + P
    n = A.shape[0]
    if n == 0:
        empty = np.zeros(0, dtype=complex)
        return ClosedLoop(empty, np.zeros(0), np.zeros(0), False, "first-order", empty)
    if not np.all(np.isfinite(M)):
        eig = np.full(n, complex(np.nan, np.nan))
        return ClosedLoop(eig, np.full(n, np.inf), np.full(n, np.inf), False, "first-order",
                          eig)
    w, X, Y = _double(M)
    s = first_order_movement(A, prods, X, Y, u)
    formed = np.zeros_like(A)              # the rounding of forming the products: γ_k |F₁||F₂|…
    for factors in prods:
        P = np.abs(factors[0])
        for F in factors[1:]:
            P = P @ np.abs(F)
        formed = formed + sum(F.shape[0] for F in factors[1:]) * P
    dscale = _balancing(M)                 # eig's backward error is the balanced matrix's
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        Mb = M * (dscale[None, :] / dscale[:, None])
        own = u * (float(np.linalg.norm(Mb)) * np.linalg.norm(X / dscale[:, None], axis=0) *
                   np.linalg.norm(Y * dscale[:, None], axis=0)
                   + np.einsum("ji,jk,ki->i", np.abs(Y), formed, np.abs(X))) / \
            np.abs(np.einsum("ji,ji->i", Y.conj(), X))
    own = np.where(np.isfinite(own), own, np.inf)
    eig = w[sort_order(w)]
    method = "first-order"
    if high:
        got = mp_closed_loop(A, prods, vectors=True)
        if got is None:
            high = False
        else:
            w, X, Y = got
            own = np.zeros(n)
            s = first_order_movement(A, prods, X, Y, u)
            with np.errstate(divide="ignore", invalid="ignore"):
                rel = s / np.maximum(np.abs(w), np.finfo(float).tiny)
            if not float(np.nanmax(rel)) <= NONLINEAR:
                worst = int(np.nanargmax(np.where(np.isfinite(rel), rel, np.inf)))
                moved = _perturbed_movement(A, prods, w, X, Y, worst, u)
                if moved is not None:            # the bound, capped at |λ|, or the measured
                    capped = np.minimum(s, np.abs(w))
                    s = np.where(rel <= NONLINEAR, s, np.maximum(capped, moved))
                    method = "perturbed"
    order = sort_order(w)
    return ClosedLoop(eigenvalues=w[order], movement=np.asarray(s, dtype=float)[order],
                      eig_bound=np.asarray(own, dtype=float)[order], high_precision=high,
                      method=method, eig_eigenvalues=eig)
