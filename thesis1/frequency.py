"""Frequency responses of x' = A x + B u, y = C x: G(jω) = C (jωI − A)⁻¹ B on a grid (eq. 3.17),
its condition, its transfer-function coefficients (eq. 3.18–3.19), its resonances and a rotor's
unbalance response (§3.2.1) — the numerics of FREQ, usable on their own (MARGINS evaluates its
loop L(jω) = −K (jωI − A)⁻¹ B with :func:`frequency_response`).

**One reduction a loop, O(n²) a frequency.**  A is reduced once to its complex Schur form
A = U T Uᴴ (U unitary, T upper triangular; :func:`reduce`), so that

    G(jω) = (C U) (jωI − T)⁻¹ (Uᴴ B)

and each frequency is one triangular back substitution, done for the whole grid at once (a
loop over the n rows, each a BLAS product over every frequency and input): O(n² m) a point
against the O(n³) of a solve.  The Schur form is backward stable (the T computed is exactly
similar to A + E, ‖E‖ ≈ ε‖A‖) and so is the triangular solve, so X = (jωI − A)⁻¹ B is good
to about n·κ·ε relative to its norm, κ the condition of jωI − A — the accuracy an LU solve
gives — and each entry of G = C X to n·κ·ε ‖C‖ ‖X‖ (with C = I: relative to G's largest
entry at that ω).  Laub (1981) reduces to Hessenberg form for the same reason (SLICOT's
TB05AD).

**The condition, estimated.**  κ₁(jωI − T) = ‖jωI − T‖₁ ‖(jωI − T)⁻¹‖₁: the first norm exactly
(column sums of the triangle), the second by the first step of Hager's estimator (Hager 1984,
Higham 1988, as LAPACK's zlacn2 does for zgecon and TB05AD): y = M⁻¹ e/n solved beside G, then
z = M⁻ᴴ sign(y), and ‖M⁻¹‖₁ ≥ max(‖y‖₁, ‖z‖_∞).  That is a lower bound of κ₁(jωI − T), in
practice within a factor 4 (the tests check 10× against numpy's exact κ₁ on the bundled models
and on random systems); jωI − T has the 2-norm condition of jωI − A (they are unitarily
similar), its 1-norm condition is within a factor n of it.  Cost: two more columns per point
instead of forming the inverse (which costs 2–3 solves).

**The modal form of T, where its error bound allows.**  With T's eigenvectors R (upper
triangular, unit columns: Uᴴ V, the QR factor of A's eigenvectors V, so T R ≈ R Λ, Λ = diag T),
(jωI − T)⁻¹ = R (jωI − Λ)⁻¹ R⁻¹: G is its residues times 1/(jω − T_kk), one product over the
whole grid, and Hager's y and z above are three more (:func:`_evaluate_modal`) — the same
estimator of κ₁ of the same jωI − T.  Its rounding is bounded to first order, relative to
S = n κ₂ ε ‖C‖₂ ‖X_j‖₂ (κ₂ of jωI − A, X_j = (jωI − A)⁻¹ B_j: the stated accuracy), by
a + 2φ + θ (:func:`_modal`, each computed once a reduction): a for the eigenvectors' residual
F = T R − R Λ, measured (the modal form is exact for T − F R⁻¹; ‖A‖₂ ≤ ‖jωI − A‖₂ for a real
A), φ for solving s = R⁻¹ Uᴴ B and forming C U R (backward stable: what they carry in passes
through (jωI − T)⁻¹), θ for the sum over the modes (its terms' magnitudes against
‖C_i‖ ‖B_j‖ max_k 1/|jω − T_kk|, with ‖C_i‖ ≤ ‖C‖, max_k 1/|jω − T_kk| ≤ ‖(jωI − T)⁻¹‖₂ and
‖B_j‖ ≤ ‖jωI − A‖₂ ‖X_j‖).  The substitution's own first-order bound is √n S (its backward
error n ε |jωI − T|, and ‖|M|‖₂ ≤ √n ‖M‖₂); the Schur form's backward error is the same for
both.  The modal form is taken where (a + 2φ + θ)/√n ≤ :data:`MODAL_CONDITION` = 10: its G is
then within ten times the substitution's bound (on random systems of 4–100 states both are
within 0.02–0.9 S of a per-point solve); elsewhere — nearly parallel eigenvectors (R with a
diagonal entry below √ε is refused at once): a close pair, a nearly defective A — the
substitution.  The bound does not depend on ω, so one reduction takes one route for its whole
grid.  The modal form is the faster at every n (three n × n products and one pm × n product a
block of frequencies, against n row steps: 1.1–1.4× at 4–150 states).

Nothing here knows of a stage, a model or a presenter: arrays in, arrays out.
"""

from __future__ import annotations

import math
import threading
import warnings
from dataclasses import dataclass
from typing import Callable, Iterable

import numpy as np

from .simulate import probe

__all__ = ["Reduction", "reduce", "frequency_response", "responses", "phase_deg",
           "transfer_numerators", "numerator_levels", "characteristic_polynomial",
           "rounding_levels",
           "zero_modes", "default_grid", "dense_grid", "on_grid", "resonances", "orbit_peak",
           "unbalance_response", "rational_jw",
           "unbalance_peaks", "UnbalancePeaks", "sorted_unique", "COND_WARNING", "POINTS_PER_DECADE",
           "MIN_POINTS", "MAX_DEFAULT_POINTS", "ZERO_CHANNEL", "PROMINENCE", "LEVEL_SAMPLES",
           "LEVEL_MARGIN"]

EPS = float(np.finfo(float).eps)
SQRT_EPS = math.sqrt(EPS)

#: A solve of condition κ loses about log10(κ) digits; beyond this, FREQ warns (≤ 6 digits
#: left of G relative to its largest entry at that frequency).
COND_WARNING = 1e10
#: The default grid: this many points a decade, at least :data:`MIN_POINTS`.
POINTS_PER_DECADE = 100
MIN_POINTS = 200
#: ... and at most this many (modes 30 decades apart get 133 points a decade).
MAX_DEFAULT_POINTS = 4000
#: A channel whose largest magnitude is below this fraction of its output row's is taken as
#: structurally zero (a cross term that vanishes): it has no resonance.
ZERO_CHANNEL = 1e-10
#: A local maximum is a resonance when it stands at least this far (0.1 dB) above the lower of
#: the two valleys beside it.
PROMINENCE = 10 ** (0.1 / 20)
#: The Schur form from the eigenvectors' QR is accepted while its measured backward error is at
#: most this many n ε ‖A‖_F (:func:`reduce`).
SCHUR_TOLERANCE = 8.0
#: A loop's grid is evaluated on the modal form of its Schur factor, T = R Λ R⁻¹
#: (:func:`_evaluate_modal`: a few products over the whole grid instead of a substitution a row,
#: 1.1–1.4× faster at 4–150 states) where that form's first-order error bound is at most this
#: many times the substitution's (:func:`_modal`, the module's docstring).
MODAL_CONDITION = 10.0
#: The grid is evaluated a block of frequencies at a time: about this many complex numbers of
#: work array a block (2¹⁷, 2 MB: the whole default grid in one block up to 10 states; the
#: arrays are kept from call to call, :func:`_work`, so that no call maps fresh pages — on the
#: shared VM a page's first touch costs more than the arithmetic done on it — and then fewer,
#: longer blocks beat blocks that stay in cache: 1.3–1.7× faster than 2¹⁴ at 4 … 40 states) ...
_BLOCK_NUMBERS = 1 << 17
#: ... but at least this many frequencies (the loop over the n rows costs per block).
_BLOCK_POINTS = 512


def phase_deg(G: np.ndarray) -> np.ndarray:
    """The phase of G in degrees, unwrapped along the last axis (ω), starting in (−180, 180]."""
    return np.degrees(np.unwrap(np.angle(G), axis=-1))


# -- the evaluator ---------------------------------------------------------------------------

@dataclass(frozen=True)
class _Modal:
    """T = R Λ R⁻¹ (R upper triangular, unit columns: the eigenvectors' QR factor, Λ = diag T)
    in the products the grid needs: G(jω) = Σ_k res_k / (jω − T_kk) and Hager's two solves
    (:func:`_evaluate_modal`)."""

    residues: np.ndarray     # (p m, n): (C U R)_ik (R⁻¹ Uᴴ B)_kj, row i m + j
    start: np.ndarray        # (n, n) R diag(R⁻¹ e/n): y = M⁻¹ e/n = start (1/(jω − T_kk))
    Rh: np.ndarray           # (n, n) Rᴴ
    Rit: np.ndarray          # (n, n) R⁻ᵀ: z̄ = R⁻ᵀ conj(Rᴴ sign y / (jω − T_kk)*)
    factor: float            # ρ: its error bound over the substitution's (:func:`_modal`)


@dataclass(frozen=True)
class Reduction:
    """One loop reduced once: A = U T Uᴴ, with C U and Uᴴ B (:func:`reduce`)."""

    T: np.ndarray            # (n, n) complex upper triangular
    left: np.ndarray         # (p, n) C U
    right: np.ndarray        # (n, m) Uᴴ B
    modal: _Modal | None = None    # T's modal form, where its error bound allows (:func:`_modal`)

    @property
    def shape(self) -> tuple[int, int, int]:
        """(p, m, n): outputs, inputs, states."""
        return self.left.shape[0], self.right.shape[1], self.T.shape[0]

    def __call__(self, omega: np.ndarray, condition: bool = False
                 ) -> tuple[np.ndarray, np.ndarray | None]:
        """G(jω) at every ω (any shape): (p, m, *shape), and κ₁ per ω (*shape) or None."""
        G, cond, _ = self._blocks(omega, condition, False)
        return G, cond

    def evaluate(self, omega: np.ndarray, condition: bool = True
                 ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
        """G(jω), κ₁ per ω (or None) and the scale of G's accuracy per ω: ‖C‖₂ times the
        largest ‖(jωI − A)⁻¹ B_j‖₂ (G is good to about n κ ε times it, entry by entry)."""
        return self._blocks(omega, condition, True)

    def _blocks(self, omega: np.ndarray, condition: bool, scale: bool) -> tuple:
        w = np.asarray(omega, dtype=float)
        p, m, _ = self.shape
        G, cond, x = _evaluate(self, w.reshape(-1), condition, scale)
        if scale:
            x *= float(np.linalg.norm(self.left, 2)) if self.left.size else 0.0
        return (G.reshape((p, m) + w.shape), None if cond is None else cond.reshape(w.shape),
                None if x is None else x.reshape(w.shape))

    def channels(self, outputs: np.ndarray, inputs: np.ndarray, omega: np.ndarray
                 ) -> np.ndarray:
        """G_ij(jω) of one channel a row: row q of ``omega`` (K, P) for output ``outputs[q]``
        and input ``inputs[q]`` — one back substitution a point for that input only (the peak
        zoom's evaluator: O(n²) a point whatever p and m)."""
        W = np.asarray(omega, dtype=float)
        K, P = W.shape
        n = self.shape[2]
        out = np.empty((K, P), complex)
        rows = max(1, max(_BLOCK_POINTS, _BLOCK_NUMBERS // max(n, 1)) // max(P, 1))
        for a in range(0, K, rows):
            q = slice(a, a + rows)
            w = W[q].reshape(-1)
            with np.errstate(divide="ignore", invalid="ignore"):
                inv = 1.0 / (1j * w[None, :] - np.diag(self.T)[:, None])
            Y = np.repeat(self.right[:, inputs[q]], P, axis=1).astype(complex)[:, None, :]
            X = np.empty(Y.shape, complex)
            with np.errstate(all="ignore"):
                _back(self.T, inv, Y, X)
            X = X[:, 0]
            L = np.repeat(self.left[outputs[q]].T, P, axis=1)
            out[q] = (L * X).sum(axis=0).reshape(-1, P)
        return out


def reduce(A: np.ndarray, B: np.ndarray, C: np.ndarray | None = None) -> Reduction:
    """A complex Schur form of A with C U and Uᴴ B (C None: the identity, every state an
    output): one O(n³) reduction, then O(n² m) a frequency.

    From numpy alone where it is good enough: the eigenvectors V (``numpy.linalg.eig``), the
    unitary U of their QR factorization, and T = Uᴴ A U computed by unitary products, whose
    strictly lower triangle is dropped — T is then the exact Schur form of A + E with
    ‖E‖_F = ‖tril(Uᴴ A U, −1)‖_F, measured, and accepted when at most :data:`SCHUR_TOLERANCE`
    n ε ‖A‖_F (1–13 ε ‖A‖ on the bundled models and random systems of 10–100 states, even where
    V is nearly singular: the QR keeps the invariant subspaces).  Otherwise (a defective A
    whose eigenvectors do not span them) ``scipy.linalg.schur``, imported only then: a batch
    run of the bundled models imports no scipy.  Where the eigenvectors allow it, the modal
    form of T as well (:func:`_modal`)."""
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n = A.shape[0]
    if n == 0:
        return Reduction(np.zeros((0, 0), complex), np.zeros((0 if C is None else len(C), 0)),
                         np.zeros((0, B.shape[1])))
    U = R = None
    flat = A.reshape(-1)
    norm_a = math.sqrt(float(flat @ flat))                         # ‖A‖_F
    if math.isfinite(norm_a) or np.isfinite(flat).all():
        _, V = np.linalg.eig(A)
        U, R = np.linalg.qr(V)
        Uh = U.conj().T
        T = Uh @ A @ U
        lower = _lower(n)
        drop = T[lower]
        T[lower] = 0.0                                               # the Schur form of A + E
        if not math.sqrt(np.vdot(drop, drop).real) <= SCHUR_TOLERANCE * n * EPS * norm_a:
            U = R = None
    if U is None:
        import scipy.linalg          # only here: the defective case

        T, U = scipy.linalg.schur(A, output="complex")
        T = np.ascontiguousarray(T)
        Uh = U.conj().T
    if C is not None:
        C = np.asarray(C, dtype=float)
    left = U if C is None else C @ U
    right = Uh @ B
    modal = None
    if R is not None and right.shape[1] > 0:
        modal = _modal(A, B, C, T, R, left, right, norm_a)
    return Reduction(T, left, right, modal)


_LOWER: dict[int, tuple[np.ndarray, np.ndarray]] = {}
_EYE: dict[int, np.ndarray] = {}


def _lower(n: int) -> tuple[np.ndarray, np.ndarray]:
    """The indices of the strictly lower triangle of an n × n array (kept a size)."""
    idx = _LOWER.get(n)
    if idx is None:
        idx = _LOWER[n] = np.tril_indices(n, -1)
    return idx


def _modal(A: np.ndarray, B: np.ndarray, C: np.ndarray | None, T: np.ndarray, R: np.ndarray,
           left: np.ndarray, right: np.ndarray, norm_f: float) -> _Modal | None:
    """The modal form of T from its eigenvectors R (= Uᴴ V, upper triangular, unit columns),
    or None where its first-order error bound exceeds :data:`MODAL_CONDITION` times the
    substitution's (the module's docstring), or where R is nearly singular (a diagonal entry
    below √ε: κ₂(R) ≥ 1/√ε, eigenvectors all but parallel): ρ = (a + 2φ + θ)/√n with

    * a = ‖F‖_F ‖R⁻¹‖₂ / (n ε ‖A‖₂): the modal form is exact for T − F R⁻¹ with
      F = T R − R diag T, measured here (eig's backward error); ‖R⁻¹‖₂ from above by
      ‖R⁻¹‖_F and ‖A‖₂ from below by A's largest column, then by a Rayleigh quotient of AᵀA,
      both exact (SVDs) only where these bounds would refuse;
    * φ = max_j ‖ |R| |s_j| ‖₂ / ‖B_j‖₂, s = R⁻¹ Uᴴ B solved (a triangular solve, backward
      stable): what forming s and C U R carries in;
    * θ = max_ij Σ_k |(C U R)_ik| |s_kj| / (‖C_i‖₂ ‖B_j‖₂): the rounding of the sum over the
      modes (‖C_i‖₂ ≤ ‖C‖₂).
    """
    n, m = right.shape
    eye = _EYE.get(n)
    if eye is None:
        eye = _EYE[n] = np.eye(n)
    F = T @ R
    F -= R * T.diagonal()
    f = math.sqrt(np.vdot(F, F).real)                                # ‖F‖_F
    limit = MODAL_CONDITION * math.sqrt(n)
    r_min = float(np.abs(R.diagonal()).min())                        # ≥ σ_min(R)
    if not (r_min >= SQRT_EPS and f <= limit * n * EPS * norm_f * r_min):
        return None                 # a ≥ f/(r_min n ε ‖A‖_F), or κ₂(R) ≥ 1/r_min beyond 1/√ε
    X = np.linalg.solve(R, np.concatenate((right, eye), axis=1))       # [R⁻¹ Uᴴ B | R⁻¹]
    s, Ri = X[:, :m], X[:, m:]
    a = left @ R                                                     # C U R
    abs_s = np.abs(s)
    sums = np.abs(np.concatenate((R, a))) @ abs_s                    # |R| |s| and |C U R| |s|
    norm_b = np.sqrt((B * B).sum(axis=0))                            # ‖B_j‖₂
    if not norm_b.all():
        norm_b[norm_b == 0] = math.inf                               # B_j = 0: G_j = 0 exactly
    sums /= norm_b
    if C is not None:                                                # the rows' ‖C_i‖₂
        norm_c = np.sqrt((C * C).sum(axis=1))
        if not norm_c.all():
            norm_c[norm_c == 0] = math.inf                           # C_i = 0: G_i = 0 exactly
        sums[n:] /= norm_c[:, None]
    P = sums[:n]
    phi = math.sqrt(float((P * P).sum(axis=0).max()))
    rest = 2.0 * phi + float(sums[n:].max(initial=0.0))              # 2φ + θ
    if not rest <= limit:
        return None
    back = 0.0
    if f > 0:
        norm_ri = math.sqrt(np.vdot(Ri, Ri).real)                    # ≥ ‖R⁻¹‖₂
        norm_a = math.sqrt(float((A * A).sum(axis=0).max()))         # ≤ ‖A‖₂: a column's norm
        if not f * norm_ri <= (limit - rest) * n * EPS * norm_a:
            AtA = A.T @ A                                            # a Rayleigh quotient
            x = AtA[:, int(np.argmax(AtA.diagonal()))]
            norm_a = max(norm_a, math.sqrt(float(x @ (AtA @ x)) / float(x @ x)))
        if not f * norm_ri <= (limit - rest) * n * EPS * norm_a:
            norm_a = float(np.linalg.norm(A, 2))                     # exact, where it decides
            norm_ri = 1.0 / float(np.linalg.svd(R, compute_uv=False)[-1])
        back = f * norm_ri / (n * EPS * norm_a) if norm_a > 0 else math.inf
    factor = (back + rest) / math.sqrt(n)
    if not factor <= MODAL_CONDITION:
        return None
    residues = (a[:, None, :] * s.T[None, :, :]).reshape(-1, n)      # (p m, n)
    start = R * Ri.sum(axis=1)
    start *= 1.0 / n
    return _Modal(residues, start, R.conj().T, Ri.T, factor)


def _evaluate(red: Reduction, w: np.ndarray, condition: bool, scale: bool
              ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
    """The grid (N,): G (p, m, N), κ₁ (or None) and the largest ‖(jωI − T)⁻¹ Uᴴ B_j‖₂
    (= ‖(jωI − A)⁻¹ B_j‖₂) per ω (or None).  A block of frequencies at a time, the back
    substitution for every ω of the block and every input at once (or, without the scale,
    on the modal form where the reduction has it: :func:`_evaluate_modal`); the outputs are
    allocated once and each block written into them, its work arrays kept from call to call
    (:func:`_work`: a fresh array's pages cost more than the arithmetic on them here)."""
    T, left, right = red.T, red.left, red.right
    p, m, n = red.shape
    N = len(w)
    G = np.empty((p, m, N), complex)
    cond = np.empty(N) if condition else None
    xnorm = np.empty(N) if scale else None
    if n == 0 or N == 0:
        G[...] = 0.0
        if condition:
            cond[...] = 1.0
        if scale:
            xnorm[...] = 0.0
        return G, cond, xnorm
    if red.modal is not None and not scale:
        _evaluate_modal(red, w, G, cond)
        return G, cond, None
    r = m + 1 if condition else m
    block = _block(N, n * r)
    d = _diagonal(red)
    off = d[2]
    Y = np.empty((n, r, 1), complex)                         # the same at every ω
    Y[:, :m, 0] = right
    if condition:
        Y[:, m, 0] = 1.0 / n                                 # Hager's start e/n
    with np.errstate(all="ignore"):
        for a in range(0, N, block):
            wb = w[a:a + block]
            nb = len(wb)
            inv, W, X = _work((n, nb), (n, nb), (n, r, nb))
            mag, aden = _work_real((n, nb), (n, nb))
            finite = _inverse(d, wb, inv, aden, mag, condition)  # 1/(jω − T_kk), |jω − T_kk|
            _back(T, inv, Y, X)                              # (jωI − T) X = Y
            Gb = G[:, :, a:a + nb]
            np.matmul(left, X[:, :m].transpose(1, 0, 2), out=Gb.transpose(1, 0, 2))
            if scale:
                xb = np.linalg.norm(X[:, :m], axis=0) if m else np.zeros((1, nb))
                xb.max(axis=0, out=xnorm[a:a + nb])
            if condition:
                np.abs(X[:, m], out=mag)                     # y = M⁻¹ e/n
                est = mag.sum(axis=0)                        # ‖y‖₁
                _sign(X[:, m], mag, W)
                np.conjugate(W, out=W)                       # conj(sign(y))
                _forward(T, inv, W)                          # conj(M⁻ᴴ sign(y))
                _condition(W, aden, mag, est, off, cond[a:a + nb], Gb)
            elif not finite:
                _singular(inv, Gb)
    return G, cond, xnorm


def _evaluate_modal(red: Reduction, w: np.ndarray, G: np.ndarray,
                    cond: np.ndarray | None) -> None:
    """G (and κ₁) into ``G`` (and ``cond``) on the modal form T = R Λ R⁻¹: G(jω) is the
    residues times 1/(jω − T_kk), one product over every ω of a block; Hager's y = M⁻¹ e/n is
    R diag(R⁻¹ e/n) times the same, and z = M⁻ᴴ sign y = R⁻ᴴ diag(1/(jω − T_kk))ᴴ Rᴴ sign y,
    formed as its conjugate R⁻ᵀ (conj(Rᴴ sign y) / (jω − T_kk)) (the same modulus; three work
    arrays, each written in place) — the estimator of :func:`_evaluate`, on the same
    M = jωI − T."""
    T, md = red.T, red.modal
    n = T.shape[0]
    N = len(w)
    flat = G.reshape(-1, N)
    block = _block(N, n)                                     # arrays of n, not n (m + 1)
    d = _diagonal(red)
    off = d[2]
    with np.errstate(all="ignore"):
        for a in range(0, N, block):
            wb = w[a:a + block]
            nb = len(wb)
            inv, y, u = _work((n, nb), (n, nb), (n, nb))
            mag, aden = _work_real((n, nb), (n, nb))
            finite = _inverse(d, wb, inv, aden, mag, cond is not None)
            np.matmul(md.residues, inv, out=flat[:, a:a + nb])
            Gb = G[:, :, a:a + nb]
            if cond is None:
                if not finite:
                    _singular(inv, Gb)
                continue
            np.matmul(md.start, inv, out=y)                  # y = M⁻¹ e/n
            np.abs(y, out=mag)
            est = mag.sum(axis=0)                            # ‖y‖₁
            _sign(y, mag, y)                                 # sign(y), in place
            np.matmul(md.Rh, y, out=u)                       # Rᴴ sign(y)
            np.conjugate(u, out=u)
            u *= inv                                         # conj((jω − T_kk)⁻ᴴ Rᴴ sign(y))
            np.matmul(md.Rit, u, out=y)                      # z̄ = conj(M⁻ᴴ sign(y))
            _condition(y, aden, mag, est, off, cond[a:a + nb], Gb)


def _block(N: int, numbers: int) -> int:
    """Frequencies a block: about :data:`_BLOCK_NUMBERS` complex numbers of work array for
    ``numbers`` a frequency, at least :data:`_BLOCK_POINTS`, in equal blocks."""
    block = min(N, max(_BLOCK_POINTS, _BLOCK_NUMBERS // max(numbers, 1)))
    return -(-N // -(-N // block))                           # ⌈N / ⌈N / block⌉⌉


def _diagonal(red: Reduction) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """−Re T_kk, Im T_kk, Σ_{l<k} |T_lk| and (Re T_kk)² (each (n, 1)), once a reduction."""
    d = red.__dict__.get("_diagonal")
    if d is None:
        T = red.T
        t = T.diagonal()
        upper = np.abs(T)
        np.fill_diagonal(upper, 0.0)                                 # Σ_{l<k}: T is triangular
        minus_re = -t.real[:, None]
        with np.errstate(over="ignore", under="ignore"):      # beyond 1e154: the complex route
            square = minus_re * minus_re
        d = (minus_re, t.imag[:, None], upper.sum(axis=0)[:, None], square)
        object.__setattr__(red, "_diagonal", d)
    return d


#: :func:`_inverse` takes its real route while every |jω − T_kk|² lies in [2⁻¹⁰⁰⁰, 2¹⁰⁰⁰]: no
#: square over- or underflows there (an underflowed square is off by at most 2⁻¹⁰⁷⁴, below
#: ε 2⁻¹⁰⁰⁰), so |jω − T_kk|² is good to a few ε and so are the quotients by it.
_SQUARE_RANGE = (2.0 ** -1000, 2.0 ** 1000)


def _inverse(d: tuple, wb: np.ndarray, inv: np.ndarray, aden: np.ndarray,
             t: np.ndarray, magnitude: bool = True) -> bool:
    """1/(jω − T_kk) into ``inv`` and, with ``magnitude``, |jω − T_kk| into ``aden`` (n, nb)
    for the block's ω (``t`` a real work array of the same shape).  In real arithmetic:
    with jω − T_kk = −Re T_kk + j (ω − Im T_kk) and d = |jω − T_kk|²,
    1/(jω − T_kk) = (−Re T_kk + j (Im T_kk − ω)) / d — two real quotients, where a complex
    division and a complex modulus cost more.  Where some d leaves :data:`_SQUARE_RANGE`
    (a pole on the axis at a grid point, ω or T_kk beyond 10¹⁵⁰, or NaN) the block is done in
    complex arithmetic, as before.  Returns whether the real route was taken (every entry of
    ``inv`` is then finite)."""
    minus_re, im, re2 = d[0], d[1], d[3]
    np.subtract(im, wb, out=t)                               # Im T_kk − ω
    np.multiply(t, t, out=aden)
    np.add(aden, re2, out=aden)                              # d = |jω − T_kk|²
    lo, hi = _SQUARE_RANGE
    if lo <= aden.min() and aden.max() <= hi:
        np.divide(minus_re, aden, out=inv.real)
        np.divide(t, aden, out=inv.imag)
        if magnitude:
            np.sqrt(aden, out=aden)
        return True
    inv.real = minus_re                                      # jω − T_kk
    np.subtract(wb, im, out=inv.imag)
    np.abs(inv, out=aden)
    np.divide(1.0, inv, out=inv)
    return False


def _sign(y: np.ndarray, mag: np.ndarray, out: np.ndarray) -> None:
    """sign(y) = y/|y| into ``out``, 1 where y = 0 (``mag`` holds |y| and is overwritten by
    1/|y|: a product by the real reciprocal, not numpy's complex ÷ real, a complex division)."""
    zero = not mag.all()
    np.divide(1.0, mag, out=mag)
    np.multiply(y, mag, out=out)
    if zero:
        out[~np.isfinite(mag)] = 1.0


def _condition(W: np.ndarray, aden: np.ndarray, mag: np.ndarray, est: np.ndarray,
               off: np.ndarray, out: np.ndarray, Gb: np.ndarray) -> None:
    """κ₁ = ‖jωI − T‖₁ max(‖y‖₁, ‖z‖_∞) into ``out`` (W holds z or z̄, ``est`` ‖y‖₁, ``aden``
    |jω − T_kk|); ∞ and G NaN where it is numerically singular (κ ε ≥ 1, or NaN: a pole on
    the axis)."""
    np.abs(W, out=mag)
    np.maximum(est, mag.max(axis=0), out=est)                # ‖M⁻¹‖₁ ≥ max(‖y‖₁, ‖z‖_∞)
    np.add(aden, off, out=mag)
    np.multiply(mag.max(axis=0), est, out=out)               # ‖jωI − T‖₁ ‖M⁻¹‖₁
    if not out.max() * EPS < 1.0:                            # some κ ε ≥ 1, or NaN
        singular = ~(out * EPS < 1.0)
        out[singular] = np.inf
        Gb[:, :, singular] = np.nan


def _singular(inv: np.ndarray, Gb: np.ndarray) -> None:
    """G NaN where some jω − T_kk is zero (no condition asked for)."""
    singular = ~np.isfinite(inv).all(axis=0)
    if singular.any():
        Gb[:, :, singular] = np.nan


_WORK = threading.local()
#: Work-array sets kept a thread (a complex and a real set an evaluator; a loop's open and
#: closed evaluations share them; a few MB each).
_WORK_SETS = 4


def _work(*shapes: tuple[int, ...]) -> tuple[np.ndarray, ...]:
    """Complex work arrays of these shapes, the same ones from call to call (a thread's own,
    the last :data:`_WORK_SETS` sets of shapes): no call maps fresh pages for its work."""
    return _cached(shapes, complex)


def _work_real(*shapes: tuple[int, ...]) -> tuple[np.ndarray, ...]:
    """Real work arrays of these shapes, kept as :func:`_work` keeps its own."""
    return _cached(shapes, float)


def _cached(shapes: tuple, dtype: type) -> tuple[np.ndarray, ...]:
    cache = getattr(_WORK, "sets", None)
    if cache is None:
        cache = _WORK.sets = {}
    key = (shapes, dtype)
    arrays = cache.pop(key, None)
    if arrays is None:
        arrays = tuple(np.empty(s, dtype) for s in shapes)
        while len(cache) >= _WORK_SETS:
            cache.pop(next(iter(cache)))
    cache[key] = arrays                                      # the most recent last
    return arrays


#: Rows of T a step of the substitutions for n above it: the rows below a step enter it by one
#: matrix product (BLAS 3) over every frequency and column, the rows within it one at a time.
_ROWS = 32


def _back(T: np.ndarray, inv: np.ndarray, Y: np.ndarray, X: np.ndarray) -> None:
    """X (n, r, N) with (jωI − T) X = Y at every ω, in place: ``inv`` (n, N) holds
    1/(jω − T_kk), Y (n, r, N or 1) the right-hand sides.  Row k is
    X_k = (Y_k + T_k,k+1: X_k+1:) / (jω − T_kk)."""
    n = X.shape[0]
    flat = X.reshape(n, -1)
    for hi in range(n, 0, -_ROWS):
        lo = max(0, hi - _ROWS)
        if hi < n:                                       # the rows below this step, at once
            np.matmul(T[lo:hi, hi:], flat[hi:], out=flat[lo:hi])
            X[hi - 1] += Y[hi - 1]
        else:
            X[hi - 1] = Y[hi - 1]
        X[hi - 1] *= inv[hi - 1]
        for k in range(hi - 2, lo - 1, -1):
            if hi < n:
                flat[k] += T[k, k + 1:hi] @ flat[k + 1:hi]
            else:
                np.matmul(T[k, k + 1:hi], flat[k + 1:hi], out=flat[k])
            X[k] += Y[k]
            X[k] *= inv[k]


def _forward(T: np.ndarray, inv: np.ndarray, W: np.ndarray) -> None:
    """W (n, N) ← conj((jωI − T)⁻ᴴ conj(W)), in place: the conjugate of the adjoint solve,
    i.e. (jωI − T)ᵀ W' = W with the lower triangle forward (no conjugated copies)."""
    n = W.shape[0]
    for lo in range(0, n, _ROWS):
        hi = min(n, lo + _ROWS)
        if lo:
            W[lo:hi] += T[:lo, lo:hi].T @ W[:lo]
        W[lo] *= inv[lo]
        for k in range(lo + 1, hi):
            W[k] += T[lo:k, k] @ W[lo:k]
            W[k] *= inv[k]


def frequency_response(A: np.ndarray, B: np.ndarray, C: np.ndarray | None,
                       omega: np.ndarray, condition: bool = True
                       ) -> tuple[np.ndarray, np.ndarray | None]:
    """G(jω) = C (jωI − A)⁻¹ B at every ω (eq. 3.17), on one Schur reduction of A.

    Parameters
    ----------
    A, B, C : (n, n), (n, m), (p, n) arrays (C None: the identity, every state an output).
        For a loop transfer function pass C = −K: L(jω) = −K (jωI − A)⁻¹ B.
    omega : (N,) frequencies, rad/s (any order, any shape)
    condition : also return the estimated κ₁ of jωI − A per point (the module's docstring)

    Returns
    -------
    G : (p, m, *omega.shape) complex, each entry good to about n·κ·ε relative to
        ‖C‖₂ ‖(jωI − A)⁻¹ B_j‖₂ at that ω (with C = I: to G's own largest entry, as a
        backward-stable solve); ``nan`` where jωI − A is singular (κ·ε ≥ 1: a pole on the
        imaginary axis).  :meth:`Reduction.evaluate` returns that scale.
    cond : (*omega.shape) float or None; ``inf`` where singular.
    """
    return reduce(A, B, C)(omega, condition)


def responses(loops: Iterable[tuple[np.ndarray, np.ndarray, np.ndarray | None]],
              omega: np.ndarray, condition: bool = True
              ) -> list[tuple[np.ndarray, np.ndarray | None]]:
    """:func:`frequency_response` of several loops (A, B, C) on one grid, each reduced once."""
    return [reduce(A, B, C)(omega, condition) for A, B, C in loops]


# -- polynomials -----------------------------------------------------------------------------

def transfer_numerators(A: np.ndarray, B: np.ndarray, C: np.ndarray,
                        poly: np.ndarray) -> np.ndarray:
    """N_ij(s) = C_i adj(sI − A) B_j (eq. 3.17–3.19), (p, m, n) coefficients, highest first.

    Faddeev–LeVerrier with Δ's own coefficients a_k (``poly``, from the eigenvalues):
    adj(sI − A) = Σ_k N_k s^{n−1−k}, N_0 = I, N_k = A N_{k−1} + a_k I; only C N_k B is formed.
    Each coefficient is a sum of the products that make it, so a structural zero (the s³ term
    of T₁₂) comes out zero or at round-off of its own terms, not of Δ's.
    """
    n = A.shape[0]
    C = np.asarray(C, dtype=float)
    NB = np.asarray(B, dtype=float).copy()          # N_k B, k = 0
    out = np.empty((C.shape[0], B.shape[1], n))
    for k in range(n):
        out[:, :, k] = C @ NB
        NB = A @ NB + poly[k + 1] * B
    return out


#: How many rounding-level perturbations of A :func:`rounding_levels` tries, and the margin it
#: keeps above the largest change they make.
LEVEL_SAMPLES = 4
LEVEL_MARGIN = 10.0
#: Which of :func:`thesis1.simulate.probe`'s fixed directions the perturbations are.
LEVEL_SEED = 1000


def rounding_levels(A: np.ndarray, eigenvalues: np.ndarray) -> np.ndarray:
    """How far a rounding-level change of A moves each coefficient of Δ(s) = Π (s − λ_i)
    computed from the eigenvalues (highest power first, n + 1 numbers, the leading 1 exact):
    :data:`LEVEL_MARGIN` times the largest change that :data:`LEVEL_SAMPLES` perturbations of
    every entry of A by a relative ε (uniform in [−ε, ε]: :func:`thesis1.simulate.probe`'s fixed
    directions, so one file gives one answer and no generator module is loaded)
    make in np.poly(eig(A)), plus the rounding of the product itself, n ε e_k(|λ|).

    Measured rather than derived from the eigenvalue condition numbers: a defective
    eigenvalue moves by ε^(1/k), yet the coefficients — smooth functions of A's entries — move
    by O(ε); a first-order bound with κ(λ) = 1/ε would have called a critically damped pair's
    coefficients round-off."""
    lam = np.asarray(eigenvalues, dtype=complex)
    n = len(lam)
    if n == 0:
        return np.zeros(1)
    A = np.asarray(A, dtype=float)
    base = np.poly(lam)
    directions = np.stack([probe(n, LEVEL_SEED + k) for k in range(LEVEL_SAMPLES)])
    with np.errstate(all="ignore"):
        E = A * (EPS * directions)
        samples = np.linalg.eigvals(A + E)                        # the samples, in one call
        moved = np.max([np.abs(_poly(r) - base) for r in samples], axis=0)
    out = LEVEL_MARGIN * moved + n * EPS * np.abs(_poly(np.abs(lam)))
    out[0] = 0.0
    return out


def _poly(roots: np.ndarray) -> np.ndarray:
    """``numpy.poly`` of a vector of roots: the same convolutions, the same rule for a real
    result (the roots closed under conjugation), without its checks of the argument."""
    dt = roots.dtype
    a = np.ones((1,), dtype=dt)
    for r in roots:
        a = np.convolve(a, np.array([1, -r], dtype=dt), mode="full")
    if np.iscomplexobj(a) and np.all(np.sort(roots) == np.sort(roots.conjugate())):
        a = a.real.copy()
    return a


def characteristic_polynomial(A: np.ndarray, eigenvalues: np.ndarray
                              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Δ(s) = |sI − A| (eq. 3.18) from the eigenvalues, highest power first, with its rounding
    levels (:func:`rounding_levels`); a coefficient no larger than its level is set to 0 (a
    mode at zero makes the constant term round-off: −3.2e-18 s for the two-disk example).
    Returns (coefficients, levels, mask of the zeroed ones)."""
    poly = np.real_if_close(np.poly(eigenvalues), tol=1e6).real
    level = rounding_levels(A, eigenvalues)
    zeroed = (np.abs(poly) <= level) & (poly != 0)
    zeroed[0] = False
    return np.where(zeroed, 0.0, poly), level, zeroed


def rational_jw(numerators: np.ndarray, denominator: np.ndarray, omega: np.ndarray
                ) -> np.ndarray:
    """N(jω)/Δ(jω) for numerators (..., n) and Δ (n + 1), highest power first, at real ω (N,):
    (..., N).  Both polynomials as one matrix product on the powers of t = jω where |ω| ≤ 1
    and of t = 1/(jω) (both divided by (jω)ⁿ) where |ω| > 1, so that no power exceeds 1 in
    magnitude (no overflow at ω = 1e6 and n = 60)."""
    num = np.asarray(numerators, dtype=float)
    den = np.asarray(denominator, dtype=float)
    w = np.asarray(omega, dtype=float)
    n = den.shape[-1] - 1
    big = np.abs(w) > 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(big, 1.0 / (1j * np.where(big, w, 1.0)), 1j * w)
    P = np.cumprod(np.vstack([np.ones((1, len(w)), complex),
                              np.broadcast_to(t, (n, len(w)))]), axis=0)   # (n + 1, N): t^q
    flat = num.reshape(-1, num.shape[-1])
    out = np.empty((flat.shape[0], len(w)), complex)
    small = ~big
    with np.errstate(divide="ignore", invalid="ignore"):
        # |ω| ≤ 1: Σ c t^power (the reversed coefficients on t⁰ … tⁿ⁻¹) over Σ a t^power
        out[:, small] = (flat[:, ::-1] @ P[:n, small]) / (den[::-1] @ P[:, small])
        # |ω| > 1: N/(jω)ⁿ = Σ_k c_k u^(k+1), Δ/(jω)ⁿ = Σ_k a_k u^k, u = 1/(jω)
        out[:, big] = (flat @ P[1:n + 1, big]) / (den @ P[:, big])
    return out.reshape(num.shape[:-1] + (len(w),))


# -- the grid --------------------------------------------------------------------------------

def zero_modes(eigenvalues: np.ndarray, A: np.ndarray) -> np.ndarray:
    """Which eigenvalues are at zero within rounding: |λ| ≤ √ε ‖A‖₁ (a double or defective
    zero eigenvalue is computed as a pair ≈ ±√(ε‖A‖), 3.6e-9 for the two-disk example)."""
    lam = np.asarray(eigenvalues)
    scale = float(np.abs(np.asarray(A, dtype=float)).sum(axis=0).max()) if np.size(A) else 0.0
    return np.abs(lam) <= math.sqrt(EPS) * scale


def default_grid(eigenvalues: np.ndarray) -> tuple[float, float, int]:
    """A decade below the slowest mode to a decade above the fastest (|λ| of the modes given;
    zero and beyond 1e±290 left out), :data:`POINTS_PER_DECADE` a decade, at least
    :data:`MIN_POINTS`, at most :data:`MAX_DEFAULT_POINTS`."""
    r = np.abs(np.asarray(eigenvalues))
    r = r[np.isfinite(r) & (r > 1e-290) & (r < 1e290)]
    lo, hi = (float(r.min()) / 10.0, float(r.max()) * 10.0) if len(r) else (0.01, 100.0)
    if hi <= lo * 10:
        lo, hi = lo / 3.0, hi * 3.0
    decades = math.log10(hi) - math.log10(lo)
    points = min(MAX_DEFAULT_POINTS,
                 max(MIN_POINTS, int(math.ceil(POINTS_PER_DECADE * decades)) + 1))
    return lo, hi, points


def dense_grid(grid: np.ndarray, eigenvalues: np.ndarray) -> np.ndarray:
    """The grid with points packed around each lightly damped mode (ω_d ± 6|σ|, within the
    grid's range): no resonance narrower than the grid's spacing is stepped over."""
    lo, hi = float(grid[0]), float(grid[-1])
    extra = []
    for lam in np.asarray(eigenvalues):
        if lam.imag > 0 and np.isfinite(lam):
            width = max(abs(lam.real), 1e-9 * lam.imag)
            pts = lam.imag + width * np.linspace(-6.0, 6.0, 97)
            extra.append(pts[(pts > lo) & (pts < hi)])
    return sorted_unique(np.concatenate([grid, *extra])) if extra else grid


def sorted_unique(x: np.ndarray) -> np.ndarray:
    """The distinct values of ``x`` (no NaN), increasing: ``numpy.unique`` without its import of
    numpy.ma (tens of milliseconds at a process's start)."""
    x = np.sort(x)
    keep = np.empty(len(x), bool)
    keep[:1] = True
    np.not_equal(x[1:], x[:-1], out=keep[1:])
    return x[keep]


def on_grid(red: Reduction, grid: np.ndarray, known: np.ndarray, G: np.ndarray,
            cond: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """G and κ₁ on ``grid`` (increasing), taking the values at the frequencies of ``known``
    (increasing, evaluated already as ``G``, ``cond``) and evaluating only the others."""
    k = np.clip(np.searchsorted(known, grid), 0, max(len(known) - 1, 0))
    have = (known[k] == grid) if len(known) else np.zeros(len(grid), bool)
    out = np.empty(G.shape[:2] + (len(grid),), complex)
    c = np.empty(len(grid))
    out[:, :, have], c[have] = G[:, :, k[have]], cond[k[have]]
    if (~have).any():
        out[:, :, ~have], c[~have] = red(grid[~have], condition=True)
    return out, c


# -- maxima ----------------------------------------------------------------------------------

#: Frequencies a round of the resonance zoom evaluates across each bracket (:func:`_zoom_max`):
#: the bracket shrinks 8× a round, about ten rounds from a grid's spacing to 1e-10 (wider
#: rounds, fewer of them, cost as much on 4 states: the work a round grows with its points).
ZOOM_POINTS = 17


def _zoom_max(f: Callable[[np.ndarray], np.ndarray], a: np.ndarray, b: np.ndarray,
              points: int = 65, rtol: float = 1e-10) -> tuple[np.ndarray, np.ndarray]:
    """The maxima of ``f`` in the brackets [a_k, b_k], all at once: each round evaluates
    ``points`` frequencies across every bracket and keeps the two intervals around the best
    (the bracket shrinks (points − 1)/2 times a round: with 17 points 8×, about 10 rounds from a
    grid's spacing to ``rtol``).
    ``f`` maps a (K, P) array of ω to the (K, P) values, row k for bracket k.  Returns
    (ω*, f(ω*))."""
    a, b = np.array(a, dtype=float), np.array(b, dtype=float)
    t = np.linspace(0.0, 1.0, points)
    rows = np.arange(len(a))
    for _ in range(40):
        W = a[:, None] + (b - a)[:, None] * t
        k = np.nanargmax(f(W), axis=1)
        lo = np.clip(k - 1, 0, points - 1)
        hi = np.clip(k + 1, 0, points - 1)
        a, b = W[rows, lo], W[rows, hi]
        if np.all(b - a <= rtol * b):
            break
    x = 0.5 * (a + b)
    return x, f(x[:, None])[:, 0]


def _local_maxima(v: np.ndarray, floor: np.ndarray | None = None
                  ) -> list[tuple[int, int, int]]:
    """(k, left valley, right valley) of the interior local maxima of ``v`` that stand
    :data:`PROMINENCE` above the higher of the valleys on either side (each valley the lowest
    point up to a higher one or the end) and, with ``floor`` (the values' accuracy a point),
    more than the accuracy of the three points above that valley."""
    out = []
    N = len(v)
    for k in np.flatnonzero((v[1:-1] > v[:-2]) & (v[1:-1] >= v[2:])) + 1:
        left = v[:k][::-1]
        stop = np.flatnonzero(left > v[k])
        left_k = k - 1 - int(np.argmin(left[: stop[0] if len(stop) else N]))
        right = v[k + 1:]
        stop = np.flatnonzero(right > v[k])
        right_k = k + 1 + int(np.argmin(right[: stop[0] if len(stop) else N]))
        valley = max(v[left_k], v[right_k])
        if v[k] < PROMINENCE * valley:
            continue
        if floor is not None:
            j = left_k if v[left_k] >= v[right_k] else right_k
            if v[k] - valley <= 2.0 * (floor[k] + floor[j]):
                continue                      # a bump of rounding, not of the response
        out.append((int(k), left_k, right_k))
    return out


def resonances(red: Reduction, A: np.ndarray, B: np.ndarray, C: np.ndarray | None,
               dense: np.ndarray,
               evaluated: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
               ) -> tuple[list[tuple[int, int, float, float]], int]:
    """(i, j, ω, |G_ij(jω)|) of every resonance of C (sI − A)⁻¹ B within the grid's range,
    and how many candidate maxima were dropped as unconfirmed.

    The search: |G| on ``dense`` (the grid packed around the lightly damped modes,
    :func:`dense_grid`), by the Schur evaluator ``red`` with its per-point accuracy
    (:meth:`Reduction.evaluate`; ``evaluated`` is its result on ``dense`` when the caller has
    it); the local maxima standing :data:`PROMINENCE` and more than that accuracy above their
    valleys are refined by the same evaluator, one channel a bracket (:meth:`Reduction.channels`,
    :func:`_zoom_max`), then **confirmed by direct LU solves** (``numpy.linalg.solve`` of
    jωI − A at the peak and at both valleys): a resonance is listed only when the solved peak
    still stands :data:`PROMINENCE` above the solved valleys."""
    G, cond, scale = red.evaluate(dense, condition=True) if evaluated is None else evaluated
    mag = np.abs(G)
    p, m = mag.shape[:2]
    with np.errstate(invalid="ignore"):
        floor = red.shape[2] * np.where(np.isfinite(cond), cond, np.inf) * EPS * scale
    with warnings.catch_warnings():      # an output that is NaN everywhere: skipped below
        warnings.simplefilter("ignore", RuntimeWarning)
        row_max = np.nanmax(mag, axis=(1, 2)) if mag.size else np.zeros(0)
    found = []
    for i in range(p):
        for j in range(m):
            v = mag[i, j]
            if not np.all(np.isfinite(v)) or v.max() <= ZERO_CHANNEL * row_max[i]:
                continue
            for k, lk, rk in _local_maxima(v, floor):
                found.append((i, j, k, lk, rk))
    if not found:
        return [], 0
    idx = np.array([(i, j) for i, j, *_ in found])
    a = np.array([dense[k - 1] for _, _, k, _, _ in found])
    b = np.array([dense[k + 1] for _, _, k, _, _ in found])

    def mags(W: np.ndarray) -> np.ndarray:                  # row q: channel idx[q] along W[q]
        return np.abs(red.channels(idx[:, 0], idx[:, 1], W))

    w_star, _ = _zoom_max(mags, a, b, points=ZOOM_POINTS)
    valleys = np.array([[dense[lk], dense[rk]] for _, _, _, lk, rk in found])
    solved = _solved(A, B, C, np.concatenate([w_star, valleys.ravel()]))
    K = len(found)
    rows = np.arange(K)
    peak = np.abs(solved[idx[:, 0], idx[:, 1], rows])
    vals = np.abs(solved[idx[:, 0, None], idx[:, 1, None],
                         K + 2 * rows[:, None] + np.arange(2)])
    ok = peak >= PROMINENCE * vals.max(axis=1)
    out = [(int(i), int(j), float(w), float(mv))
           for (i, j), w, mv, keep in zip(idx, w_star, peak, ok) if keep]
    return out, int(K - ok.sum())


def _solved(A: np.ndarray, B: np.ndarray, C: np.ndarray | None, w: np.ndarray) -> np.ndarray:
    """C (jωI − A)⁻¹ B by one LU solve a point (numpy.linalg.solve): the check, (p, m, N)."""
    n = A.shape[0]
    M = -np.broadcast_to(np.asarray(A, dtype=float), (len(w), n, n)).astype(complex)
    M[:, np.arange(n), np.arange(n)] += 1j * np.asarray(w)[:, None]
    Bc = np.broadcast_to(np.asarray(B, dtype=complex), (len(w), n, B.shape[1]))
    try:
        X = np.linalg.solve(M, Bc)
    except np.linalg.LinAlgError:
        X = np.full((len(w), n, B.shape[1]), np.nan + 0j)
        for k in range(len(w)):
            try:
                X[k] = np.linalg.solve(M[k], Bc[k])
            except np.linalg.LinAlgError:
                pass
    Y = X if C is None else np.asarray(C, dtype=float) @ X
    return np.moveaxis(Y, 0, -1)


# -- the unbalance ---------------------------------------------------------------------------

def orbit_peak(U: np.ndarray) -> np.ndarray:
    """The largest |Re(U e^{jθ})| over θ for complex vectors U (..., k): the semi-major axis of
    the ellipse they trace, √((|a|² + |b|²)/2 + |UᵀU|/2) with U = a + jb."""
    U = np.asarray(U)
    s = np.sum(np.abs(U) ** 2, axis=-1)
    q = np.abs(np.sum(U * U, axis=-1))
    return np.sqrt(np.maximum(0.5 * (s + q), 0.0))


_F = np.array([1.0, -1.0j])            # f = m e Ω² (cos Ωt, sin Ωt) = Re(m e Ω² (1, −j) e^{jΩt})


def _phasors(red: Reduction, me: float, w: np.ndarray) -> np.ndarray:
    """X (n, *shape) of the steady orbit x = Re(X e^{jΩt}) under f = m e Ω² (1, −j)."""
    G, _ = red(w)                                                  # (n, 2, *shape)
    return np.tensordot(_F, np.moveaxis(G, 1, 0), axes=(0, 0)) * (me * np.asarray(w) ** 2)


def unbalance_response(A: np.ndarray, B: np.ndarray, K: np.ndarray, me: float,
                       speed: np.ndarray, xy: tuple[int, int] = (0, 2)
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The steady state under f = m e Ω² (cos Ωt, sin Ωt) on the two inputs (§3.2.1).

    x(t) = Re(X e^{jΩt}) with X = (jΩI − A_·)⁻¹ B F, F = m e Ω² (1, −j).

    Returns
    -------
    amp_open, amp_closed : (2, N) the amplitudes |X_x|, |X_y| (m), open loop A and closed
        loop A + B K
    force : (N,) the largest |K x(t)| along the closed-loop orbit (N)
    X_closed : (n, N) complex, the closed-loop orbit's phasors
    """
    speed = np.asarray(speed, dtype=float)
    X_open = _phasors(reduce(A, B), me, speed)
    X_closed = _phasors(reduce(A + B @ K, B), me, speed)
    amp_open = np.abs(X_open[list(xy)])
    amp_closed = np.abs(X_closed[list(xy)])
    force = orbit_peak((K @ X_closed).T)
    return amp_open, amp_closed, force, X_closed


def _refined_max(f: Callable[[np.ndarray], np.ndarray], grid: np.ndarray,
                 eigenvalues: np.ndarray) -> tuple[float, float]:
    """The largest value of f (an array function of ω) over the grid's range: the best of the
    grid and the points packed around the modes, refined (:func:`_zoom_max`) between its
    neighbours."""
    dense = dense_grid(grid, eigenvalues)
    v = f(dense)
    k = int(np.nanargmax(v))
    if 0 < k < len(dense) - 1:
        w, fw = _zoom_max(lambda W: f(W.ravel()).reshape(W.shape),
                          np.array([dense[k - 1]]), np.array([dense[k + 1]]))
        if fw[0] >= v[k]:
            return float(w[0]), float(fw[0])
    return float(dense[k]), float(v[k])


@dataclass(frozen=True)
class UnbalancePeaks:
    """The unbalance orbit's peaks over the speeds' range (refined between the speeds)."""

    open: tuple[float, float]                 # x, y amplitude (m)
    open_speed: tuple[float, float]           # rad/s
    closed: tuple[float, float]
    closed_speed: tuple[float, float]
    force: float                              # the largest |K x| (N)
    force_speed: float
    closed_at_open_peak: tuple[float, float]  # the closed loop's x, y at open_speed


def unbalance_peaks(A: np.ndarray, B: np.ndarray, K: np.ndarray, me: float,
                    speeds: np.ndarray, eig_open: np.ndarray, eig_closed: np.ndarray,
                    xy: tuple[int, int] = (0, 2)) -> UnbalancePeaks:
    """Where the x and y amplitudes of the open and closed orbits and the control force peak
    over the speeds' range: searched and refined on each loop's one reduction, the values
    reported from :func:`unbalance_response` at the speeds found."""
    A = np.asarray(A, dtype=float)
    red = {"open": reduce(A, B), "closed": reduce(A + B @ K, B)}

    def amp(which: str, d: int) -> Callable[[np.ndarray], np.ndarray]:
        return lambda w: np.abs(_phasors(red[which], me, w)[xy[d]])

    def force_at(w: np.ndarray) -> np.ndarray:
        X = _phasors(red["closed"], me, w)                          # (n, *shape)
        return orbit_peak(np.moveaxis(np.tensordot(K, X, axes=(1, 0)), 0, -1))

    po = [_refined_max(amp("open", d), speeds, eig_open)[0] for d in (0, 1)]
    pc = [_refined_max(amp("closed", d), speeds, eig_closed)[0] for d in (0, 1)]
    fw = _refined_max(force_at, speeds, np.concatenate([eig_open, eig_closed]))[0]
    at = np.array(po + pc + [fw])
    o, c, f, _ = unbalance_response(A, B, K, me, at, xy)
    return UnbalancePeaks(open=(float(o[0, 0]), float(o[1, 1])), open_speed=(po[0], po[1]),
                          closed=(float(c[0, 2]), float(c[1, 3])), closed_speed=(pc[0], pc[1]),
                          force=float(f[4]), force_speed=fw,
                          closed_at_open_peak=(float(c[0, 0]), float(c[1, 1])))


def numerator_levels(A: np.ndarray, B: np.ndarray, C: np.ndarray, poly: np.ndarray,
                     poly_levels: np.ndarray) -> np.ndarray:
    """The rounding level of each coefficient of :func:`transfer_numerators` (p, m, n): the
    same recursion in magnitudes, n ε |C| P_k with P_k = |A| P_{k−1} + |a_k| |B| (the sum of
    the magnitudes of the products that make the coefficient), plus what Δ's own levels
    (``poly_levels``) carry in: |C| Q_k, Q_k = |A| Q_{k−1} + level(a_k) |B|."""
    n = A.shape[0]
    aA, aB, aC = np.abs(A), np.abs(B), np.abs(np.asarray(C, dtype=float))
    P, Q = aB.copy(), np.zeros_like(aB)
    out = np.empty((aC.shape[0], aB.shape[1], n))
    for k in range(n):
        out[:, :, k] = n * EPS * (aC @ P) + aC @ Q
        P = aA @ P + abs(poly[k + 1]) * aB
        Q = aA @ Q + poly_levels[k + 1] * aB
    return out
