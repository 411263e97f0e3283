"""Robust pole placement (Kautsky–Nichols–Van Dooren / Tits–Yang), by scipy.

Not in the thesis: the method users would pick today.  ``scipy.signal.place_poles`` returns
the gain of u = −K_s x (closed loop A − B K_s); in the thesis's sign u = K x + v, K = −K_s.
For m > 1 the Tits–Yang iteration uses the freedom of the multi-input case to make the
eigenvectors of A + B K as well conditioned as it can (it maximises |det V|).

**Its time bound is measured, not assumed.**  The BLAS runs on one thread (the matrices of a
problem of at most :data:`~thesis1.model.schema.ROBUST_MAX_STATES` states are small: on 2
cores OpenBLAS's threads made one iteration at n = 64 take 4.1 s instead of 0.40 s,
benchmarks/RESULTS.md).  One Tits–Yang iteration is timed on the problem itself, then the
iterations that fit in :data:`TIME_BUDGET` seconds are run (at most ``maxiter``).  Fewer
iterations leave det V less optimised; whether the poles are placed, and to how many digits,
is COE's to say (these notes never claim it).  ``should_stop`` (or :func:`stop_when`) is
checked between the timed iteration and the rest, so a caller can give up a long placement.
"""

from __future__ import annotations

import contextlib
import contextvars
import time
import warnings
from typing import Callable, Iterator

import numpy as np

from .errors import PlacementError

__all__ = ["robust_gain", "iteration_count", "stop_when", "PlacementStopped", "TIME_BUDGET",
           "SINGLE_THREAD_STATES"]

#: Seconds of Tits–Yang iterations a placement is given (beyond the first, timed one).
TIME_BUDGET = 10.0
#: Up to this many states the BLAS is held to one thread while robust runs (every problem
#: robust accepts: measured, threads only slow these sizes down).
SINGLE_THREAD_STATES = 128

_should_stop: contextvars.ContextVar[Callable[[], bool] | None] = \
    contextvars.ContextVar("thesis1_robust_should_stop", default=None)


class PlacementStopped(PlacementError):
    """The caller's ``should_stop`` said to give up (between iterations)."""


@contextlib.contextmanager
def stop_when(should_stop: Callable[[], bool] | None) -> Iterator[None]:
    """Within the block, robust placements (in this thread or task) check ``should_stop()``
    between iterations and raise :class:`PlacementStopped` when it returns True — the hook
    for a caller that runs the stages in a worker (the app) and wants to give up."""
    token = _should_stop.set(should_stop)
    try:
        yield
    finally:
        _should_stop.reset(token)


def iteration_count(seconds_per_iteration: float, budget: float = TIME_BUDGET,
                    maxiter: int = 30) -> int:
    """How many Tits–Yang iterations fit in ``budget`` seconds at the measured
    ``seconds_per_iteration`` (at least 1, at most ``maxiter``)."""
    if seconds_per_iteration <= 0:
        return maxiter
    return max(1, min(maxiter, int(budget / seconds_per_iteration)))


_controller = None


@contextlib.contextmanager
def _blas_threads(n: int) -> Iterator[None]:
    """One BLAS thread for a problem of at most :data:`SINGLE_THREAD_STATES` states.

    The libraries are found once per process (threadpoolctl's search reads /proc's maps: 4 ms
    a call, more than scipy's own placement of a 30-state single-input system); scipy.signal
    is imported first, so that its BLAS is among them."""
    global _controller
    if n > SINGLE_THREAD_STATES:
        yield
        return
    if _controller is None:
        import scipy.signal  # noqa: F401
        from threadpoolctl import ThreadpoolController

        _controller = ThreadpoolController()
    with _controller.limit(limits=1, user_api="blas"):
        yield


def _place(A, B, poles, method, rtol, maxiter):
    from scipy.signal import place_poles

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = place_poles(A, B, poles, method=method, rtol=rtol, maxiter=maxiter)
        except (ValueError, np.linalg.LinAlgError) as e:
            message = " ".join(str(e).split())
            raise PlacementError(f"robust: scipy.signal.place_poles: {message}") from None
    return result, [" ".join(str(w.message).split()) for w in caught]


def robust_gain(A, B, poles, method: str = "YT", maxiter: int = 30, rtol: float = 1e-3,
                budget: float = TIME_BUDGET,
                should_stop: Callable[[], bool] | None = None,
                clock: Callable[[], float] = time.perf_counter
                ) -> tuple[np.ndarray, tuple[str, ...]]:
    """K of u = K x by ``scipy.signal.place_poles`` (default Tits–Yang), and notes.

    Parameters
    ----------
    A : (n, n) array
    B : (n, m) array
    poles : n desired poles; none repeated more often than rank B
    method : {"YT", "KNV0"}
    maxiter, rtol : passed to place_poles (``maxiter``: at most this many iterations)
    budget : seconds the iterations after the first, timed one, may take
    should_stop : called between iterations; True gives up (:class:`PlacementStopped`).
        Default: the one set by :func:`stop_when`, if any.
    clock : the timer (a test's fake clock)

    Returns
    -------
    K : (m, n) array, K = −place_poles(...).gain_matrix
    notes : the iterations run and why, whether Tits–Yang converged (never whether the poles
        are placed: COE checks that)

    Raises
    ------
    PlacementError
        With scipy's reason (e.g. a pole repeated more than rank B times).
    """
    import scipy.signal  # noqa: F401  (its BLAS loaded before the limit: threadpoolctl limits
    #                            only the libraries loaded when the limit is set)

    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    poles = np.asarray(poles, dtype=complex)
    n, m = A.shape[0], B.shape[1]
    stop = should_stop if should_stop is not None else _should_stop.get()
    notes: list[str] = []
    with _blas_threads(n):
        if m == 1:                                   # no freedom: no iterations
            result, caught = _place(A, B, poles, method, rtol, maxiter)
        else:
            start = clock()
            result, caught = _place(A, B, poles, method, rtol, 1)
            per_iteration = clock() - start          # setup and one iteration: an upper bound
            converged = not caught
            if not converged and maxiter > 1:
                if stop is not None and stop():
                    raise PlacementStopped("robust: stopped after 1 Tits–Yang iteration")
                count = iteration_count(per_iteration, budget, maxiter)
                if count > 1:
                    result, caught = _place(A, B, poles, method, rtol, count)
                if count < maxiter:
                    notes.append(f"{method} given {count} of {maxiter} iterations: one took "
                                 f"{per_iteration:.2g} s on this n = {n} problem, "
                                 f"{budget:g} s allowed; det V (eigenvector conditioning) is "
                                 f"less optimised")
    for w in caught:
        notes.append("scipy: " + w)
    if m > 1 and not caught:
        notes.append(f"{method} converged after {result.nb_iter} iteration(s)")
    return -np.asarray(result.gain_matrix, dtype=float), tuple(notes)
