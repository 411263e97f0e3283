"""FREQ: the frequency domain of §3.2.4 — G(s) = C (sI − A)⁻¹ B (eq. 3.17) open and closed loop,
its transfer functions T_ij = N_ij(s)/Δ(s) (eq. 3.18–3.21), the uncoupled forms at φ₀ = 0° and
90° (eq. 3.22–3.23), the resonances, and the rotor's response to its mass unbalance (§3.2.1).

Not a THESIS1 subroutine: THESIS1 stopped at time responses.  FREQ runs after COE (and OBS)
and RUN2, on ABMAT's A, B and COE's A + B K (the sign u = K x + v of eq. 2.69: the closed loop
is from v to y).

The frequency response on the grid is one batched LAPACK call on the stacked (N, n, n) array
jωI − A (``numpy.linalg.inv``, which gives every point's exact 1-norm condition number with G;
``numpy.linalg.solve`` where no condition is wanted), so an ill-conditioned point is reported
with its figure, never silently.

Nothing here draws or formats: the presenters (:mod:`thesis1.present.freq`) do.
"""

from __future__ import annotations

import math
import warnings as _warnings
from dataclasses import dataclass
from typing import Any, Callable, ClassVar

import numpy as np

from .base import Context, StageError
from .gain import Gain

__all__ = ["Freq", "Channel", "Peak", "CrossTerms", "Unbalance", "freq", "frequency_response",
           "default_grid", "channel_name", "transfer_numerators", "phase_deg", "orbit_peak",
           "unbalance_response", "COND_WARNING", "POINTS_PER_DECADE", "MIN_POINTS",
           "MAX_DEFAULT_POINTS"]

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


@dataclass(frozen=True)
class Channel:
    """One transfer function T_ij(s) = N_ij(s)/Δ(s) of G(s) (eq. 3.19): output i, input j
    (1-based in ``name`` as the thesis writes them: T₃₂ is output 3 (y) over input 2 (U_y))."""

    name: str
    output: int
    input: int
    numerator: np.ndarray          # highest power first, n coefficients (degree ≤ n − 1)
    equation: str | None = None    # the thesis's equation for this channel ("3.21")


@dataclass(frozen=True)
class Peak:
    """A resonance of one channel of the open loop: where |G_ij(jω)| has a local maximum, how
    high, and what the closed loop has at the same frequency."""

    channel: str
    output: int
    input: int
    omega: float
    magnitude_open: float
    magnitude_closed: float

    @property
    def reduction_db(self) -> float:
        """How many dB the feedback removes at the peak: 20 log10(|G_open| / |G_closed|)."""
        o, c = self.magnitude_open, self.magnitude_closed
        if not (math.isfinite(o) and math.isfinite(c)) or (o == 0 and c == 0):
            return math.nan
        if c == 0 or o == 0:
            return math.inf if c == 0 else -math.inf
        with np.errstate(all="ignore"):
            return float(20.0 * (np.log10(o) - np.log10(c)))


@dataclass(frozen=True)
class CrossTerms:
    """The check of eq. 3.22–3.23 for a rotor at φ₀ = 0° or 90°: do the cross damping terms
    c_xy, c_yx vanish, and how far is T₃₂ from the uncoupled 1/(M s² + c s + k_s)?"""

    angle_deg: float               # 0 or 90 (φ₀ modulo 180°)
    equation: str                  # "3.22" or "3.23"
    direct: str                    # "ss" (0°) or "rr" (90°): the coefficient of the reduced form
    cxy: float
    cyx: float
    c_direct: float                # c_ss or c_rr, N s/m
    vanish: bool                   # |c_xy|, |c_yx| ≤ 1e-12 × the direct terms
    reduced_error: float           # max |T₃₂ − T₃₂,uncoupled| / max |T₃₂| on the grid
    film: str


@dataclass(frozen=True)
class Unbalance:
    """The steady-state orbit of a rotor under its mass unbalance, f = m e Ω² (cos Ωt, sin Ωt).

    ``amplitude_open``/``amplitude_closed``: (2, N) — the x then y amplitude (m) at each speed;
    ``force``: (N,) the largest |K x| along the closed-loop orbit (N).  The peaks are refined
    between the speeds of the grid (:func:`_zoom_max`), within its range.
    """

    mass_eccentricity: float
    speed: np.ndarray
    amplitude_open: np.ndarray
    amplitude_closed: np.ndarray
    force: np.ndarray
    peak_open: tuple[float, float]          # x, y (m)
    peak_open_speed: tuple[float, float]    # rad/s
    peak_closed: tuple[float, float]
    peak_closed_speed: tuple[float, float]
    force_peak: float                       # N
    force_peak_speed: float                 # rad/s
    closed_at_open_peak: tuple[float, float]    # the closed loop's x, y at peak_open_speed
    open_loop_stable: bool
    closed_loop_stable: bool


@dataclass(frozen=True)
class Freq:
    """FREQ: G(s) of eq. 3.17 open loop (A, B) and closed loop (A + B K), on a log grid."""

    name: ClassVar[str] = "FREQ"
    title: ClassVar[str] = "frequency response and unbalance, open and closed loop (§3.2.4)"
    omega: np.ndarray                        # (N,) rad/s, increasing
    output_labels: tuple[str, ...]
    input_labels: tuple[str, ...]
    output_units: tuple[str, ...]
    input_units: tuple[str, ...]
    C: np.ndarray                            # the outputs used (C, or I for a model without)
    open_loop: np.ndarray                    # (p, m, N) complex G(jω)
    closed_loop: np.ndarray                  # (p, m, N) complex
    characteristic_polynomial: np.ndarray    # Δ(s) of A, highest power first (eq. 3.18)
    closed_polynomial: np.ndarray            # of A + B K
    channels: tuple[Channel, ...]
    closed_channels: tuple[Channel, ...]
    peaks: tuple[Peak, ...]
    closed_peaks: tuple[Peak, ...]           # the closed loop's own resonances (open = closed)
    condition_open: float                    # the worst κ₁(jωI − A) on the grid
    condition_closed: float
    condition_omega: tuple[float, float]     # where each worst is
    polynomial_error: float                  # max |N/Δ − G| / max |G| of the channels
    grid: str                                # "default" or "model"
    cross_terms: CrossTerms | None = None
    unbalance: Unbalance | None = None
    warnings: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()              # what the reader should know, not a failure


# -- the numerics ----------------------------------------------------------------------------

def phase_deg(G: np.ndarray) -> np.ndarray:
    """The phase of G in degrees, unwrapped along the last axis (ω), starting in (−180, 180]."""
    return np.degrees(np.unwrap(np.angle(G), axis=-1))


def _singular_mask(M: np.ndarray) -> np.ndarray:
    """The points of the stack M (N, n, n) that are numerically singular (cond₂ ≥ 1/ε)."""
    sv = np.linalg.svd(M, compute_uv=False)
    return ~(sv[:, -1] > sv[:, 0] * np.finfo(float).eps)


#: The largest stack of jωI − A solved at once (complex numbers, 2²² = 64 MB): the grid is
#: batched in blocks of this size, so memory does not grow with the number of frequencies.
_BATCH_NUMBERS = 1 << 22
#: The most matrix entries the peak search may solve for when the modal form is not usable
#: (an ill-conditioned eigenvector matrix): beyond it the peaks are the dense grid's.
_ZOOM_BUDGET = 1 << 26


def frequency_response(A: np.ndarray, B: np.ndarray, C: np.ndarray | None,
                       omega: np.ndarray, condition: bool = True
                       ) -> tuple[np.ndarray, np.ndarray | None]:
    """G(jω) = C (jωI − A)⁻¹ B at every ω, by one batched LAPACK call (eq. 3.17).

    With ``condition`` the stacked (N, n, n) jωI − A is inverted at once
    (``numpy.linalg.inv``, LU with partial pivoting) and each point's 1-norm condition
    number κ₁ = ‖jωI − A‖₁ ‖(jωI − A)⁻¹‖₁ comes with it, exactly, for no more work; without,
    one batched ``numpy.linalg.solve`` against B.  Either way G is good to about κ·ε relative
    to its largest entry at that ω.

    Parameters
    ----------
    A, B, C : (n, n), (n, m), (p, n) arrays (C None: the identity, every state an output)
    omega : (N,) frequencies, rad/s
    condition : also return κ₁(jωI − A) per point

    Returns
    -------
    G : (p, m, N) complex
        ``nan`` where jωI − A is singular (a pole on the imaginary axis at that ω).
    cond : (N,) float or None
        ``inf`` where singular.
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    w = np.asarray(omega, dtype=float)
    n, m = B.shape
    chunk = max(1, _BATCH_NUMBERS // (n * n))
    if len(w) > chunk:                       # memory bounded: the stack a block of ω at a time
        parts = [frequency_response(A, B, C, w[k:k + chunk], condition)
                 for k in range(0, len(w), chunk)]
        G = np.concatenate([g for g, _ in parts], axis=-1)
        return G, (np.concatenate([c for _, c in parts]) if condition else None)
    M = -np.broadcast_to(A, (len(w), n, n)).astype(complex)
    M[:, np.arange(n), np.arange(n)] += 1j * w[:, None]
    Bc = B.astype(complex)
    cond = None
    try:
        if condition:
            Minv = np.linalg.inv(M)
            X = Minv @ Bc
        else:
            X = np.linalg.solve(M, np.broadcast_to(Bc, (len(w), n, m)))
    except np.linalg.LinAlgError:            # a singular point: the others, nan there
        bad = _singular_mask(M)
        X = np.full((len(w), n, m), np.nan + 0j)
        Minv = np.full((len(w), n, n), np.nan + 0j)
        ok = ~bad
        if ok.any():
            Minv[ok] = np.linalg.inv(M[ok])
            X[ok] = Minv[ok] @ Bc
    if condition:
        norm = np.abs(M).sum(axis=1).max(axis=-1)
        with np.errstate(invalid="ignore"):
            cond = norm * np.abs(Minv).sum(axis=1).max(axis=-1)
        cond = np.where(np.isfinite(cond), cond, np.inf)
    Y = X if C is None else np.asarray(C, dtype=float) @ X
    return np.moveaxis(Y, 0, -1), cond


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


def _horner(coefficients: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Polynomials (..., k) (highest power first) at the points s (N,): (..., N)."""
    out = np.zeros(coefficients.shape[:-1] + s.shape, dtype=complex)
    for k in range(coefficients.shape[-1]):
        out = out * s + coefficients[..., k, None]
    return out


def default_grid(eigenvalues: np.ndarray) -> tuple[float, float, int]:
    """A decade below the slowest mode to a decade above the fastest (|λ|, open and closed
    loop; zero and beyond 1e±290 left out), :data:`POINTS_PER_DECADE` a decade, at least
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


def _dense_candidates(grid: np.ndarray, eigenvalues: np.ndarray) -> np.ndarray:
    """The grid with points packed around each lightly damped mode (ω_d ± 6|σ|, within the
    grid's range): no resonance narrower than the grid's spacing is stepped over."""
    lo, hi = float(grid[0]), float(grid[-1])
    extra = []
    for lam in np.asarray(eigenvalues):
        if lam.imag > 0 and np.isfinite(lam):
            width = max(abs(lam.real), 1e-9 * lam.imag)
            pts = lam.imag + width * np.linspace(-6.0, 6.0, 97)
            extra.append(pts[(pts > lo) & (pts < hi)])
    return np.unique(np.concatenate([grid, *extra])) if extra else grid


def _zoom_max(f: Callable[[np.ndarray], np.ndarray], a: np.ndarray, b: np.ndarray,
              points: int = 65, rtol: float = 1e-10) -> tuple[np.ndarray, np.ndarray]:
    """The maxima of ``f`` in the brackets [a_k, b_k], all at once: each round evaluates
    ``points`` frequencies across every bracket and keeps the two intervals around the best
    (the bracket shrinks 32× a round; about 6 rounds from a grid's spacing to ``rtol``, where
    the peak's value is exact to ~1e-14: it is flat there).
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


def _local_maxima(v: np.ndarray) -> list[int]:
    """Indices of the interior local maxima of ``v`` that stand :data:`PROMINENCE` above the
    lower of the valleys on either side (up to a higher point or the end)."""
    out = []
    N = len(v)
    for k in np.flatnonzero((v[1:-1] > v[:-2]) & (v[1:-1] >= v[2:])) + 1:
        left = v[:k][::-1]
        stop = np.flatnonzero(left > v[k])
        left_min = left[: stop[0] if len(stop) else N].min()
        right = v[k + 1:]
        stop = np.flatnonzero(right > v[k])
        right_min = right[: stop[0] if len(stop) else N].min()
        if v[k] >= PROMINENCE * max(left_min, right_min):
            out.append(int(k))
    return out


#: The modal evaluator (for refining peaks only) is used while cond(V) stays below this.
MODAL_CONDITION = 1e6


def _modal_form(A: np.ndarray, B: np.ndarray, C: np.ndarray | None
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(λ, C V, V⁻¹ B) of A = V diag(λ) V⁻¹, or None when V is not well conditioned
    (cond V ≥ :data:`MODAL_CONDITION`: a defective or nearly defective A)."""
    try:
        lam, V = np.linalg.eig(A)
        if not np.linalg.cond(V) < MODAL_CONDITION:
            return None
        left = V if C is None else np.asarray(C, dtype=float) @ V          # (p, n)
        return lam, left, np.linalg.solve(V, B)                          # (n, m)
    except np.linalg.LinAlgError:
        return None


#: "not computed yet" for :func:`_evaluator`'s ``modal`` (None means "not usable").
_MODAL_UNSET = object()


def _evaluator(A: np.ndarray, B: np.ndarray, C: np.ndarray | None, modal: Any = _MODAL_UNSET
               ) -> Callable[[np.ndarray], np.ndarray]:
    """ω (any shape) → G(jω) (p, m, *shape), for searching maxima: from the eigenvectors once,
    G = (C V) diag(1/(jω − λ)) (V⁻¹ B), when V is well conditioned (no solve a point);
    otherwise :func:`frequency_response`.  The values reported are always recomputed by
    :func:`frequency_response` at the frequencies found."""
    if modal is _MODAL_UNSET:
        modal = _modal_form(A, B, C)
    if modal is None:
        def solved(w: np.ndarray) -> np.ndarray:
            w = np.asarray(w, dtype=float)
            G, _ = frequency_response(A, B, C, w.ravel(), condition=False)
            return G.reshape(G.shape[:2] + w.shape)
        return solved
    lam, left, right = modal
    residues = left[:, None, :] * right.T[None, :, :]                      # (p, m, n)

    def evaluate(w: np.ndarray) -> np.ndarray:
        w = np.asarray(w, dtype=float)
        d = 1.0 / (1j * w.reshape(-1)[:, None] - lam)                       # (N, n)
        return (residues @ d.T).reshape(residues.shape[:2] + w.shape)

    return evaluate


def _peaks(A: np.ndarray, B: np.ndarray, C: np.ndarray, grid: np.ndarray,
           eigenvalues: np.ndarray) -> list[tuple[int, int, float, float]]:
    """(i, j, ω, |G_ij|) of every resonance of C (sI − A)⁻¹ B within the grid's range."""
    dense = _dense_candidates(grid, eigenvalues)
    modal = _modal_form(A, B, C)                     # once: the search and the zoom share it
    evaluate = _evaluator(A, B, C, modal)
    mag = np.abs(evaluate(dense))
    row_max = np.nanmax(mag, axis=(1, 2)) if mag.size else np.zeros(0)
    found = []
    for i in range(mag.shape[0]):
        for j in range(mag.shape[1]):
            v = mag[i, j]
            if not np.all(np.isfinite(v)) or v.max() <= ZERO_CHANNEL * row_max[i]:
                continue
            for k in _local_maxima(v):
                found.append((i, j, dense[k - 1], dense[k + 1], dense[k]))
    if not found:
        return []
    idx = np.array([(i, j) for i, j, _, _, _ in found])
    a = np.array([lo for _, _, lo, _, _ in found])
    b = np.array([hi for _, _, _, hi, _ in found])
    centre = np.array([c for _, _, _, _, c in found])

    rows = np.arange(len(idx))[:, None]
    if modal is not None:                 # one channel a bracket: Σ_k r_k / (jω − λ_k)
        lam, left, right = modal
        residues = left[idx[:, 0]] * right[:, idx[:, 1]].T                 # (K, n)

        def mags(W: np.ndarray) -> np.ndarray:
            return np.abs((residues[:, None, :] / (1j * W[..., None] - lam)).sum(axis=-1))
    else:
        def mags(W: np.ndarray) -> np.ndarray:
            Gw = evaluate(W)                                               # (p, m, K, P)
            return np.abs(Gw[idx[:, 0, None], idx[:, 1, None], rows, np.arange(W.shape[1])])

    n = A.shape[0]
    if modal is None and len(idx) * 65 * n * n > _ZOOM_BUDGET:
        w_star = centre              # too many solves to refine: the dense grid's maxima
    else:
        w_star, _ = _zoom_max(mags, a, b)
    Gs, _ = frequency_response(A, B, C, w_star, condition=False)
    m_star = np.abs(Gs[idx[:, 0], idx[:, 1], np.arange(len(w_star))])
    return [(int(i), int(j), float(w), float(mv))
            for (i, j), w, mv in zip(idx, w_star, m_star)]


def orbit_peak(U: np.ndarray) -> np.ndarray:
    """The largest |Re(U e^{jθ})| over θ for complex vectors U (..., k): the semi-major axis of
    the ellipse they trace, √((|a|² + |b|²)/2 + |UᵀU|/2) with U = a + jb."""
    U = np.asarray(U)
    s = np.sum(np.abs(U) ** 2, axis=-1)
    q = np.abs(np.sum(U * U, axis=-1))
    return np.sqrt(np.maximum(0.5 * (s + q), 0.0))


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
    F = np.array([1.0, -1.0j])
    G_open, _ = frequency_response(A, B, None, speed, condition=False)      # (n, m, N)
    G_closed, _ = frequency_response(A + B @ K, B, None, speed, condition=False)
    scale = me * speed ** 2
    X_open = np.einsum("imk,m->ik", G_open, F) * scale
    X_closed = np.einsum("imk,m->ik", G_closed, F) * scale
    amp_open = np.abs(X_open[list(xy)])
    amp_closed = np.abs(X_closed[list(xy)])
    force = orbit_peak((K @ X_closed).T)
    return amp_open, amp_closed, force, X_closed


def _refined_max(f: Callable[[np.ndarray], np.ndarray], grid: np.ndarray,
                 eigenvalues: np.ndarray) -> tuple[float, float]:
    """The largest value of f (an array function of ω) over the grid's range: the best of the
    grid and the points packed around the modes, refined (:func:`_zoom_max`) between its
    neighbours."""
    dense = _dense_candidates(grid, eigenvalues)
    v = f(dense)
    k = int(np.nanargmax(v))
    if 0 < k < len(dense) - 1:
        w, fw = _zoom_max(lambda W: f(W.ravel()).reshape(W.shape),
                          np.array([dense[k - 1]]), np.array([dense[k + 1]]))
        if fw[0] >= v[k]:
            return float(w[0]), float(fw[0])
    return float(dense[k]), float(v[k])


# -- the stage -------------------------------------------------------------------------------

def _grid(settings: Any, eigenvalues: np.ndarray) -> tuple[np.ndarray, str]:
    if settings is not None:
        return np.geomspace(settings.start, settings.stop, settings.points), "model"
    lo, hi, points = default_grid(eigenvalues)
    return np.geomspace(lo, hi, points), "default"


def _with_points(grid: np.ndarray, extra: list[float]) -> np.ndarray:
    pts = np.array([w for w in extra if grid[0] < w < grid[-1]])
    return np.unique(np.concatenate([grid, pts])) if len(pts) else grid


def _cross_terms(ctx: Context, omega: np.ndarray, G: np.ndarray) -> CrossTerms | None:
    """Eq. 3.22–3.23 checked: φ₀ a multiple of 90°, a rotor, its outputs the states."""
    rotor = getattr(ctx.model, "rotor", None)
    d = ctx.system.damping
    if rotor is None or d is None or ctx.system.C is not None:
        return None
    phi = math.degrees(rotor.attitude_angle_rad) % 180.0
    near = min((0.0, 90.0, 180.0), key=lambda a: abs(phi - a))
    if abs(phi - near) > 1e-9 * 180.0:
        return None
    at90 = near == 90.0
    c_direct = d.crr if at90 else d.css
    scale = max(abs(d.cxx), abs(d.cyy), 1e-300)
    vanish = abs(d.cxy) <= 1e-12 * scale and abs(d.cyx) <= 1e-12 * scale
    k, M = rotor.spring_stiffness, rotor.mass
    s = 1j * omega
    reduced = 1.0 / (M * s * s + c_direct * s + k)                   # eq. 3.22/3.23 (N → m)
    T32 = G[2, 1]
    err = float(np.nanmax(np.abs(T32 - reduced)) / np.nanmax(np.abs(T32)))
    return CrossTerms(angle_deg=0.0 if not at90 else 90.0, equation="3.23" if at90 else "3.22",
                      direct="rr" if at90 else "ss", cxy=d.cxy, cyx=d.cyx, c_direct=c_direct,
                      vanish=vanish, reduced_error=err, film=rotor.film)


def channel_name(i: int, j: int, p: int, m: int) -> str:
    """T_ij as the thesis writes it (eq. 3.19), 1-based: ``T32``; ``T12,3`` beyond 9."""
    return f"T{i + 1}{j + 1}" if p < 10 and m < 10 else f"T{i + 1},{j + 1}"


def _channels(C: np.ndarray, numerators: np.ndarray, rotor_states: bool
              ) -> tuple[Channel, ...]:
    eq = {(0, 1): "3.20", (2, 1): "3.21"} if rotor_states else {}
    p, m, _ = numerators.shape
    return tuple(Channel(name=channel_name(i, j, p, m),
                         output=i, input=j, numerator=numerators[i, j],
                         equation=eq.get((i, j)))
                 for i in range(p) for j in range(m))


def _stable(eigenvalues: np.ndarray) -> bool:
    return bool(np.all(np.asarray(eigenvalues).real < 0))


def freq(ctx: Context) -> Freq:
    """FREQ (:func:`_freq`); arithmetic that cannot be done in doubles (a system at the edge
    of the floats) stops the run with a :class:`StageError` naming it, never a traceback."""
    try:
        return _freq(ctx)
    except (ValueError, ZeroDivisionError, OverflowError, FloatingPointError) as e:
        raise StageError(f"the frequency response cannot be computed in double precision "
                         f"({type(e).__name__}: {e})") from None


def _freq(ctx: Context) -> Freq:
    """FREQ: G(jω) open and closed loop on a log grid, T_ij, Δ(s), the resonances and, for a
    rotor with ``unbalance``, the unbalance response (eq. 3.17–3.23, §3.2.1).

    The grid is the model's ``freq = { from, to, points }`` or, by default, a decade below the
    slowest to a decade above the fastest mode of either loop (:func:`default_grid`), with each
    resonance's peak frequency added so that the curves pass through their peaks.
    """
    system = ctx.system
    A, B = system.A, system.B
    K = ctx.get(Gain).K
    Acl = A + B @ K
    n, m = B.shape
    C = system.C if system.C is not None else np.eye(n)
    warnings: list[str] = []
    with np.errstate(all="ignore"):
        eig_open = np.linalg.eigvals(A)
        eig_closed = np.linalg.eigvals(Acl)
    if not (np.all(np.isfinite(eig_open)) and np.all(np.isfinite(eig_closed))):
        raise StageError("A or A + B K is not finite: no frequency response")
    modes = np.concatenate([eig_open, eig_closed])
    settings = getattr(ctx.model, "freq", None)
    grid, kind = _grid(settings, modes)
    rotor_states = system.C is None and system.damping is not None
    out_labels = tuple(system.state_labels) if system.C is None else tuple(
        f"y{i + 1}" for i in range(C.shape[0]))
    out_units = tuple(system.state_units) if system.C is None else ("",) * C.shape[0]
    in_labels = ("U_x", "U_y") if system.damping is not None and m == 2 else tuple(
        f"u{j + 1}" for j in range(m))
    names = [[channel_name(i, j, C.shape[0], m) for j in range(m)] for i in range(C.shape[0])]

    peaks_open = _peaks(A, B, C, grid, eig_open)
    peaks_closed = _peaks(Acl, B, C, grid, eig_closed)
    if kind == "default":          # the curves pass through every peak (and its half-power)
        extra = [w for _, _, w, _ in peaks_open + peaks_closed]
        for lam in modes:
            if lam.imag > 0:
                extra += [lam.imag - abs(lam.real), lam.imag + abs(lam.real)]
        grid = _with_points(grid, extra)
    G_open, cond_open = frequency_response(A, B, C, grid)
    G_closed, cond_closed = frequency_response(Acl, B, C, grid)

    poly_open = np.real_if_close(np.poly(eig_open), tol=1e6).real
    poly_closed = np.real_if_close(np.poly(eig_closed), tol=1e6).real
    num_open = transfer_numerators(A, B, C, poly_open)
    num_closed = transfer_numerators(Acl, B, C, poly_closed)
    s = 1j * grid
    with np.errstate(all="ignore"), _warnings.catch_warnings():
        _warnings.simplefilter("ignore", RuntimeWarning)        # all-NaN columns (singular ω)
        rebuilt = _horner(num_open, s) / np.polyval(poly_open, s)
        G_scale = np.nanmax(np.abs(G_open), axis=(0, 1))
        poly_err = float(np.nanmax(np.abs(rebuilt - G_open) / G_scale)) if G_open.size else 0.0
    if not poly_err <= 1e-6:
        warnings.append(f"FREQ: the coefficients of T_ij = N_ij/Δ reproduce G(jω) only to "
                        f"{poly_err:.1e} (relative): polynomial forms of {n} states lose "
                        f"digits; the frequency response is from the state-space solve")

    at = np.array([w for _, _, w, _ in peaks_open])
    G_at = frequency_response(Acl, B, C, at, condition=False)[0] if len(at) else None
    peaks = tuple(Peak(channel=names[i][j], output=i, input=j, omega=w, magnitude_open=mv,
                       magnitude_closed=float(np.abs(G_at[i, j, k])))
                  for k, (i, j, w, mv) in enumerate(peaks_open))
    closed_peaks = tuple(Peak(channel=names[i][j], output=i, input=j, omega=w,
                              magnitude_open=mv, magnitude_closed=mv)
                         for i, j, w, mv in peaks_closed)
    for label, cond in (("A", cond_open), ("A + B K", cond_closed)):
        worst = float(np.max(cond)) if len(cond) else 1.0
        if not worst <= COND_WARNING:
            at = float(grid[int(np.argmax(cond))])
            singular = not worst * np.finfo(float).eps < 1.0
            digits = 0 if singular else int(math.floor(-math.log10(worst * np.finfo(float).eps)))
            warnings.append(f"FREQ: jωI − ({label}) is ill-conditioned at ω = {at:.6g} rad/s "
                            f"(condition {worst:.1e}): " + (
                                "singular — a pole on the imaginary axis; G is not finite "
                                "there (NaN, null in the JSON)" if singular else
                                f"G there has about {digits} correct digits"))
    if kind == "model":
        for p in peaks:
            k = np.searchsorted(grid, p.omega)
            best = float(np.max(np.abs(G_open[p.output, p.input, max(0, k - 1):k + 1])))
            if best > 0 and 20 * math.log10(p.magnitude_open / best) > 1.0:
                warnings.append(f"FREQ: the grid steps over the resonance of {p.channel} at "
                                f"{p.omega:.6g} rad/s: the curve misses its peak by "
                                f"{20 * math.log10(p.magnitude_open / best):.1f} dB (the "
                                f"peak in PEAKS is refined; give more points)")
                break
    notes: list[str] = []
    if "OBS" in ctx:
        notes.append("with the observer the closed loop from v to y is the same "
                     "C(sI − A − BK)⁻¹B: the estimation error is not excited by v (the "
                     "separation of §2.1), so its poles do not appear here")
    if not _stable(eig_open):
        notes.append("the open loop is not asymptotically stable: its G(jω) is not a "
                     "steady-state response (the closed loop's is what the loop delivers)")
        if getattr(ctx.model, "unbalance", None) is not None:
            warnings.append("FREQ: the open loop is not asymptotically stable: it has no "
                            "steady unbalance orbit (amplitude_open is G(jΩ)'s, not a "
                            "response)")
    if not _stable(eig_closed):
        warnings.append("FREQ: the closed loop is not asymptotically stable: its G(jω) is "
                        "not a steady-state response")

    unb = None
    ub = getattr(ctx.model, "unbalance", None)
    if ub is not None and system.damping is not None and system.scaling is not None:
        warnings.append("FREQ: the unbalance response is given in the physical states "
                        "(m, N): with states = \"nondimensional\" it is not computed; run the "
                        "model with states = \"physical\" for it")
    elif ub is not None and system.damping is not None:
        speeds = grid if ub.speeds is None else np.geomspace(ub.speeds.start, ub.speeds.stop,
                                                             ub.speeds.points)
        xy = (system.state_labels.index("x"), system.state_labels.index("y"))
        me = ub.mass_eccentricity
        amp_o, amp_c, force, _ = unbalance_response(A, B, K, me, speeds, xy)

        ev = {"open": _evaluator(A, B, None), "closed": _evaluator(Acl, B, None)}
        F = np.array([1.0, -1.0j])

        def phasors(which: str, w: np.ndarray) -> np.ndarray:
            G = ev[which](w)                                             # (n, 2, *shape)
            return (G[:, 0] + G[:, 1] * F[1]) * (me * w ** 2)

        def amp(which: str, d: int) -> Callable[[np.ndarray], np.ndarray]:
            return lambda w: np.abs(phasors(which, w)[xy[d]])

        def force_at(w: np.ndarray) -> np.ndarray:
            X = phasors("closed", w)                                     # (n, *shape)
            return orbit_peak(np.moveaxis(np.tensordot(K, X, axes=(1, 0)), 0, -1))

        def exact(w: float) -> tuple[np.ndarray, np.ndarray, float]:
            o, c, fo, _ = unbalance_response(A, B, K, me, np.array([w]), xy)
            return o[:, 0], c[:, 0], float(fo[0])

        po = [_refined_max(amp("open", d), speeds, eig_open)[0] for d in (0, 1)]
        pc = [_refined_max(amp("closed", d), speeds, eig_closed)[0] for d in (0, 1)]
        fw = _refined_max(force_at, speeds, np.concatenate([eig_open, eig_closed]))[0]
        at_open = [exact(w) for w in po]                 # at the open loop's peaks
        at_peak = tuple(float(at_open[d][1][d]) for d in (0, 1))
        po = [(w, float(at_open[d][0][d])) for d, w in enumerate(po)]
        pc = [(w, float(exact(w)[1][d])) for d, w in enumerate(pc)]
        fpk = exact(fw)[2]
        unb = Unbalance(mass_eccentricity=me, speed=speeds, amplitude_open=amp_o,
                        amplitude_closed=amp_c, force=force,
                        peak_open=(po[0][1], po[1][1]), peak_open_speed=(po[0][0], po[1][0]),
                        peak_closed=(pc[0][1], pc[1][1]),
                        peak_closed_speed=(pc[0][0], pc[1][0]),
                        force_peak=fpk, force_peak_speed=fw, closed_at_open_peak=at_peak,
                        open_loop_stable=_stable(eig_open),
                        closed_loop_stable=_stable(eig_closed))
    return Freq(omega=grid, output_labels=out_labels, input_labels=in_labels,
                output_units=out_units, input_units=tuple(system.input_units),
                C=C, open_loop=G_open, closed_loop=G_closed,
                characteristic_polynomial=poly_open, closed_polynomial=poly_closed,
                channels=_channels(C, num_open, rotor_states),
                closed_channels=_channels(C, num_closed, rotor_states),
                peaks=peaks, closed_peaks=closed_peaks,
                condition_open=float(np.max(cond_open)),
                condition_closed=float(np.max(cond_closed)),
                condition_omega=(float(grid[int(np.argmax(cond_open))]),
                                 float(grid[int(np.argmax(cond_closed))])),
                polynomial_error=poly_err, grid=kind,
                cross_terms=_cross_terms(ctx, grid, G_open), unbalance=unb,
                warnings=tuple(warnings), notes=tuple(notes))
