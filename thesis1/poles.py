"""Pole utilities shared by every layer: the bottom of thesis1's import graph.

Nothing here knows about models, stages or presenters; everything takes plain numbers or
numpy arrays:

* :func:`missing_conjugate` — the conjugate check of every pole list (files, the app, the
  placement methods), from :mod:`thesis1.conjugate` (plain Python: a models file is checked
  without numpy);
* :func:`sort_eigenvalues` — THESIS1's order, slowest first, each pair with +Im first;
* :func:`match_poles` — each desired pole paired with a distinct eigenvalue (the pairing that
  minimises the largest relative miss) and the relative errors;
* :func:`correct_digits` and the thresholds COE and the methods judge a placement by;
* :func:`complex_pair` — a complex number as the JSON document holds it.

Numbers as text (exact or for display) are :mod:`thesis1.numbers`'s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Iterable, Sequence

import numpy as np

from .conjugate import CONJUGATE_TOL, missing_conjugate
from .numbers import complex_text, pole_text

__all__ = ["POLE_WARNING", "POLE_FAILURE", "CONDITION_WARNING", "CONJUGATE_TOL",
           "missing_conjugate", "sort_order", "sort_eigenvalues", "match_poles", "relative_errors",
           "correct_digits", "digits_at_risk", "placement_status",
           "complex_pair",
           "Requested", "split_requested", "PoleSplitError", "damping_ratio", "polynomial_exponent",
           "POLYNOMIAL_LIMIT_EXPONENT",
           "Stability", "stability", "unstabilisable", "UNCONTROLLABLE_MATCH", "SPlane"]

#: COE warns when the largest relative pole error passes this (seven of sixteen digits lost) ...
POLE_WARNING = 1e-9
#: ... and fails the run past this.
POLE_FAILURE = 0.1
#: COM and TMAT warn when cond(P) or cond(T) passes this: the companion form may then lose
#: up to log10(cond) of the 16 digits (measured in benchmarks/bench_numerics.py).
CONDITION_WARNING = 1e8
def sort_order(values: np.ndarray, axis: int = -1) -> np.ndarray:
    """The indices that put ``values`` (along ``axis``) slowest first (largest real part, to 12
    decimals), each complex pair with +Im first."""
    values = np.asarray(values, dtype=complex)
    return np.lexsort((-values.imag, np.round(-values.real, 12)), axis=axis)


def sort_eigenvalues(values: Iterable[complex]) -> np.ndarray:
    """Slowest first (largest real part), each complex pair with +Im first."""
    values = np.asarray(list(values) if not isinstance(values, np.ndarray) else values,
                        dtype=complex)
    return values[sort_order(values)]


def relative_errors(actual: np.ndarray, desired: np.ndarray) -> np.ndarray:
    """|λ − d| / |d| (absolute when d = 0), elementwise."""
    actual = np.asarray(actual, dtype=complex)
    desired = np.asarray(desired, dtype=complex)
    scale = np.where(np.abs(desired) > 0, np.abs(desired), 1.0)
    with np.errstate(over="ignore"):            # a miss beyond the floats is inf, not a warning
        return np.abs(actual - desired) / scale


def _bottleneck_assignment(cost: np.ndarray) -> np.ndarray:
    """cols[i] for each row i of a square cost matrix: the assignment whose largest cost is
    the smallest possible (bottleneck assignment), ties broken by the least total cost.

    Threshold search: the bottleneck is the smallest distinct cost value at which the cells
    ≤ it hold a perfect matching, found by bisection between the largest row or column minimum
    (which every assignment reaches) and the largest cost of the least-total assignment (which
    one assignment meets), each test one ``scipy.optimize.linear_sum_assignment`` counting the
    forbidden cells; then, among the cells ≤ the bottleneck, the least-total assignment.  The
    bound is a property of the matrix, not of the search, so the pairing is the one the
    pure-Python augmenting paths gave, at a fraction of their cost.
    """
    # scipy is imported only here, when nearest poles tie: a plain batch run does not load it
    from scipy.optimize import linear_sum_assignment

    levels = np.unique(cost)

    def perfect_matching(allowed: np.ndarray) -> bool:
        # a perfect matching within the allowed cells is an assignment of forbidden count 0
        forbidden = (~allowed).astype(float)
        rows, cols = linear_sum_assignment(forbidden)
        return not forbidden[rows, cols].any()

    floor = max(float(cost.min(axis=1).max()), float(cost.min(axis=0).max()))
    rows, cols = linear_sum_assignment(cost)         # a feasible bound: the least-total one
    ceiling = float(cost[rows, cols].max())
    lo = int(np.searchsorted(levels, floor))
    hi = int(np.searchsorted(levels, ceiling))
    while lo < hi:
        mid = (lo + hi) // 2
        if perfect_matching(cost <= levels[mid]):
            hi = mid
        else:
            lo = mid + 1
    bound = levels[lo]
    # Least total cost among the assignments within the bottleneck (cells above it forbidden).
    big = float(np.sum(cost[np.isfinite(cost)])) * 4.0 + 1.0
    restricted = np.where(cost <= bound, cost, big)
    _, cols = linear_sum_assignment(restricted)
    return np.asarray(cols)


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
    errors = relative_errors(actual[None, :], desired[:, None])    # desired × actual
    cost = np.where(np.isfinite(errors), errors, np.inf)
    cols = np.argmin(cost, axis=1)
    nearest = cost[np.arange(len(desired)), cols]
    strict = np.sum(cost > nearest[:, None], axis=1) == cost.shape[1] - 1
    if not (strict.all() and len(set(cols.tolist())) == len(cols)):
        if cost.shape[1] > cost.shape[0]:         # pad: dummy desired rows that cost nothing
            cost = np.vstack([cost, np.zeros((cost.shape[1] - cost.shape[0], cost.shape[1]))])
        finite = np.where(np.isfinite(cost), cost, 1e300)
        cols = _bottleneck_assignment(finite)[: len(desired)]
    return actual[cols], errors[np.arange(len(desired)), cols]


#: The characteristic coefficients of a pole list (eq. 2.51) must stay below 10**this.
POLYNOMIAL_LIMIT_EXPONENT = 300


def polynomial_exponent(poles: Iterable[complex]) -> float:
    """An upper bound on log10 of the largest coefficient of Π (λ − p_i): every coefficient is
    an elementary symmetric function of the poles, at most Π (1 + |p_i|)."""
    return float(sum(math.log10(1.0 + abs(complex(p))) for p in poles))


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


def damping_ratio(eigenvalues: Any) -> Any:
    """ζ = −Re λ / |λ| of each eigenvalue (the lecture's damping ratio of λ = −ζωn ± jωn√(1 − ζ²));
    NaN for λ = 0.  A scalar gives a float, an array an array of its shape.

    >>> float(damping_ratio(complex(-3, 4)))
    0.6
    """
    lam = np.asarray(eigenvalues, dtype=complex)
    mag = np.abs(lam)
    with np.errstate(all="ignore"):
        zeta = np.where(mag > 0, -lam.real / np.where(mag > 0, mag, 1.0), np.nan)
    return float(zeta) if zeta.ndim == 0 else zeta


def placement_status(worst: float) -> str:
    """``ok`` / ``warning`` / ``failed`` for a largest relative pole error: up to
    :data:`POLE_WARNING`, up to :data:`POLE_FAILURE`, beyond (or NaN)."""
    return "ok" if worst <= POLE_WARNING else ("warning" if worst <= POLE_FAILURE else "failed")


def complex_pair(z: complex) -> list[float]:
    """[re, im] as the JSON document holds a complex number."""
    z = complex(z)
    return [z.real, z.imag]


#: A requested pole within this relative distance of an uncontrollable eigenvalue is "met" by it.
UNCONTROLLABLE_MATCH = 1e-6


@dataclass(frozen=True)
class Requested:
    """The requested poles of a partially controllable system, sorted out (§2.4.6).

    ``placed`` are the n̄ poles the controllable part is given; ``met`` the requested poles an
    uncontrollable eigenvalue already has; ``unreachable`` the requested poles no feedback can
    reach (a pole was asked for where an uncontrollable eigenvalue is not).
    """

    placed: tuple[complex, ...]
    met: tuple[complex, ...]
    unreachable: tuple[complex, ...]


def _conjugate_units(poles: list[complex], indices: list[int]) -> list[list[int]]:
    """The indices grouped as real poles and conjugate pairs."""
    rest = list(indices)
    units = []
    while rest:
        i = rest.pop(0)
        p = poles[i]
        if abs(p.imag) <= CONJUGATE_TOL * max(1.0, abs(p)):
            units.append([i])
            continue
        j = min(rest, key=lambda k: abs(poles[k] - p.conjugate()), default=None)
        if j is None:
            units.append([i])
            continue
        rest.remove(j)
        units.append([i, j])
    return units


class PoleSplitError(ValueError):
    """:func:`split_requested` cannot sort the requested poles out: ``code`` and ``values``
    (the figures) for a stage's :class:`~thesis1.findings.Stopped`; ``str(e)`` is the sentence
    the model's validation shows beside its key."""

    def __init__(self, message: str, code: str, **values: Any) -> None:
        super().__init__(message)
        self.code, self.values = code, values


def split_requested(poles: Sequence[complex], n_bar: int,
                    uncontrollable: Sequence[complex]) -> Requested:
    """Which of the requested poles the controllable part is to be given.

    Given n̄ poles, all are placed.  Given n = n̄ + (n − n̄) poles, each uncontrollable
    eigenvalue takes the requested pole it equals (relative distance ≤
    :data:`UNCONTROLLABLE_MATCH`, pairing by :func:`match_poles`); those are met.  Of the rest,
    n̄ are placed, conjugate pairs kept whole; when some uncontrollable eigenvalue was matched by
    none, the poles nearest to such eigenvalues are left out and reported as unreachable —
    never dropped silently.

    Raises ValueError when the count is neither n̄ nor n, or when n̄ poles closed under
    conjugation cannot be chosen (a pair would have to be split).
    """
    poles = [complex(p) for p in poles]
    unc = np.asarray(list(uncontrollable), dtype=complex)
    n = n_bar + len(unc)
    if len(poles) == n_bar:
        return Requested(tuple(poles), (), ())
    if len(poles) != n:
        raise PoleSplitError(f"expected {n_bar} poles (the controllable part: {n_bar} of {n} "
                             f"states) or {n}, got {len(poles)}", "pole-count",
                             n_bar=n_bar, n=n, given=len(poles))
    met: list[int] = []
    unmatched = list(unc)
    if len(unc):
        matched, errors = match_poles(np.asarray(poles), unc)
        free = set(range(len(poles)))
        unmatched = []
        for z, err, u in sorted(zip(matched, errors, unc), key=lambda t: t[1]):
            if err <= UNCONTROLLABLE_MATCH:
                j = min(free, key=lambda k: abs(poles[k] - z))
                free.discard(j)
                met.append(j)
            else:
                unmatched.append(u)
    remaining = [k for k in range(len(poles)) if k not in met]
    excess = len(remaining) - n_bar
    units = _conjugate_units(poles, remaining)
    targets = unmatched or list(unc)
    units.sort(key=lambda u: min((abs(poles[u[0]] - z) for z in targets), default=0.0))
    unreachable: list[int] = []
    for u in units:
        if excess <= 0:
            break
        if len(u) <= excess:
            unreachable += u
            excess -= len(u)
    if excess:
        pair = next(u for u in units if len(u) == 2 and u[0] not in unreachable)
        raise PoleSplitError(f"{n_bar} of the {len(poles)} poles go to the controllable part "
                             f"({n_bar} of {n} states) and the rest cannot be reached, but that "
                             f"splits the pair {complex_text(poles[pair[0]])}, "
                             f"{complex_text(poles[pair[1]])}; give the {n_bar} poles of the "
                             f"controllable part, or the uncontrollable eigenvalues "
                             f"{pole_text(unc)} among the {n}", "pair-split",
                             n_bar=n_bar, n=n, given=len(poles),
                             pair=(poles[pair[0]], poles[pair[1]]),
                             uncontrollable=tuple(complex(z) for z in unc))
    placed = [k for k in remaining if k not in unreachable]
    return Requested(tuple(poles[k] for k in placed), tuple(poles[k] for k in met),
                     tuple(poles[k] for k in sorted(unreachable)))


@dataclass(frozen=True)
class Stability:
    """How the eigenvalues of a matrix lie: ``"asymptotically stable"`` (all Re < −tol),
    ``"marginally stable"`` (some on the imaginary axis, each semisimple) or ``"unstable"``
    (Re > tol, or an eigenvalue on the axis that is repeated with fewer eigenvectors than its
    multiplicity, e.g. the double zero of a rigid-body mode), with the tolerance used.

    Why an unstable one is: ``right_half`` (the eigenvalues with Re > tol, +Im of each pair)
    and ``defective`` (centre, multiplicity, eigenvectors) of each repeated axis eigenvalue
    short of eigenvectors (+Im of each pair); the words are the presenters'."""

    verdict: str
    tolerance: float
    on_axis: tuple[complex, ...] = ()
    unstable: tuple[complex, ...] = ()
    right_half: tuple[complex, ...] = ()
    defective: tuple[tuple[complex, int, int], ...] = ()

    @property
    def asymptotic(self) -> bool:
        return self.verdict == "asymptotically stable"


def stability(A: np.ndarray, eigenvalues: Sequence[complex] | None = None) -> Stability:
    """Classify the eigenvalues of A with a tolerance relative to ‖A‖: tol = √ε · max(1, ‖A‖_F).

    An eigenvalue with |Re| ≤ tol is on the axis; axis eigenvalues closer than tol together
    form a cluster, which is semisimple when dim ker(A − λI) (by the SVD, same tolerance)
    equals its size — a defective cluster (a Jordan block, such as the double integrator's
    double zero) grows like t^(k−1) and is unstable.
    """
    A = np.asarray(A, dtype=float)
    lam = np.linalg.eigvals(A) if eigenvalues is None else np.asarray(eigenvalues, dtype=complex)
    norm = float(np.linalg.norm(A)) if A.size else 0.0
    tol = math.sqrt(np.finfo(float).eps) * max(1.0, norm if math.isfinite(norm) else 1.0)
    unstable = [complex(z) for z in lam if z.real > tol]
    right_half = [z for z in unstable if z.imag >= 0]
    defective: list[tuple[complex, int, int]] = []
    axis = [complex(z) for z in lam if abs(z.real) <= tol]
    clusters: list[list[complex]] = []
    for z in sorted(axis, key=lambda z: z.imag):
        if clusters and abs(z - clusters[-1][-1]) <= tol:
            clusters[-1].append(z)
        else:
            clusters.append([z])
    for c in clusters:
        if len(c) > 1:
            centre = complex(np.mean(c))
            centre = complex(0.0, centre.imag)
            sv = np.linalg.svd(A - centre * np.eye(A.shape[0]), compute_uv=False)
            kernel = int(np.sum(sv <= tol * 10))
            if kernel < len(c):
                centre = complex(0.0, 0.0 if abs(centre.imag) <= tol else centre.imag)
                unstable += [centre] * len(c)
                if centre.imag >= 0:
                    defective.append((centre, len(c), kernel))
    if unstable:
        return Stability("unstable", tol, tuple(axis), tuple(unstable), tuple(right_half),
                         tuple(defective))
    if axis:
        return Stability("marginally stable", tol, tuple(axis))
    return Stability("asymptotically stable", tol)


def unstabilisable(uncontrollable: Sequence[complex], A_norm: float) -> tuple[complex, ...]:
    """The uncontrollable eigenvalues with Re ≥ −tol (tol = √ε · max(1, ‖A‖)): feedback cannot
    move them, so a system that has any cannot be stabilised."""
    tol = math.sqrt(np.finfo(float).eps) * max(1.0, A_norm)
    return tuple(complex(z) for z in uncontrollable if z.real >= -tol)


@dataclass(frozen=True)
class SPlane:
    """The poles of one run on the s-plane (the thesis's Fig. 4.1.1): the open-loop
    eigenvalues (EIGEN), the desired poles (DEIG) and the achieved closed-loop eigenvalues
    (COE), each possibly empty.  A section of kind ``splane`` holds one; the presenters draw
    it (:func:`thesis1.present.plots.splane_figure`)."""

    open_loop: tuple[complex, ...] = ()
    desired: tuple[complex, ...] = ()
    achieved: tuple[complex, ...] = ()

    @classmethod
    def of(cls, open_loop: Iterable[complex] = (), desired: Iterable[complex] = (),
           achieved: Iterable[complex] = ()) -> "SPlane":
        """An SPlane from any iterables of numbers (arrays included)."""
        return cls(tuple(complex(z) for z in open_loop), tuple(complex(z) for z in desired),
                   tuple(complex(z) for z in achieved))

    def groups(self) -> list[tuple[str, tuple[complex, ...]]]:
        """(name, poles) of each group that has poles: open loop, desired, achieved."""
        return [(name, poles) for name, poles in (("open loop", self.open_loop),
                                                  ("desired", self.desired),
                                                  ("achieved", self.achieved)) if poles]
