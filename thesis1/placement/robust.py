"""Robust pole placement (Kautsky–Nichols–Van Dooren / Tits–Yang), by scipy.

Not in the thesis: the method users would pick today.  ``scipy.signal.place_poles`` returns
the gain of u = −K_s x (closed loop A − B K_s); in the thesis's sign u = K x + v, K = −K_s.
For m > 1 the Tits–Yang iteration uses the freedom of the multi-input case to make the
eigenvectors of A + B K as well conditioned as it can (it maximises |det V|).
"""

from __future__ import annotations

import warnings

import numpy as np

from .errors import PlacementError

__all__ = ["robust_gain", "iteration_budget"]

#: Up to this many states Tits–Yang gets scipy's 30 iterations; beyond, about 10 s worth
#: (:func:`iteration_budget`; one iteration measured at 2.2 s for n = 32 and 15 s for n = 64 on
#: 2 cores, benchmarks/RESULTS.md).
FULL_BUDGET_STATES = 24
SECONDS_PER_ITERATION_AT_32 = 2.2
TIME_BUDGET = 10.0


def iteration_budget(n: int, maxiter: int = 30) -> int:
    """The iterations Tits–Yang is given for n states: ``maxiter`` up to
    :data:`FULL_BUDGET_STATES`, then as many as fit in about :data:`TIME_BUDGET` seconds (at
    least 1).  Every iteration places the poles exactly; the iterations only improve the
    conditioning of the eigenvectors (det V), so the bound costs robustness, not accuracy."""
    if n <= FULL_BUDGET_STATES:
        return maxiter
    per_iteration = SECONDS_PER_ITERATION_AT_32 * (n / 32) ** 2.8
    return max(1, min(maxiter, int(TIME_BUDGET / per_iteration)))


def robust_gain(A, B, poles, method: str = "YT", maxiter: int = 30,
                rtol: float = 1e-3) -> tuple[np.ndarray, tuple[str, ...]]:
    """K of u = K x by ``scipy.signal.place_poles`` (default Tits–Yang), and notes.

    Parameters
    ----------
    A : (n, n) array
    B : (n, m) array
    poles : n desired poles; none repeated more often than rank B
    method : {"YT", "KNV0"}
    maxiter, rtol : passed to place_poles

    Returns
    -------
    K : (m, n) array, K = −place_poles(...).gain_matrix
    notes : the iterations scipy needed, and whether it converged

    Raises
    ------
    PlacementError
        With scipy's reason (e.g. a pole repeated more than rank B times).
    """
    from scipy.signal import place_poles

    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    notes = []
    budget = iteration_budget(A.shape[0], maxiter)
    if budget < maxiter and B.shape[1] > 1:
        notes.append(f"Tits–Yang given {budget} of {maxiter} iterations for n = {A.shape[0]} "
                     f"states (time bound); the poles are placed, the eigenvector conditioning "
                     f"is less optimised")
    maxiter = budget
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = place_poles(A, B, np.asarray(poles, dtype=complex), method=method,
                                 rtol=rtol, maxiter=maxiter)
        except (ValueError, np.linalg.LinAlgError) as e:
            message = " ".join(str(e).split())
            raise PlacementError(f"robust: scipy.signal.place_poles: {message}") from None
    for w in caught:
        notes.append("scipy: " + " ".join(str(w.message).split()))
    if B.shape[1] > 1 and not caught:
        notes.append(f"{method} converged after {result.nb_iter} iteration(s)")
    return -np.asarray(result.gain_matrix, dtype=float), tuple(notes)
