"""Pole utilities shared by every layer: the bottom of thesis1's import graph.

Nothing here knows about models, stages or presenters; everything takes plain numbers or
numpy arrays:

* :func:`missing_conjugate` — the conjugate check of every pole list (files, the app, the
  placement methods);
* :func:`sort_eigenvalues` — THESIS1's order, slowest first, each pair with +Im first;
* :func:`match_poles` — each desired pole paired with a distinct eigenvalue (the pairing that
  minimises the largest relative miss) and the relative errors;
* :func:`correct_digits` and the thresholds COE and the methods judge a placement by;
* :func:`complex_text` and :func:`pole_text` — the one way a complex number is written in text.
"""

from __future__ import annotations

import math
from typing import Iterable, Sequence

import numpy as np

__all__ = ["POLE_WARNING", "POLE_FAILURE", "CONDITION_WARNING", "CONJUGATE_TOL",
           "missing_conjugate", "sort_eigenvalues", "match_poles", "relative_errors",
           "correct_digits", "digits_at_risk", "complex_text", "pole_text", "complex_pair"]

#: COE warns when the largest relative pole error passes this ...
POLE_WARNING = 1e-6
#: ... and fails the run past this.
POLE_FAILURE = 0.1
#: COM and TMAT warn when cond(P) or cond(T) passes this: the companion form may then lose
#: up to log10(cond) of the 16 digits (measured in benchmarks/bench_numerics.py).
CONDITION_WARNING = 1e10
#: Relative distance within which two poles count as a conjugate pair (and Im as zero).
CONJUGATE_TOL = 1e-9


def missing_conjugate(poles: Sequence[complex], tol: float = CONJUGATE_TOL) -> complex | None:
    """The first pole whose conjugate is missing (counted with multiplicity), or None.

    A pole with |Im| ≤ tol·max(1, |p|) counts as real.
    """
    remaining = [complex(p) for p in poles]
    while remaining:
        p = remaining.pop(0)
        if abs(p.imag) <= tol * max(1.0, abs(p)):
            continue
        target = p.conjugate()
        j = min(range(len(remaining)), key=lambda k: abs(remaining[k] - target), default=None)
        if j is None or abs(remaining[j] - target) > tol * max(1.0, abs(p)):
            return p
        remaining.pop(j)
    return None


def sort_eigenvalues(values: Iterable[complex]) -> np.ndarray:
    """Slowest first (largest real part), each complex pair with +Im first."""
    values = np.asarray(list(values) if not isinstance(values, np.ndarray) else values,
                        dtype=complex)
    return values[np.lexsort((-values.imag, np.round(-values.real, 12)))]


def relative_errors(actual: np.ndarray, desired: np.ndarray) -> np.ndarray:
    """|λ − d| / |d| (absolute when d = 0), elementwise."""
    actual = np.asarray(actual, dtype=complex)
    desired = np.asarray(desired, dtype=complex)
    scale = np.where(np.abs(desired) > 0, np.abs(desired), 1.0)
    return np.abs(actual - desired) / scale


def _bottleneck_assignment(cost: np.ndarray) -> np.ndarray:
    """cols[i] for each row i of a square cost matrix: the assignment whose largest cost is
    the smallest possible (bottleneck assignment), ties broken by the least total cost.

    Threshold search: for each candidate bottleneck (a distinct cost value, ascending, by
    bisection) test whether a perfect matching exists using only cells ≤ it (Kuhn's
    augmenting paths); then, among the cells ≤ the bottleneck, the least-total assignment.
    """
    k = cost.shape[0]
    levels = np.unique(cost)

    def matching(allowed: np.ndarray) -> list[int] | None:
        match_col = [-1] * k

        def augment(i: int, seen: list[bool]) -> bool:
            for j in np.flatnonzero(allowed[i]):
                if not seen[j]:
                    seen[j] = True
                    if match_col[j] < 0 or augment(match_col[j], seen):
                        match_col[j] = i
                        return True
            return False

        for i in range(k):
            if not augment(i, [False] * k):
                return None
        cols = [0] * k
        for j, i in enumerate(match_col):
            cols[i] = j
        return cols

    lo, hi = 0, len(levels) - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if matching(cost <= levels[mid]) is not None:
            hi = mid
        else:
            lo = mid + 1
    bound = levels[lo]
    # Least total cost among the assignments within the bottleneck (cells above it forbidden).
    big = float(np.sum(cost[np.isfinite(cost)])) * 4.0 + 1.0
    restricted = np.where(cost <= bound, cost, big)
    try:
        from scipy.optimize import linear_sum_assignment

        _, cols = linear_sum_assignment(restricted)
        return np.asarray(cols)
    except ImportError:                                      # pragma: no cover
        return np.asarray(matching(cost <= bound))


def match_poles(actual: Iterable[complex], desired: Sequence[complex]
                ) -> tuple[np.ndarray, np.ndarray]:
    """Pair each desired pole with a distinct actual eigenvalue.

    The pairing minimises the largest relative miss |λ − d| / |d| (a bottleneck assignment),
    so the reported worst error is the smallest any pairing gives.  When every desired pole has
    one strictly nearest eigenvalue and these are all distinct, that pairing is optimal and no
    search is made.  ``actual`` may hold more eigenvalues than ``desired`` (the extra are
    left unmatched).

    Returns the matched eigenvalues and the relative errors (absolute when d = 0).
    """
    actual = np.asarray(list(actual) if not isinstance(actual, np.ndarray) else actual,
                        dtype=complex)
    desired = np.asarray(desired, dtype=complex)
    if not len(desired):
        return np.zeros(0, dtype=complex), np.zeros(0)
    scale = np.where(np.abs(desired) > 0, np.abs(desired), 1.0)
    cost = np.abs(desired[:, None] - actual[None, :]) / scale[:, None]
    cost = np.where(np.isfinite(cost), cost, np.inf)
    cols = np.argmin(cost, axis=1)
    nearest = cost[np.arange(len(desired)), cols]
    strict = np.sum(cost > nearest[:, None], axis=1) == cost.shape[1] - 1
    if not (strict.all() and len(set(cols.tolist())) == len(cols)):
        if cost.shape[1] > cost.shape[0]:         # pad: dummy desired rows that cost nothing
            cost = np.vstack([cost, np.zeros((cost.shape[1] - cost.shape[0], cost.shape[1]))])
        finite = np.where(np.isfinite(cost), cost, 1e300)
        cols = _bottleneck_assignment(finite)[: len(desired)]
    matched = actual[cols]
    return matched, relative_errors(matched, desired)


def correct_digits(error: float) -> int:
    """Correct significant digits of a relative error (0 … 16)."""
    if error <= 0:
        return 16
    if not math.isfinite(error):
        return 0
    return int(max(0, min(16, math.floor(-math.log10(error)))))


def digits_at_risk(cond: float) -> int:
    """log10 of a condition number, as the digits it may cost (0 … 16)."""
    return 16 if not math.isfinite(cond) else int(min(16, max(0, math.floor(math.log10(cond)))))


def complex_pair(z: complex) -> list[float]:
    """[re, im] as the JSON document holds a complex number."""
    z = complex(z)
    return [z.real, z.imag]


def complex_text(z: complex, digits: int = 6) -> str:
    """z in text: ``-1.5`` when real, ``-1+0.5j`` otherwise (``digits`` significant)."""
    z = complex(z)
    if z.imag == 0:
        return f"{z.real:.{digits}g}"
    return f"{z.real:.{digits}g}{z.imag:+.{digits}g}j"


def pole_text(poles: Iterable[complex], digits: int = 6) -> str:
    """A pole list in text, comma separated."""
    return ", ".join(complex_text(p, digits) for p in poles)
