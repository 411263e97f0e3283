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

__all__ = ["robust_gain"]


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
