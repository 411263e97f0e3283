"""MARGINS: how much the placed loop can take — gain, phase, delay and disk margins at the plant
input, and the sensitivity peak ‖S‖∞.

Not a THESIS1 subroutine: pole placement says where the poles go, not how robust the loop is.
The loop is broken at the plant input.  With u = K x + v (eq. 2.69) the return ratio is

    L(s) = −K (sI − A)⁻¹ B                         (state feedback)
    L(s) = −K (sI − A − B K + L_o C)⁻¹ L_o C (sI − A)⁻¹ B   (the estimator of §2.1 in the loop)

(m × m), so that the closed loop is (I + L)⁻¹ — A + B K, or OBS's 2n loop.  Each is handled as
one realization (A_L, B_L, C_L) with L(s) = C_L (sI − A_L)⁻¹ B_L; closing loop j is
A_L − b_j c_j.

Per input i, the other loops closed (A_i = A_L − Σ_{j≠i} b_j c_j, L_i = c_i (sI − A_i)⁻¹ b_i):

* gain margins: the factors k below and above 1 at which A_i − k b_i c_i first has an
  eigenvalue on the imaginary axis, i.e. 1 + k L_i(jω) = 0: where L_i(jω) is real and negative
  (the phase crossovers, ω = 0 included), k = −1/L_i(jω).  The crossovers are the imaginary
  zeros of L_i(s) − L_i(−s) (the eigenvalues of its zero dynamics) and the sign changes of
  Im L_i on the grid (packed around every lightly damped mode), each refined (regula falsi,
  Illinois) to the precision of L's evaluation — until Im L is within 4 ε |L| of 0 (log |L|
  within 4 ε at a gain crossover), the bracket 4 ε wide or the secant on an end: exact, not
  grid-limited;
* phase margin: at the gain crossovers |L_i(jω)| = 1 (the imaginary eigenvalues of the
  Hamiltonian [[−A_i, b c], [−b c, A_i]] and the grid's sign changes, refined), the phase
  margin mod(∠L_i, 360°) − 180° with the smallest magnitude (python-control's convention), its
  crossover, and the delay margin: the smallest delay τ = (PM mod 360°)/ω_c over the crossovers
  (a delay only lags);
* the symmetric disk margin α = 2 / max_ω |S_i − T_i| (S_i − T_i = (1 − L_i)/(1 + L_i)).

For all inputs: the multi-loop disk margin 2 / max_ω σ̄(S − T), S = (I + L)⁻¹, T = L S, and the
sensitivity peak ‖S‖∞ = max_ω σ̄(S) in dB with its frequency, and its zone of ISO 14839-3
(magnetic-bearing rotor systems: A below 9.5 dB, B below 12, C below 14, D above), named as a
reference.  L is strictly proper, so S = I at ω = ∞: ‖S‖∞ ≥ 1 (0 dB) and α ≤ 2, the supremum
at ω = ∞ (``inf``) when no finite frequency is higher.  The maxima over ω are the grid's,
refined between the neighbours of the three highest local maxima by a zoom to 1e-10 in
log ω (the value is exact there: the curve is flat).  Its frequency is that of the largest
value found: where the peak is flat to rounding, about √ε relative (two evaluations whose
roundings differ can put it ~1e-7 apart).  numpy only: a batch run imports no scipy.

Each loop's matrix (A_i, and A_L for σ̄) is reduced once to its Schur form
(:func:`thesis1.frequency.reduce`), and every evaluation is on that reduction, O(n² m) a
frequency: the grid with FREQ's condition estimate (``nan`` where jωI − A is numerically
singular, κ₁ ε ≥ 1), and the refinements by back substitution over all of a step's
frequencies.  A loop set is refined as a whole, the per-call cost of numpy being the time at a
few states: every input's loop L_i in one substitution (their triangles stacked, a row of
frequencies each), every bracket of every input's crossovers (phase and gain) one
regula-falsi step at once, and every maximum — each input's |S_i − T_i|, σ̄(S), σ̄(S − T) —
one zoom, a round of it one evaluation of the L_i and one of S.  A crossover is found to the
precision its evaluation allows: where L crosses at a shallow slope (Model I–IV, input 1,
whose |L| stays near 1 over a band) one rounding of L moves it by ε |L| / |dL/d ln ω|, up to
~1e-11 relative there.

A tiny margin is said as a finding (Model III, pole set 1: a gain change of 0.0014 % on input 1
makes the loop unstable).  An unstable closed loop has no margins: a finding says so and the
figures are None.

Nothing here formats: :mod:`thesis1.present.margins` does.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..findings import Finding, Severity
from ..frequency import Reduction, reduce, sorted_unique
from .base import Context
from .gain import Gain

__all__ = ["ISO14839_ZONES", "POINTS_PER_DECADE", "TINY_GAIN_CHANGE", "LoopMargins", "LoopSet",
           "Margins", "iso14839_zone", "loop_margins", "loop_response", "loop_set", "margins",
           "observer_loop", "state_feedback_loop"]

#: Below this relative gain change (10 %) to instability a loop's gain margin is called tiny.
TINY_GAIN_CHANGE = 0.10
#: ISO 14839-3's zones of the sensitivity peak (dB): (zone, upper limit), D above the last.
ISO14839_ZONES: tuple[tuple[str, float], ...] = (("A", 9.5), ("B", 12.0), ("C", 14.0))
#: The grid: this many points a decade, from 1e-3 × the slowest to 1e3 × the fastest mode.
POINTS_PER_DECADE = 200
#: ... at most this many (the modes' packed points come on top).
MAX_POINTS = 4000
#: A crossover candidate is searched for a sign change within ± this fraction of it.
_BRACKET = 1e-3
#: Im L (log |L|) within this many |L| (units) of 0 is 0 when a crossover is refined: four
#: roundings of the evaluation, where its sign no longer says which side the root is on.
_ZERO = 4 * float(np.finfo(float).eps)


def loop_response(A: np.ndarray, B: np.ndarray, C: np.ndarray,
                  omega: np.ndarray) -> np.ndarray:
    """C (jωI − A)⁻¹ B at every ω: (N, p, m) complex, on one Schur reduction of A
    (:func:`thesis1.frequency.reduce`: O(n²) a point; ``nan`` where jωI − A is numerically
    singular, κ₁ ε ≥ 1)."""
    return _response(reduce(A, B, C), np.atleast_1d(np.asarray(omega, dtype=float)))


def _response(red: Reduction, w: np.ndarray) -> np.ndarray:
    """The reduced loop at the frequencies ``w`` (any shape): (*w.shape, p, m), ``nan`` where
    jωI − A is numerically singular (κ₁ ε ≥ 1, κ₁ estimated by :mod:`thesis1.frequency`)."""
    G, _ = red(w, condition=True)
    return np.moveaxis(G, (0, 1), (-2, -1))


def _substitution(red: Reduction) -> Callable[[np.ndarray], np.ndarray]:
    """The reduced loop's C U (jωI − T)⁻¹ Uᴴ B at a few frequencies (any shape): (*shape, p,
    m), one back substitution over every point and input at once, row by row of T (O(n² m) a
    point, no condition estimate: ``nan`` only where some jω = T_kk exactly) — the root
    finders' and zooms' evaluator, a call costing a few numpy operations a row.  (Called where
    numpy's floating-point errors are ignored.)"""
    T, left, right = red.T, red.left, red.right
    p, m, n = red.shape
    d = np.diag(T)[:, None]
    rows = [T[k, k + 1:] for k in range(n)]
    rhs = [right[k][:, None] for k in range(n)]

    def G(w: np.ndarray) -> np.ndarray:
        w = np.asarray(w, dtype=float)
        P = w.size
        inv = 1.0 / (1j * w.reshape(1, P) - d)                    # (n, P)
        X = np.empty((n, m, P), complex)
        flat = X.reshape(n, m * P)
        for k in range(n - 1, -1, -1):                          # row k of (jωI − T) X = Uᴴ B
            if k < n - 1:
                np.matmul(rows[k], flat[k + 1:], out=flat[k])
                X[k] += rhs[k]
            else:
                X[k] = rhs[k]
            X[k] *= inv[k]
        out = np.matmul(left, flat).reshape(p, m, P)
        singular = ~np.isfinite(inv).all(axis=0)
        if singular.any():
            out[:, :, singular] = np.nan
        if p == m == 1:
            return out.reshape(w.shape + (1, 1))
        return np.moveaxis(out, (0, 1), (-2, -1)).reshape(w.shape + (p, m))

    return G


def _stacked(reds: list[Reduction]) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """The SISO loops L_j(jω) = c_j U_j (jωI − T_j)⁻¹ U_jᴴ b_j of reductions of one size at
    the rows of frequencies ``w`` (R, P), loop ``which[r]`` on row r: one back substitution
    over every row and point at once, the rows' triangles stacked (R, n, n), row by row of T
    as :func:`_substitution` — the cost of one loop's call for all of them.  ``nan`` only
    where some jω = T_kk exactly.  (Called where numpy's floating-point errors are
    ignored.)"""
    T = np.stack([r.T for r in reds])                           # (J, n, n)
    left = np.stack([r.left[0] for r in reds])[:, None, :]      # (J, 1, n)
    right = np.stack([r.right[:, 0] for r in reds])[:, :, None]  # (J, n, 1)
    d = np.diagonal(T, axis1=1, axis2=2)[:, :, None]            # (J, n, 1)
    n = T.shape[1]
    one = len(reds) == 1

    def L(w: np.ndarray, which: np.ndarray) -> np.ndarray:
        W = np.asarray(w, dtype=float)
        shape = W.shape
        if W.ndim < 2:
            W = W.reshape(-1, 1)
        if one:                                                 # every row the one loop's
            Tr, lr, rr, dr = T, left, right, d
        else:
            k = np.asarray(which).reshape(-1)
            Tr, lr, rr, dr = T[k], left[k], right[k], d[k]
        inv = 1.0 / (1j * W[:, None, :] - dr)                   # (R, n, P)
        X = np.empty(inv.shape, complex)
        for k in range(n - 1, -1, -1):                          # row k of (jωI − T) X = Uᴴ b
            if k < n - 1:
                np.matmul(Tr[:, k:k + 1, k + 1:], X[:, k + 1:], out=X[:, k:k + 1])
                X[:, k] += rr[:, k]
            else:
                X[:, k] = rr[:, k]
            X[:, k] *= inv[:, k]
        out = np.matmul(lr, X)[:, 0]                            # (R, P)
        singular = ~np.isfinite(inv).all(axis=1)
        if singular.any():
            out[singular] = np.nan
        return out.reshape(shape)

    return L


@dataclass(frozen=True)
class LoopMargins:
    """One input's margins, the other loops closed (``input`` 0-based; None: there is none)."""

    input: int
    label: str
    gain_margin: float | None          # the factor above 1 at which the loop goes unstable
    gain_margin_omega: float | None    # rad/s, where (the phase crossover)
    gain_margin_low: float | None      # the factor below 1 (None: down to 0 stays stable)
    gain_margin_low_omega: float | None
    phase_margin: float | None         # degrees, mod(∠L, 360°) − 180° of the least magnitude
    crossover: float | None            # rad/s, its gain crossover
    delay_margin: float | None         # s, the smallest delay making the loop unstable
    disk_margin: float                 # α = 2 / max |S_i − T_i|
    disk_margin_omega: float           # rad/s, where max |S_i − T_i| is

    @property
    def gain_change(self) -> float | None:
        """The smallest relative gain change that makes the loop unstable (None: none)."""
        out = [abs(k - 1.0) for k in (self.gain_margin, self.gain_margin_low) if k is not None]
        return min(out) if out else None


@dataclass(frozen=True)
class LoopSet:
    """The margins of one loop (state feedback, or with the estimator): per input and for
    all inputs at once; ``omega``, ``sigma_S``, ``sigma_T`` are the grid's σ̄(S), σ̄(T)."""

    kind: str                          # "state feedback" or "observer"
    stable: bool
    loop_at_a_time: tuple[LoopMargins, ...]
    multiloop_disk_margin: float | None
    multiloop_disk_omega: float | None
    sensitivity_peak: float | None     # ‖S‖∞ (absolute)
    sensitivity_peak_omega: float | None
    complementary_peak: float | None   # ‖T‖∞
    omega: np.ndarray
    sigma_S: np.ndarray
    sigma_T: np.ndarray

    @property
    def sensitivity_peak_db(self) -> float | None:
        p = self.sensitivity_peak
        return None if p is None else (math.inf if p == math.inf else 20.0 * math.log10(p))

    @property
    def iso14839_zone(self) -> str | None:
        return iso14839_zone(self.sensitivity_peak_db)


@dataclass(frozen=True)
class Margins:
    """MARGINS: the loop broken at the plant input (state feedback, and with the estimator
    where OBS ran)."""

    name: ClassVar[str] = "MARGINS"
    state_feedback: LoopSet
    observer: LoopSet | None
    method: str
    #: LQR with a diagonal R: the margins it guarantees per loop (gain 1/2 to ∞, phase ≥ 60°).
    lqr_guarantee: bool = False
    #: the findings, split by severity as every stage's (Run.warnings / Run.notes collect them)
    warnings: tuple[Finding, ...] = ()
    notes: tuple[Finding, ...] = ()

    @property
    def findings(self) -> tuple[Finding, ...]:
        """The warnings and the notes, in that order."""
        return self.warnings + self.notes


def iso14839_zone(peak_db: float | None) -> str | None:
    """The zone of ISO 14839-3 for a sensitivity peak in dB (None: no peak)."""
    if peak_db is None or not math.isfinite(peak_db) and peak_db != math.inf:
        return None
    for zone, limit in ISO14839_ZONES:
        if peak_db < limit:
            return zone
    return "D"


# -- the loops ------------------------------------------------------------------------------

def state_feedback_loop(A, B, K) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A_L, B_L, C_L) of L(s) = −K (sI − A)⁻¹ B."""
    return np.asarray(A, float), np.asarray(B, float), -np.asarray(K, float)


def observer_loop(A, B, C, K, L) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A_L, B_L, C_L) of the loop with the estimator x̂' = (A + B K − L C) x̂ + L y, u = K x̂,
    broken at the plant input: states (x, x̂), closing it gives OBS's [[A, B K], [L C,
    A + B K − L C]]."""
    A, B, C, K, L = (np.asarray(a, float) for a in (A, B, C, K, L))
    n, m = B.shape
    AL = np.block([[A, np.zeros((n, n))], [L @ C, A + B @ K - L @ C]])
    BL = np.vstack([B, np.zeros((n, m))])
    CL = np.hstack([np.zeros((m, n)), -K])
    return AL, BL, CL


def _stable(M: np.ndarray, ev: np.ndarray | None = None) -> bool:
    """All eigenvalues of M (``ev``, when known) finite and in the open left half-plane."""
    ev = np.linalg.eigvals(M) if ev is None else ev
    return bool(np.all(np.isfinite(ev)) and np.all(ev.real < 0))


#: A lightly damped mode z adds the frequencies |Im z| + |Re z| × these to the grid.
_MODE_OFFSETS = np.linspace(-4, 4, 33)


def _grid(*matrices: np.ndarray, extra=(), eigenvalues: np.ndarray | None = None
          ) -> np.ndarray:
    """A log grid from 1e-3 × the slowest to 1e3 × the fastest eigenvalue of ``matrices``
    (or of the ``eigenvalues`` given), with the lightly damped modes' frequencies and
    ``extra`` added."""
    ev = np.concatenate([np.linalg.eigvals(M) for M in matrices]) if eigenvalues is None \
        else np.asarray(eigenvalues)
    r = np.abs(ev)
    r = r[np.isfinite(r) & (r > 1e-290)]
    lo, hi = (float(r.min()) * 1e-3, float(r.max()) * 1e3) if len(r) else (1e-3, 1e3)
    lo, hi = max(lo, 1e-300), min(hi, 1e300)     # wild scales: the ends stay finite doubles
    pts = math.ceil(POINTS_PER_DECADE * (math.log10(hi) - math.log10(lo))) + 1
    grid = np.geomspace(lo, hi, min(pts, MAX_POINTS))
    z = ev[np.isfinite(ev)]
    z = z[np.abs(z.imag) > 1e-8 * np.abs(z)]
    modes = (np.abs(z.imag)[:, None] + np.abs(z.real)[:, None] * _MODE_OFFSETS).ravel()
    modes = modes[(modes >= lo) & (modes <= hi)]
    return sorted_unique(np.concatenate([grid, np.asarray(extra, float).ravel(), modes]))


def _roots(f: Callable[[np.ndarray, np.ndarray], np.ndarray], a: np.ndarray, b: np.ndarray,
           fa: np.ndarray, fb: np.ndarray) -> np.ndarray:
    """The sign change in every bracket [a_k, b_k] (f's values fa_k, fb_k at its ends), to
    the double's precision: the Illinois variant of regula falsi (superlinear, the bracket
    kept), a bisection step where the interpolated point would leave the bracket — every
    bracket still open a step, one call f(ω, k) for all of them (k: the brackets' indices,
    so that brackets of different functions of one evaluation share the call).

    A bracket is closed when it is 4 ε wide, when f is 0 (or not finite) at a point, or when
    the interpolated point rounds onto an end whose value is f's own (not halved by the
    Illinois step): the secant through two values of opposite signs then puts the sign change
    within a rounding of that end, which is the root to the double's precision — bisecting
    on towards it would take a step a bit."""
    a, b = np.array(a, dtype=float), np.array(b, dtype=float)
    fa, fb = np.array(fa, dtype=float), np.array(fb, dtype=float)
    side = np.zeros(len(a), dtype=int)
    halved_a = np.zeros(len(a), dtype=bool)      # fa (fb) halved since that end was set
    halved_b = np.zeros(len(a), dtype=bool)
    out = np.full(len(a), math.nan)
    live = np.ones(len(a), dtype=bool)
    tol = 4 * np.finfo(float).eps
    for _ in range(200):
        narrow = live & ~(b - a > tol * np.maximum(np.abs(a), np.abs(b)))
        out[narrow] = 0.5 * (a[narrow] + b[narrow])
        live &= ~narrow
        k = np.flatnonzero(live)
        if not len(k):
            break
        ak, bk, fak, fbk = a[k], b[k], fa[k], fb[k]
        mid = 0.5 * (ak + bk)
        c = np.where(fbk != fak, (ak * fbk - bk * fak) / np.where(fbk != fak, fbk - fak, 1.0),
                     mid)
        finite = np.isfinite(c)
        on_a = finite & (c <= ak) & ~halved_a[k]
        on_b = finite & (c >= bk) & ~halved_b[k] & ~on_a
        done = on_a | on_b
        if done.any():
            out[k[on_a]], out[k[on_b]] = ak[on_a], bk[on_b]
            live[k[done]] = False
            go = ~done
            k, ak, bk, c, mid = k[go], ak[go], bk[go], c[go], mid[go]
            if not len(k):
                continue
        outside = ~((ak < c) & (c < bk) & np.isfinite(c))
        c[outside] = mid[outside]
        fc = np.asarray(f(c, k), dtype=float)
        hit = (fc == 0) | ~np.isfinite(fc)
        out[k[hit]] = c[hit]
        live[k[hit]] = False
        go = ~hit
        k, c, fc = k[go], c[go], fc[go]
        left = (fc < 0) == (fa[k] < 0)
        kl, kr = k[left], k[~left]
        a[kl], fa[kl], halved_a[kl] = c[left], fc[left], False
        again = kl[side[kl] == -1]
        fb[again] *= 0.5
        halved_b[again] = True
        side[kl] = -1
        b[kr], fb[kr], halved_b[kr] = c[~left], fc[~left], False
        again = kr[side[kr] == 1]
        fa[again] *= 0.5
        halved_a[again] = True
        side[kr] = 1
    out[live] = 0.5 * (a[live] + b[live])
    return out


def _windows(candidates: np.ndarray) -> np.ndarray:
    """41 frequencies within ±_BRACKET of each candidate ω > 0 (K, 41)."""
    c = np.asarray(candidates, dtype=float)
    c = c[(c > 0) & np.isfinite(c)]
    return np.linspace(c * (1 - _BRACKET), c * (1 + _BRACKET), 41, axis=1)


def _brackets(w: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, ...]:
    """The sign changes of v along the rows of w (2-D, rows of frequencies): their brackets'
    ends a, b, the values there fa, fb and the row of each; the frequencies where v is
    exactly 0 and their rows."""
    ok = np.isfinite(v)
    s = np.sign(v)
    r, i = np.nonzero(ok[:, :-1] & ok[:, 1:] & (s[:, :-1] * s[:, 1:] < 0))
    zr, zi = np.nonzero(ok & (v == 0))
    return w[r, i], w[r, i + 1], v[r, i], v[r, i + 1], r, w[zr, zi], zr


def _distinct(w: np.ndarray) -> list[float]:
    """The sorted frequencies, those within 1e-9 (relative) of the previous dropped."""
    unique: list[float] = []
    for x in np.sort(w).tolist():
        if not unique or x - unique[-1] > 1e-9 * x:
            unique.append(x)
    return unique


def _imaginary(z: np.ndarray, rtol: float = 1e-3) -> np.ndarray:
    """The |Im| of the finite values of z close to the imaginary axis."""
    z = z[np.isfinite(z)]
    return np.abs(z[np.abs(z.real) <= rtol * np.maximum(np.abs(z), 1e-300)].imag)


def _phase_candidates(A: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The imaginary zeros of H(s) = L(s) − L(−s) (where L(jω) is real), H realised by
    (diag(A, −A), [b; b], [c, c]): with C_h B_h = 2 c b ≠ 0 (relative degree 1) they are the
    eigenvalues of P A_h, P = I − B_h (C_h B_h)⁻¹ C_h (the zero dynamics, and 0); otherwise
    none (the grid's sign changes alone find the crossovers)."""
    n = A.shape[0]
    Ah = np.zeros((2 * n, 2 * n))
    Ah[:n, :n], Ah[n:, n:] = A, -A
    Bh = np.vstack([b, b])
    Ch = np.hstack([c, c])
    cb = float((Ch @ Bh)[0, 0])
    if not abs(cb) > 1e-12 * float(np.linalg.norm(Ch) * np.linalg.norm(Bh)):
        return np.zeros(0)
    P = np.eye(2 * n) - Bh @ Ch / cb
    try:
        z = np.linalg.eigvals(P @ Ah)
    except np.linalg.LinAlgError:
        return np.zeros(0)
    return _imaginary(z)


def _gain_candidates(A: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The imaginary eigenvalues of [[−A, b c], [−b c, A]]: where |L(jω)| = 1."""
    n = A.shape[0]
    bc = b @ c
    H = np.empty((2 * n, 2 * n))
    H[:n, :n], H[:n, n:], H[n:, :n], H[n:, n:] = -A, bc, -bc, A
    try:
        z = np.linalg.eigvals(H)
    except np.linalg.LinAlgError:
        return np.zeros(0)
    return _imaginary(z)


def _zoom(f: Callable[[np.ndarray, np.ndarray], np.ndarray], a: np.ndarray, b: np.ndarray,
          points: int = 33, rtol: float = 1e-10) -> tuple[np.ndarray, np.ndarray]:
    """The maximum of f in each bracket [a_k, b_k]: ``points`` frequencies (log-spaced) a
    round across every bracket still open (one call f(ω, k), ω (K, points), k the brackets'
    indices), each bracket shrunk to its best's neighbours (16× a round) until it is ``rtol``
    wide in log ω (the value is then exact to ~rtol²: the curve is flat at its maximum).
    Returns (ω*, f(ω*)) per bracket."""
    la, lb = np.log(np.asarray(a, dtype=float)), np.log(np.asarray(b, dtype=float))
    best_w, best_v = np.exp(la), np.full(len(la), -math.inf)
    live = np.arange(len(la))
    t = np.linspace(0.0, 1.0, points)
    for _ in range(40):
        if not len(live):
            break
        lo = la[live][:, None]
        w = np.exp(lo + (lb[live][:, None] - lo) * t)
        v = np.asarray(f(w, live), dtype=float)
        v = np.where(np.isfinite(v), v, -np.inf)
        k = np.argmax(v, axis=1)
        r = np.arange(len(live))
        better = v[r, k] > best_v[live]
        best_w[live[better]], best_v[live[better]] = w[r, k][better], v[r, k][better]
        la[live] = np.log(w[r, np.maximum(k - 1, 0)])
        lb[live] = np.log(w[r, np.minimum(k + 1, points - 1)])
        live = live[~(lb[live] - la[live] <= rtol)]
    return best_w, best_v


def _refined_maxima(f: Callable[[np.ndarray, np.ndarray], np.ndarray], grid: np.ndarray,
                    curves: list[np.ndarray], top: int = 3) -> list[tuple[float, float]]:
    """max over ω ≥ 0 of each function j, its values ``curves[j]`` on the grid (ω = 0
    included when grid[0] == 0): the grid's best, and its ``top`` best local maxima refined
    between their neighbours — every function's brackets in one :func:`_zoom`, f(ω, j) the
    functions ``j`` (one a row of ω) at once."""
    best: list[tuple[float, float]] = []
    a, b, owner = [], [], []
    for j, values in enumerate(curves):
        v = np.where(np.isfinite(values), values, -np.inf)
        if not np.any(np.isfinite(v)):
            best.append((math.nan, math.nan))
            continue
        interior = np.flatnonzero((v[1:-1] >= v[:-2]) & (v[1:-1] >= v[2:])) + 1
        order = interior[np.argsort(-v[interior])][:top]
        best.append((float(grid[int(np.argmax(v))]), float(np.max(v))))
        if len(order):
            lo = grid[order - 1].astype(float)
            a.append(np.where(lo <= 0, grid[order] * 1e-3, lo))
            b.append(grid[order + 1].astype(float))
            owner.append(np.full(len(order), j))
    if a:
        whose = np.concatenate(owner)
        for w, val, j in zip(*_zoom(lambda W, k: f(W, whose[k]), np.concatenate(a),
                                    np.concatenate(b)), whose.tolist()):
            if math.isfinite(val) and val > best[j][1]:
                best[j] = (float(w), float(val))
    return best


def _at_infinity(w: float, peak: float) -> tuple[float, float]:
    """A strictly proper L has S = I and S − T = I at ω = ∞ (σ̄ = 1): the supremum is 1
    there when nothing on the grid is higher."""
    return (w, peak) if peak >= 1.0 else (math.inf, 1.0)


def _grid0(grid: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], grid])


def loop_margins(A_i: np.ndarray, b: np.ndarray, c: np.ndarray, grid: np.ndarray,
                 index: int = 0, label: str = "") -> LoopMargins:
    """The margins of the SISO loop L(s) = c (sI − A_i)⁻¹ b (closed: A_i − b c, assumed
    stable) — see the module's docstring.  A_i is reduced once; every evaluation of L (the
    grid, the crossovers' brackets and refinement, the disk margin's zoom) is on that
    reduction, many frequencies a call."""
    with np.errstate(all="ignore"):
        loops = _Loops([(A_i, b, c)], grid)
        (w_peak, peak), = _refined_maxima(loops.disk, loops.g0, [loops.disk_curve(0)])
        return loops.margins(0, index, label, *_at_infinity(w_peak, peak))


class _Loops:
    """The SISO loops L_i(s) = c_i (sI − A_i)⁻¹ b_i of one loop set (A_i of one size), each
    reduced once (:func:`thesis1.frequency.reduce`) and evaluated together
    (:func:`_stacked`): the grid (with FREQ's condition estimate), then every loop's
    crossovers — Im L_i = 0 (phase, kind 0) and log |L_i| = 0 (gain, kind 1), bracketed on the
    grid and around the candidates — refined together, one evaluation a step for all."""

    def __init__(self, systems: list[tuple[np.ndarray, np.ndarray, np.ndarray]],
                 grid: np.ndarray):
        systems = [(A, np.asarray(b, float).reshape(-1, 1), np.asarray(c, float).reshape(1, -1))
                   for A, b, c in systems]
        reds = [reduce(A, b, c) for A, b, c in systems]
        self.L = L = _stacked(reds)
        self.g0 = g0 = _grid0(grid)
        self.L0 = L0 = np.stack([_response(red, g0)[:, 0, 0] for red in reds])  # (J, N + 1)
        J = len(reds)
        wp = [_windows(_phase_candidates(*sy)) for sy in systems]
        wg = [_windows(_gain_candidates(*sy)) for sy in systems]
        rows = np.concatenate(wp + wg)                              # (K, 41)
        row_loop = np.repeat(np.tile(np.arange(J), 2), [len(x) for x in wp + wg])
        Lw = L(rows, row_loop)
        grids = np.broadcast_to(grid, (J, len(grid)))
        P = sum(len(x) for x in wp)                                 # the phase windows' rows
        found = [_brackets(grids, L0[:, 1:].imag), _brackets(rows[:P], Lw[:P].imag),
                 _brackets(grids, np.log(np.abs(L0[:, 1:]))),
                 _brackets(rows[P:], np.log(np.abs(Lw[P:])))]
        window_loop = [None, row_loop[:P], None, row_loop[P:]]      # a window row's loop

        def loop_of(j: int, r: np.ndarray) -> np.ndarray:
            return r if window_loop[j] is None else window_loop[j][r]

        kinds = np.concatenate([np.full(len(x[0]), j // 2) for j, x in enumerate(found)])
        owner = np.concatenate([loop_of(j, x[4]) for j, x in enumerate(found)])

        def part(w: np.ndarray, k: np.ndarray) -> np.ndarray:
            # Im L or log |L|, taken as 0 within 4 ε |L| (4 ε) of it: the root to the
            # precision of L's evaluation (the bracket closes there, :func:`_roots`)
            Lv = L(w, owner[k])
            phase = kinds[k] == 0
            v = np.where(phase, Lv.imag, np.log(np.abs(Lv)))
            return np.where(np.abs(v) <= np.where(phase, _ZERO * np.abs(Lv), _ZERO), 0.0, v)

        roots = _roots(part, *(np.concatenate([x[i] for x in found]) for i in range(4)))
        zero_w = [np.concatenate([found[j][5], found[j + 1][5]]) for j in (0, 2)]
        zero_loop = [np.concatenate([loop_of(j, found[j][6]), loop_of(j + 1, found[j + 1][6])])
                     for j in (0, 2)]
        self.w180 = [_distinct(np.concatenate([roots[(kinds == 0) & (owner == i)],
                                               zero_w[0][zero_loop[0] == i]])) for i in range(J)]
        self.wc = [_distinct(np.concatenate([roots[(kinds == 1) & (owner == i)],
                                             zero_w[1][zero_loop[1] == i]])) for i in range(J)]
        at = [np.array(self.w180[i] + self.wc[i]) for i in range(J)]
        Lat = L(np.concatenate(at), np.repeat(np.arange(J), [len(x) for x in at]))
        self.Lat = np.split(Lat, np.cumsum([len(x) for x in at])[:-1])

    def disk_curve(self, i: int) -> np.ndarray:
        """|S_i − T_i| on the grid (ω = 0 first)."""
        return _disk(self.L0[i])

    def disk(self, w: np.ndarray, i: np.ndarray) -> np.ndarray:
        """|S_i − T_i| of loop i[r] at the frequencies of row r of w."""
        return _disk(self.L(w, i))

    def margins(self, i: int, index: int, label: str, w_peak: float, peak: float
                ) -> LoopMargins:
        """Loop i's margins, its disk margin's peak |S_i − T_i| given."""
        w180, wc, Lat = self.w180[i], self.wc[i], self.Lat[i]
        # gain margins: L(jω) real and negative, ω = 0 included
        factors: list[tuple[float, float]] = []
        L180 = np.concatenate([self.L0[i, :1], Lat[:len(w180)]])
        for w, Lv in zip([0.0] + w180, L180):
            if np.isfinite(Lv) and Lv.real < 0 and abs(Lv) < 1e300:
                factors.append((-1.0 / Lv.real, w))
        up = [(k, w) for k, w in factors if k > 1.0]
        low = [(k, w) for k, w in factors if 0.0 <= k < 1.0]
        gm, gm_w = min(up) if up else (None, None)
        gml, gml_w = max(low) if low else (None, None)
        # phase margin: |L(jω)| = 1
        pm = pm_w = dm = None
        if wc:
            Lc = Lat[len(w180):]
            pms = np.remainder(np.degrees(np.angle(Lc)), 360.0) - 180.0
            j = int(np.argmin(np.abs(pms)))
            pm, pm_w = float(pms[j]), float(wc[j])
            delays = np.radians(np.remainder(pms, 360.0)) / np.array(wc)
            dm = float(delays.min())
        disk = 2.0 / peak if peak > 0 else math.inf
        return LoopMargins(input=index, label=label,
                           gain_margin=None if gm is None else float(gm),
                           gain_margin_omega=None if gm_w is None else float(gm_w),
                           gain_margin_low=None if gml is None else float(gml),
                           gain_margin_low_omega=None if gml_w is None else float(gml_w),
                           phase_margin=pm, crossover=pm_w, delay_margin=dm,
                           disk_margin=float(disk), disk_margin_omega=float(w_peak))


def _disk(Lw: np.ndarray) -> np.ndarray:
    """|S − T| = |(1 − L)/(1 + L)| of a SISO loop."""
    return np.abs((1 - Lw) / (1 + Lw))


def _sigma_max(M: np.ndarray) -> np.ndarray:
    """σ̄ of each matrix of the stack M (..., m, m) (NaN where one is not finite): |M| for
    m = 1; for m = 2 the larger eigenvalue of the Hermitian MᴴM = [[p, q], [q̄, r]],
    σ̄² = (p + r)/2 + √(((p − r)/2)² + |q|²) — a sum of positive terms, good to a few ε —
    from M as it is, and again from M scaled by its largest entry where a square could
    have overflowed or underflowed (σ̄ outside 1e-145 … 1e145, or not finite); an SVD beyond."""
    m = M.shape[-1]
    if m == 1:
        return np.abs(M[..., 0, 0])
    if m == 2:
        out = _sigma_2(M)
        redo = ~((out > 1e-145) & (out < 1e145))
        if redo.any():
            out[redo] = _sigma_2_scaled(M[redo])
        return out
    bad = ~np.all(np.isfinite(M), axis=(-2, -1))
    M = np.where(bad[..., None, None], 0, M)
    return np.where(bad, np.nan, np.linalg.svd(M, compute_uv=False)[..., 0])


def _sigma_2(X: np.ndarray) -> np.ndarray:
    """σ̄ of each 2 × 2 matrix of X by the formula of :func:`_sigma_max`, unscaled."""
    sq = X.real ** 2 + X.imag ** 2
    p, r = sq[..., 0, 0] + sq[..., 1, 0], sq[..., 0, 1] + sq[..., 1, 1]
    q = X[..., 0, 0].conj() * X[..., 0, 1] + X[..., 1, 0].conj() * X[..., 1, 1]
    return np.sqrt(0.5 * (p + r) + np.hypot(0.5 * (p - r), np.abs(q)))


def _sigma_2_scaled(M: np.ndarray) -> np.ndarray:
    """:func:`_sigma_2` of M scaled by its largest entry (no overflow), NaN where M is not
    finite."""
    s = np.abs(M).max(axis=(-2, -1))
    scale = np.where(s > 0, s, 1.0)
    out = _sigma_2(M / scale[..., None, None]) * scale
    return np.where(np.all(np.isfinite(M), axis=(-2, -1)), out, np.nan)


def _inverse(M: np.ndarray) -> np.ndarray:
    """The inverse of each matrix of the stack M (..., m, m): 1/M for m = 1; for m = 2 its
    adjugate over its determinant — each entry good to about 2 κ₂ ε of its magnitude
    ((|M₀₀ M₁₁| + |M₀₁ M₁₀|)/|det M| ≤ ‖M‖_F²/(σ₁ σ₂) ≤ 2 κ₂), an LU solve's accuracy, in a few
    elementwise operations instead of a batched LAPACK call; ``numpy.linalg.inv`` beyond
    (NaN and inf where M is singular or not finite)."""
    m = M.shape[-1]
    if m == 1:
        return 1.0 / M
    if m == 2:
        a, b, c, d = M[..., 0, 0], M[..., 0, 1], M[..., 1, 0], M[..., 1, 1]
        r = 1.0 / (a * d - b * c)
        out = np.empty(M.shape, complex)
        out[..., 0, 0], out[..., 0, 1] = d * r, -b * r
        out[..., 1, 0], out[..., 1, 1] = -c * r, a * r
        return out
    return np.linalg.inv(M)


def loop_set(AL: np.ndarray, BL: np.ndarray, CL: np.ndarray, kind: str = "state feedback",
             labels: tuple[str, ...] = ()) -> LoopSet:
    """Every margin of the loop L(s) = C_L (sI − A_L)⁻¹ B_L (m × m), broken at the plant
    input."""
    with np.errstate(all="ignore"):
        return _loop_set(AL, BL, CL, kind, labels)


def _loop_set(AL, BL, CL, kind, labels) -> LoopSet:
    m = BL.shape[1]
    labels = labels or tuple(f"u{i + 1}" for i in range(m))
    closed = AL - BL @ CL
    ev_closed = np.linalg.eigvals(closed)
    stable = _stable(closed, ev_closed)
    grid = _grid(eigenvalues=np.concatenate([np.linalg.eigvals(AL), ev_closed]))
    if not stable:
        empty = np.zeros(0)
        return LoopSet(kind=kind, stable=False, loop_at_a_time=(), multiloop_disk_margin=None,
                       multiloop_disk_omega=None, sensitivity_peak=None,
                       sensitivity_peak_omega=None, complementary_peak=None, omega=empty,
                       sigma_S=empty, sigma_T=empty)
    systems = []
    for i in range(m):
        others = [j for j in range(m) if j != i]
        A_i = AL - BL[:, others] @ CL[others] if others else AL
        systems.append((A_i, BL[:, i], CL[i]))
    loops = _Loops(systems, grid)
    red = reduce(AL, BL, CL)
    few = _substitution(red)
    eye = np.eye(m)
    g0 = loops.g0
    S = _inverse(eye + _response(red, g0))
    sS, sT, sST = _sigma_max(np.stack([S, eye - S, 2 * S - eye]))

    # every maximum in one zoom: each loop's |S_i − T_i| (function i < m), σ̄(S) (m) and
    # σ̄(S − T) = σ̄(2 S − I) (m + 1), one evaluation of the loops and one of S a round
    def f(w: np.ndarray, j: np.ndarray) -> np.ndarray:
        out = np.empty(w.shape)
        siso = j < m
        if siso.any():
            out[siso] = loops.disk(w[siso], j[siso])
        if not siso.all():
            Sw = _inverse(eye + few(w[~siso]))
            ST = (j[~siso] == m + 1)[:, None, None, None]
            out[~siso] = _sigma_max(np.where(ST, 2 * Sw - eye, Sw))
        return out

    peaks = [_at_infinity(*p) for p in _refined_maxima(
        f, g0, [loops.disk_curve(i) for i in range(m)] + [sS, sST])]
    (ws, ps), (wd, pd) = peaks[m], peaks[m + 1]
    lms = tuple(loops.margins(i, i, labels[i], *peaks[i]) for i in range(m))
    pt = float(np.nanmax(sT)) if np.any(np.isfinite(sT)) else math.nan    # ‖T‖∞: the grid's
    return LoopSet(kind=kind, stable=True, loop_at_a_time=lms,
                   multiloop_disk_margin=float(2.0 / pd) if pd > 0 else math.inf,
                   multiloop_disk_omega=float(wd), sensitivity_peak=float(ps),
                   sensitivity_peak_omega=float(ws), complementary_peak=float(pt),
                   omega=grid, sigma_S=sS[1:], sigma_T=sT[1:])


def _findings(s: LoopSet) -> list[Finding]:
    if not s.stable:
        return [Finding("MARGINS", "closed-loop-unstable", Severity.WARNING,
                        {"loop": s.kind})]
    out = []
    for lm in s.loop_at_a_time:
        change = lm.gain_change
        if change is not None and change < TINY_GAIN_CHANGE:
            up = lm.gain_margin is not None and abs(lm.gain_margin - 1) == change
            out.append(Finding("MARGINS", "tiny-gain-margin", Severity.WARNING, {
                "loop": s.kind, "input": lm.input + 1, "label": lm.label,
                "factor": lm.gain_margin if up else lm.gain_margin_low,
                "change_percent": 100.0 * change, "direction": "up" if up else "down",
                "disk_margin": lm.disk_margin}))
    return out


def _lqr_diagonal_R(model: Any) -> bool:
    R = getattr(model, "lqr_R", None)
    if R is None:
        return getattr(model, "method", "") == "lqr"     # the default R = I
    R = np.asarray(R, float)
    if R.ndim == 1:                                       # written as its diagonal
        return True
    return bool(np.count_nonzero(R - np.diag(np.diag(R))) == 0)


def margins(ctx: Context) -> Margins:
    """MARGINS: the margins of the state-feedback loop, and of the loop with the estimator
    where OBS ran (Doyle 1978: an observer can lose the state feedback's margins)."""
    system, g = ctx.system, ctx.get(Gain)
    m = system.m
    labels = ("U_x", "U_y") if system.damping is not None and m == 2 else tuple(
        f"u{i + 1}" for i in range(m))          # FREQ's names of the inputs
    sf = loop_set(*state_feedback_loop(system.A, system.B, g.K), "state feedback", labels)
    ob = None
    if "OBS" in ctx and system.C is not None:
        ob = loop_set(*observer_loop(system.A, system.B, system.C, g.K, ctx["OBS"].L),
                      "observer", labels)
    findings = _findings(sf) + (_findings(ob) if ob is not None else [])
    method = g.method
    lqr = method == "lqr" and _lqr_diagonal_R(ctx.model)
    if lqr and sf.stable:
        for lm in sf.loop_at_a_time:
            low_ok = lm.gain_margin_low is None or lm.gain_margin_low <= 0.5 + 1e-9
            pm_ok = lm.phase_margin is None or abs(lm.phase_margin) >= 60 - 1e-6
            if lm.gain_margin is not None or not low_ok or not pm_ok:
                findings.append(Finding("MARGINS", "lqr-guarantee-missed", Severity.WARNING, {
                    "input": lm.input + 1, "gain_margin": lm.gain_margin,
                    "gain_margin_low": lm.gain_margin_low, "phase_margin": lm.phase_margin}))
    return Margins(state_feedback=sf, observer=ob, method=method, lqr_guarantee=lqr,
                   warnings=tuple(f for f in findings if f.severity != Severity.NOTE),
                   notes=tuple(f for f in findings if f.severity == Severity.NOTE))
