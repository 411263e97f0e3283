"""Exact propagation of a linear time-invariant system (RUN1, RUN2).

THESIS1 integrated ẋ = A x with IMSL's Runge–Kutta DVERK.  The system is linear and time-
invariant, so its solution at the sample times is exactly x_k = Φ^k x_0 with Φ = e^{A·dt}.
thesis1 computes Φ once (:func:`expm`) and the powers Φ, Φ², …, Φ^b by successive products, then
fills the samples b at a time from the last one (b ≈ √steps, at least 64): 5001 samples take about
140 small products.  (Filling them by doubling, Φ^{2k} = (Φ^k)², takes 13 but amplifies rounding
with the conditioning of Φ: on an ill-conditioned but stable closed loop it made up overflows.)
A constant input (a reference step) is folded in by augmenting the state with a constant 1.

When e^{A dt} is ill-conditioned (:func:`expm_condition` above :data:`SCHUR_CONDITION`: a
non-normal A with large entries, the eigenvectors of a big gain), an error of κ_exp·ε in Φ is
amplified along the trace — 5–50 % of its peak on direct's Model III loop, different on every
OpenBLAS kernel.  The samples are then computed in the Schur basis, A = Q T Q^H (Q unitary,
T triangular): y_k = F^k y_0 with F = e^{T dt} (its diagonal e^{t_ii dt} exact), x_k = Q y_k,
so that the computed propagator has the exact eigenvalues of a nearby A.  Its error is then
estimated by propagating A + E the same way for two random E of norm n·u‖A‖ (u = 2^-53, the size
of the Schur form's backward error): twice the larger change is :attr:`Trajectory.accuracy` (on
that loop about 6e-4 of the peak, against a true 1.2e-5 – 2.5e-5 from a 50-digit reference, on
every OpenBLAS kernel tried).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Trajectory", "propagate", "expm", "expm_condition", "OVERFLOW_LIMIT",
           "SCHUR_CONDITION"]

#: A response that grows past this many times its own scale (the larger of ‖x0‖ and the
#: steady state of a reference step) is taken as overflowing (diverging) ...
OVERFLOW_LIMIT = 1e100
#: ... and, whatever the scale, past this absolute size (the doubling products stay finite).
ABSOLUTE_LIMIT = 1e300
#: Above this condition number of e^(A dt) (:func:`expm_condition`; κ_exp·ε ≈ 1e-11) the samples
#: are computed in the Schur basis and their accuracy is estimated (:attr:`Trajectory.accuracy`).
SCHUR_CONDITION = 1e5

# Higham (2005), "The scaling and squaring method for the matrix exponential revisited":
# the [13/13] Padé coefficients and the 1-norm up to which they are accurate to unit roundoff.
_PADE13 = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
           129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
           40840800.0, 960960.0, 16380.0, 182.0, 1.0)
_THETA13 = 5.371920351148152


def _norm1(A: np.ndarray) -> float:
    return float(np.abs(A).sum(axis=0).max()) if A.size else 0.0


def expm(A: np.ndarray) -> np.ndarray:
    """e^A (A real or complex) by scaling and squaring with the [13/13] Padé approximant.

    Higham (2005), with the scaling of Al-Mohy & Higham (2009, Alg. 5.1): the number of
    squarings s comes from ‖A^k‖^{1/k} rather than ‖A‖ — so a non-normal A such as the rotor's
    (entries 2·10⁴ beside 1) is not over-scaled — plus the ℓ correction that keeps the Padé
    error at unit roundoff.  ``scipy.linalg.expm`` uses the same algorithm; this numpy-only
    version spares the batch mode importing scipy.linalg (a quarter of a second).  Tests
    compare the two.
    """
    A = np.asarray(A)
    A = A.astype(complex if np.iscomplexobj(A) else float)
    n = A.shape[0]
    if n == 0:
        return np.zeros((0, 0), dtype=A.dtype)
    if not np.all(np.isfinite(A)):
        return np.full((n, n), np.nan, dtype=A.dtype)
    eye = np.eye(n)
    if not A.any():
        return eye
    A2 = A @ A
    A4 = A2 @ A2
    A6 = A4 @ A2
    d6 = _norm1(A6) ** (1 / 6)
    d8 = _norm1(A4 @ A4) ** (1 / 8)
    d10 = _norm1(A4 @ A6) ** (1 / 10)
    eta = min(max(d6, d8), max(d8, d10))
    if not np.isfinite(eta):         # the powers overflow: scale by the norm itself
        eta = _norm1(A)
    s = max(0, int(np.ceil(np.log2(eta / _THETA13)))) if eta > 0 else 0
    s += _ell(A * 2.0 ** -s)
    if s:
        A = A * 2.0 ** -s
        A2 = A @ A
        A4 = A2 @ A2
        A6 = A4 @ A2
    b = _PADE13
    U = A @ (A6 @ (b[13] * A6 + b[11] * A4 + b[9] * A2)
             + b[7] * A6 + b[5] * A4 + b[3] * A2 + b[1] * eye)
    V = A6 @ (b[12] * A6 + b[10] * A4 + b[8] * A2) + b[6] * A6 + b[4] * A4 + b[2] * A2 \
        + b[0] * eye
    R = np.linalg.solve(V - U, V + U)
    for _ in range(s):
        R = R @ R
    return R


# |c_27| of the [13/13] Padé error e^x − r(x) = c_27 x^27 + …: (13!)² / (26! 27!).
_C27 = 8.829961602018678e-36


_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1, _MIX2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)


def probe(n: int, k: int) -> np.ndarray:
    """The ``k``-th fixed pseudo-random n × n direction: entries uniform in [−1, 1) from
    SplitMix64 (Steele, Lea & Flood, OOPSLA 2014) of each entry's index — scrambled enough that
    it is special to no matrix a model makes, as a seeded generator's draw is, at the cost of a
    few integer operations per entry."""
    z = (np.arange(n * n, dtype=np.uint64) + np.uint64(k * n * n + 1)) * _GOLDEN
    z = (z ^ (z >> np.uint64(30))) * _MIX1
    z = (z ^ (z >> np.uint64(27))) * _MIX2
    z ^= z >> np.uint64(31)
    return ((z >> np.uint64(11)).astype(float) * 2.0 ** -52 - 1.0).reshape(n, n)


def expm_condition(X: np.ndarray, samples: int = 3, seed: int = 0) -> float:
    """An estimate of the relative condition number of the exponential at X,
    κ_exp(X) = ‖L(X)‖ ‖X‖ / ‖e^X‖ with L the Fréchet derivative (Higham, *Functions of
    Matrices*, 2008, §3.1, §10.6), from L(X, E) = the upper-right block of
    exp([[X, E], [0, X]]) for a few random unit directions E (a lower bound, usually within a
    small factor).  e^X is then computed with a relative error of about κ_exp·ε.

    The directions are fixed pseudo-random matrices (:func:`probe`, ``seed`` picking the
    set), as a seeded generator's would be: the same X gives the same estimate on every run,
    and no generator module is loaded for it."""
    X = np.asarray(X, dtype=float)
    n = X.shape[0]
    if n == 0:
        return 0.0
    norm_X = float(np.linalg.norm(X))
    best = 0.0
    with np.errstate(all="ignore"):
        for k in range(samples):
            E = probe(n, seed * samples + k)
            E /= np.linalg.norm(E)
            M = np.zeros((2 * n, 2 * n))
            M[:n, :n] = X
            M[n:, n:] = X
            M[:n, n:] = E
            F = expm(M)
            scale = float(np.linalg.norm(F[:n, :n]))
            if not (np.isfinite(scale) and scale > 0):
                return float("inf")
            best = max(best, float(np.linalg.norm(F[:n, n:])) * norm_X / scale)
    return best


def _ell(A: np.ndarray) -> int:
    """Extra squarings needed so that |c_27| ‖|A|^27‖ / ‖A‖ stays below unit roundoff."""
    norm = _norm1(A)
    if norm == 0.0:
        return 0
    P = np.abs(A)
    Q = P.copy()                     # |A|^27 = |A| · (|A|^2)^13, by squaring
    P2 = P @ P
    e = 13
    while e:
        if e & 1:
            Q = Q @ P2
        e >>= 1
        if e:
            P2 = P2 @ P2
    alpha = _C27 * _norm1(Q) / norm
    if not np.isfinite(alpha) or alpha <= 0:
        return 0
    return max(0, int(np.ceil(np.log2(alpha / 2.0 ** -53) / 26)))


@dataclass(frozen=True)
class Trajectory:
    """Samples t_k = k·dt and states x(t_k), one row per sample.

    ``overflow_at`` is the first sample time at which the response grew past
    :data:`OVERFLOW_LIMIT` times its scale (the trajectory stops before it), or None.
    ``condition`` is the estimated condition number of e^(A dt) (:func:`expm_condition`; 0 when
    not computed); above :data:`SCHUR_CONDITION` the samples come from the Schur basis and
    ``accuracy`` is their estimated error, max |Δx| / max |x| over the samples (None otherwise:
    the error is then about κ_exp·ε per step, below 1e-9 of the peak).
    """

    t: np.ndarray
    x: np.ndarray
    overflow_at: float | None = None
    condition: float = 0.0
    accuracy: float | None = None


def _growth_limit(A: np.ndarray, x0: np.ndarray, forcing) -> float:
    """:data:`OVERFLOW_LIMIT` times the response's own scale — max(‖x0‖∞, ‖x∞‖∞) with x∞ = −A⁻¹ f
    the steady state of a constant forcing — capped at :data:`ABSOLUTE_LIMIT`; overflow is
    judged relative to where the response starts and settles, not on a fixed size."""
    scale = float(np.max(np.abs(x0))) if x0.size else 0.0
    if forcing is not None and np.any(forcing):
        with np.errstate(all="ignore"):
            try:
                steady = np.linalg.solve(A, -np.asarray(forcing, dtype=float))
                scale = max(scale, float(np.max(np.abs(steady))))
            except np.linalg.LinAlgError:
                scale = max(scale, float(np.max(np.abs(forcing))))
    if not (np.isfinite(scale) and scale > 0):
        scale = 1.0
    return min(ABSOLUTE_LIMIT, OVERFLOW_LIMIT * max(scale, 1.0))


#: How many perturbed propagations estimate the accuracy in the Schur basis.
_ACCURACY_SAMPLES = 2

#: How many blocks of samples are propagated between two growth checks.
_CHECK_BLOCKS = 8


def _samples(Phi: np.ndarray, z0: np.ndarray, steps: int, limit: float, to_x=None):
    """z_k = Φ^k z_0 for k = 0 … steps, stopped before the first sample whose state
    (``to_x`` of the rows, the rows themselves by default) is not finite or exceeds ``limit``.
    Returns the samples and the index of that sample (None: none)."""
    size = Phi.shape[0]
    out = np.empty((steps + 1, size), dtype=Phi.dtype)
    out[0] = z0
    # Blocks of b samples from one stack [Φ; Φ²; …; Φ^b] built by successive products (as
    # stable as stepping x_{k+1} = Φ x_k: the error grows linearly, where repeated squaring
    # Φ^{2k} = (Φ^k)² amplifies it with the conditioning of Φ and can fabricate an overflow
    # on a stable but ill-conditioned closed loop); about √steps Python-level products.
    b = max(1, min(steps, max(64, int(np.sqrt(steps)))))
    stack = np.empty((b, size, size), dtype=Phi.dtype)
    P = Phi
    for j in range(b):
        stack[j] = P
        P = P @ Phi
    stack = stack.reshape(b * size, size)
    flat = out.reshape(-1)                    # a view: block k is written in place
    known = 1                                 # samples 0 … known−1 are filled
    checked = 1                               # … and 0 … checked−1 are within the limit
    every = _CHECK_BLOCKS * b
    stop = None
    with np.errstate(over="ignore", invalid="ignore"):
        while known <= steps:
            count = min(b, steps + 1 - known)
            np.matmul(stack[:count * size], out[known - 1],
                      out=flat[known * size:(known + count) * size])
            known += count
            # The growth check runs on every few blocks at once: a sample past the limit
            # seeds only samples after it, which are dropped with it.
            if known - checked >= every or known > steps:
                seg = out[checked:known] if to_x is None else to_x(out[checked:known])
                bad = ~np.all(np.isfinite(seg) & (np.abs(seg) <= limit), axis=1)
                if bad.any():
                    known = checked + int(np.argmax(bad))
                    stop = known
                    break
                checked = known
    return out[:known], stop


def _schur_samples(M: np.ndarray, z0: np.ndarray, dt: float, steps: int, limit: float):
    """:func:`_samples` in the Schur basis M = Q T Q^H: y_k = e^{T dt k} Q^H z_0, x_k = Q y_k
    (real part), with the diagonal of e^{T dt} set to the exact e^{t_ii dt}."""
    from scipy.linalg import schur

    T, Q = schur(M, output="complex")
    F = expm(T * dt)
    F[np.diag_indices_from(F)] = np.exp(np.diag(T) * dt)
    re, im = np.ascontiguousarray(Q.real.T), np.ascontiguousarray(Q.imag.T)

    def to_x(y):
        return y.real @ re - y.imag @ im

    y, stop = _samples(F, Q.conj().T @ z0, steps, limit, to_x)
    return to_x(y), stop


def _schur_or_none(M, z0, dt, steps, limit):
    """:func:`_schur_samples`, or None when LAPACK cannot take M (entries so large that the
    Schur form overflows)."""
    try:
        with np.errstate(all="ignore"):
            return _schur_samples(M, z0, dt, steps, limit)
    except (ValueError, np.linalg.LinAlgError):
        return None


def propagate(A: np.ndarray, x0, dt: float, steps: int, forcing=None) -> Trajectory:
    """x(k·dt) for k = 0 … steps of ẋ = A x + f, exactly, with f a constant vector (or None).

    Parameters
    ----------
    A : (n, n) array
    x0 : (n,) initial state
    dt : sample interval, > 0
    steps : number of intervals, ≥ 1
    forcing : (n,) constant term f (e.g. B k_r r for a reference step), optional

    Returns
    -------
    Trajectory
        With the condition number of e^(M dt) (M: A augmented by the forcing) and, above
        :data:`SCHUR_CONDITION`, the estimated accuracy of the samples.
    """
    A = np.asarray(A, dtype=float)
    x0 = np.asarray(x0, dtype=float)
    n = A.shape[0]
    if forcing is not None and np.any(forcing):
        M = np.zeros((n + 1, n + 1))
        M[:n, :n] = A
        M[:n, n] = np.asarray(forcing, dtype=float)
        z0 = np.append(x0, 1.0)
    else:
        M, z0 = A, x0
    limit = _growth_limit(A, x0, forcing)
    # κ_exp from one direction (a lower bound within a small factor), from three only when it
    # comes near the Schur threshold: the ordinary loop pays for one 2n × 2n exponential.
    condition = expm_condition(M * dt, samples=1) if M.size else 0.0
    if condition > SCHUR_CONDITION / 100:
        condition = expm_condition(M * dt)
    accuracy = None
    schur = None
    if condition > SCHUR_CONDITION and np.all(np.isfinite(M)):
        schur = _schur_or_none(M, z0, dt, steps, limit)
    if schur is not None:
        out, stop = schur
        # Schur's backward error is of size n·u‖M‖ (u = 2^-53; normwise: it reaches the zeros
        # of M as well): propagate M + E for two such E the same way; twice the larger change
        # estimates the error (on direct's Model III loops it bounds the error against a
        # 50-digit reference by a factor 3–30 on every OpenBLAS kernel tried).
        rng = np.random.default_rng(0)
        with np.errstate(all="ignore"):
            peak = float(np.abs(out[:, :n]).max()) if len(out) else 0.0
            size = len(M) * 2.0 ** -53 * float(np.linalg.norm(M))
        change = 0.0 if np.isfinite(size) else float("inf")
        for _ in range(_ACCURACY_SAMPLES if np.isfinite(size) else 0):
            E = rng.standard_normal(M.shape)
            E *= size / np.linalg.norm(E)
            other = _schur_or_none(M + E, z0, dt, steps, limit)
            if other is None:
                change = float("inf")
                break
            k = min(len(out), len(other[0]))
            if k:
                with np.errstate(all="ignore"):
                    diff = float(np.abs(out[:k, :n] - other[0][:k, :n]).max())
                change = max(change, diff) if np.isfinite(diff) else float("inf")
        accuracy = 2.0 * change / peak if peak > 0 and np.isfinite(peak) else float("inf")
        if not np.isfinite(accuracy):
            accuracy = float("inf")
    else:
        out, stop = _samples(expm(M * dt), z0, steps, limit)
    known = len(out)
    return Trajectory(t=np.arange(known) * dt, x=out[:, :n],
                      overflow_at=None if stop is None else stop * dt,
                      condition=condition, accuracy=accuracy)
