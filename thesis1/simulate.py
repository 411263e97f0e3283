"""Exact propagation of a linear time-invariant system (RUN1, RUN2).

THESIS1 integrated ẋ = A x with IMSL's Runge–Kutta DVERK.  The system is linear and time-
invariant, so its solution at the sample times is exactly x_{k+1} = Φ x_k + Γ with
Φ = e^{A·dt}; thesis1 computes Φ once (scipy's expm) and applies it in blocks of precomputed
powers Φ⁰ … Φ^{b−1}, which keeps the loop in numpy.  A constant input (a reference step) is
folded in by augmenting the state with a constant 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

__all__ = ["Trajectory", "propagate", "OVERFLOW_LIMIT"]

#: A state larger than this is taken as an overflowing (diverging) response.
OVERFLOW_LIMIT = 1e100
_BLOCK = 64


@dataclass(frozen=True)
class Trajectory:
    """Samples t_k = k·dt and states x(t_k), one row per sample.

    ``overflow_at`` is the first sample time at which the response passed
    :data:`OVERFLOW_LIMIT` (the trajectory stops before it), or None.
    """

    t: np.ndarray
    x: np.ndarray
    overflow_at: float | None = None


def propagate(A: np.ndarray, x0, dt: float, steps: int, forcing=None) -> Trajectory:
    """x(k·dt) for k = 0 … steps of ẋ = A x + f, exactly, with f a constant vector (or None).

    Parameters
    ----------
    A : (n, n) array
    x0 : (n,) initial state
    dt : sample interval, > 0
    steps : number of intervals, ≥ 1
    forcing : (n,) constant term f (e.g. B k_r r for a reference step), optional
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
    Phi = expm(M * dt)
    size = M.shape[0]
    b = min(_BLOCK, steps + 1)
    powers = np.empty((b, size, size))
    powers[0] = np.eye(size)
    for i in range(1, b):
        powers[i] = Phi @ powers[i - 1]
    out = np.empty((steps + 1, size))
    z = z0
    k = 0
    overflow_at = None
    with np.errstate(over="ignore", invalid="ignore"):
        while k <= steps:
            count = min(b, steps + 1 - k)
            block = powers[:count] @ z
            bad = ~np.all(np.isfinite(block) & (np.abs(block) <= OVERFLOW_LIMIT), axis=1)
            if bad.any():
                first = int(np.argmax(bad))
                out[k:k + first] = block[:first]
                overflow_at = (k + first) * dt
                k += first
                break
            out[k:k + count] = block
            z = Phi @ block[-1]
            k += count
    t = np.arange(k if overflow_at is not None else steps + 1) * dt
    return Trajectory(t=t, x=out[: len(t), :n], overflow_at=overflow_at)
