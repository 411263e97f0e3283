"""Robust pole placement (Kautsky–Nichols–Van Dooren / Tits–Yang), by scipy.

Not in the thesis: the method users would pick today.  ``scipy.signal.place_poles`` returns
the gain of u = −K_s x (closed loop A − B K_s); in the thesis's sign u = K x + v, K = −K_s.
For m > 1 the Tits–Yang iteration uses the freedom of the multi-input case to make the
eigenvectors of A + B K as well conditioned as it can (it maximises |det V|).

**Its iterations are a function of the problem, not of the clock**: a gain is
a function of the file, bit for bit, whatever the machine's load.  Tits–Yang is given
:func:`iteration_count` (n) iterations — ``min(maxiter, max(1, ⌊ITERATION_WORK / n³⌋))``:
one iteration sweeps the pairs of eigenvectors, at least n³ work, so the budget is a fixed
amount of work — all 30 of scipy's default up to n = 36, 23 at n = 40, 5 at n = 64, 1 at
n = 96 (measured on 2 cores: 0.40 s an iteration at n = 64 idle, 3 s beside eight busy
processes; 9.5 s of CPU at n = 96, m = 4, benchmarks/RESULTS.md).  It stops
earlier when it converges (scipy's ``rtol``).  The BLAS runs on one thread (the matrices of a
problem of at most :data:`~thesis1.model.schema.ROBUST_MAX_STATES` states are small: on 2
cores OpenBLAS's threads made one iteration at n = 64 take 4.1 s instead of 0.40 s).

Long runs can be followed and given up: the first iteration runs alone, then ``progress``
(or :func:`progress_to`) is told ``(1, count)`` and ``should_stop`` (or :func:`stop_when`) is
asked before the rest; ``progress`` hears ``(count, count)`` at the end.  (scipy's
``place_poles`` cannot resume, so the rest is one call; the app, which runs robust in a child
process, cancels it at any time by ending that process.)  Fewer iterations than ``maxiter``
leave det V less optimised; whether the poles are placed, and to how many digits, is COE's to
say (these notes never claim it).
"""

from __future__ import annotations

import contextlib
import contextvars
import warnings
from typing import Callable, Iterator

import numpy as np

from .errors import PlacementError, note

__all__ = ["robust_gain", "iteration_count", "stop_when", "progress_to", "PlacementStopped",
           "ITERATION_WORK", "SINGLE_THREAD_STATES"]

#: The Tits–Yang budget, in units of n³ (one iteration's work): ⌊ITERATION_WORK / n³⌋
#: iterations, at least 1 (every one of scipy's default 30 up to n = 36).
ITERATION_WORK = 1_500_000
#: Up to this many states the BLAS is held to one thread while robust runs (every problem
#: robust accepts: measured, threads only slow these sizes down).
SINGLE_THREAD_STATES = 128

_should_stop: contextvars.ContextVar[Callable[[], bool] | None] = \
    contextvars.ContextVar("thesis1_robust_should_stop", default=None)
_progress: contextvars.ContextVar[Callable[[int, int], None] | None] = \
    contextvars.ContextVar("thesis1_robust_progress", default=None)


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


@contextlib.contextmanager
def progress_to(progress: Callable[[int, int], None] | None) -> Iterator[None]:
    """Within the block, robust placements (in this thread or task) call
    ``progress(done, total)`` with the Tits–Yang iterations run and budgeted."""
    token = _progress.set(progress)
    try:
        yield
    finally:
        _progress.reset(token)


def iteration_count(n: int, maxiter: int = 30) -> int:
    """The Tits–Yang iterations a problem of n states is given: ⌊:data:`ITERATION_WORK` / n³⌋,
    at least 1, at most ``maxiter`` — a count fixed by the problem."""
    return max(1, min(maxiter, ITERATION_WORK // max(1, n) ** 3))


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
            raise PlacementError(f"robust: scipy.signal.place_poles: {message}",
                                 "robust-scipy-failed", reason=message) from None
    return result, [" ".join(str(w.message).split()) for w in caught]


def robust_gain(A, B, poles, method: str = "YT", maxiter: int = 30, rtol: float = 1e-3,
                should_stop: Callable[[], bool] | None = None,
                progress: Callable[[int, int], None] | None = None,
                ) -> tuple[np.ndarray, tuple[str, ...]]:
    """K of u = K x by ``scipy.signal.place_poles`` (default Tits–Yang), and notes.

    Parameters
    ----------
    A : (n, n) array
    B : (n, m) array
    poles : n desired poles; none repeated more often than rank B
    method : {"YT", "KNV0"}
    maxiter, rtol : passed to place_poles (``maxiter``: at most this many iterations; the
        count run is :func:`iteration_count` (n, maxiter))
    should_stop : asked after the first iteration; True gives up (:class:`PlacementStopped`).
        Default: the one set by :func:`stop_when`, if any.
    progress : told ``(done, total)`` iterations (default: :func:`progress_to`'s, if any)

    Returns
    -------
    K : (m, n) array, K = −place_poles(...).gain_matrix — the same bits for the same A, B,
        poles on the same machine, whatever its load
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
    tell = progress if progress is not None else _progress.get()
    notes: list = []
    with _blas_threads(n):
        if m == 1:                                   # no freedom: no iterations
            result, caught = _place(A, B, poles, method, rtol, maxiter)
        else:
            count = iteration_count(n, maxiter)
            result, caught = _place(A, B, poles, method, rtol, 1)
            if caught and count > 1:                 # not converged after one
                if tell is not None:
                    tell(1, count)
                if stop is not None and stop():
                    raise PlacementStopped("robust: stopped after 1 Tits–Yang iteration")
                result, caught = _place(A, B, poles, method, rtol, count)
            if tell is not None:
                tell(count, count)
            if count < maxiter and caught:
                notes.append(note("robust-iterations-capped", method=method, count=count,
                                  maxiter=maxiter, work=ITERATION_WORK, n=n))
    for w in caught:
        notes.append(note("scipy-warning", message=str(w)))
    if m > 1 and not caught:
        # scipy's nb_iter is NaN where B has rank n: K solves B K = Λ − A directly, no iteration
        iterations = None if np.isnan(result.nb_iter) else int(result.nb_iter)
        notes.append(note("robust-converged", method=method, iterations=iterations))
    return -np.asarray(result.gain_matrix, dtype=float), tuple(notes)
