"""The pole-placement methods of chapter 2 of the thesis, side by side.

THESIS1 ships one method, the multi-input controllable companion form (§2.4, ``luenberger``).
Chapter 2 explains four more; thesis1 implements them on the same (A, B) and in the same sign
convention (u = K x + v, closed loop A + B K):

============  ==========================================================================
luenberger    §2.4.3–2.4.7: THESIS1's companion form (the engine's stages COM … GAIN)
ackermann     §2.3.1, eq. 2.22: K = −(0 … 0 1) Q⁻¹ Δ(A); single input only
direct        §2.3.3–2.3.4 (Fallside–Seraji): K = q p, p from eq. 2.34 for (A, B q);
              q given, or chosen on the unit sphere (see :func:`thesis1.methods.direct.choose_q`)
modal         §2.3.2, eq. 2.31: the pseudo-inverse modal design (often only approximate)
robust        scipy.signal.place_poles (Tits–Yang), converted to u = K x
============  ==========================================================================

:func:`place` dispatches to one module per method and returns a :class:`Placement`: K and
what it really achieves — the closed-loop eigenvalues matched to the desired poles, the
relative error of each, ‖K‖ and κ(V).  No method hides a miss: on the thesis rotor the
single-input route (A, B q) is barely controllable and its exact K places the poles only to
about 1e-5 in double precision; the Placement says so.

>>> from thesis1.methods import place
>>> placement = place("ackermann", [[0, 1], [0, 0]], [[0], [1]], [-1, -2])
>>> placement.K                                   # u = K x: the lecture's K = [2, 3], u = −K x
array([[-2., -3.]])
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

__all__ = ["METHODS", "Placement", "PlacementError", "place", "assess", "check_system",
           "eigenvector_condition", "gain_norm", "is_controllable"]

#: The methods, in the order the comparison lists them.
METHODS: tuple[str, ...] = ("luenberger", "ackermann", "direct", "modal", "robust")

#: What each method is, in one line (for tables and help texts).
DESCRIPTIONS: Mapping[str, str] = {
    "luenberger": "multi-input controllable companion form, THESIS1 (§2.4)",
    "ackermann": "Ackermann's formula, single input (§2.3.1, eq. 2.22)",
    "direct": "Fallside–Seraji direct design K = q p (§2.3.3–2.3.4, eq. 2.34)",
    "modal": "pseudo-inverse modal control (§2.3.2, eq. 2.31)",
    "robust": "Tits–Yang robust placement (scipy.signal.place_poles)",
}


class PlacementError(ValueError):
    """A method cannot place these poles on this system; the message is one line."""


@dataclass(frozen=True)
class Placement:
    """A gain K of u = K x + v and what it achieves.

    Attributes
    ----------
    method : str
    K : (m, n) array
    poles : the desired poles
    eigenvalues : the closed-loop eigenvalue of A + B K matched to each desired pole
    pole_errors : |λ − λ_d| / |λ_d| for each desired pole (absolute when λ_d = 0)
    max_pole_error : the largest of them
    norm_K : the Frobenius norm ‖K‖
    kappa_V : the condition number of the (unit-column) eigenvector matrix V of A + B K:
        how much a perturbation of A + B K can move the placed poles
    q : for ``direct``, the unit vector of K = q p
    notes : what the method wants the user to know (approximations, the q found …)
    details : method-specific numbers (for ``direct``: the q search)
    """

    method: str
    K: np.ndarray
    poles: tuple[complex, ...]
    eigenvalues: np.ndarray
    pole_errors: np.ndarray
    max_pole_error: float
    norm_K: float
    kappa_V: float
    q: np.ndarray | None = None
    notes: tuple[str, ...] = ()
    details: Mapping[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        def c(z: complex) -> list[float]:
            return [float(np.real(z)), float(np.imag(z))]

        d: dict[str, Any] = {"method": self.method, "K": np.asarray(self.K).tolist(),
                             "poles": [c(p) for p in self.poles],
                             "eigenvalues": [c(z) for z in self.eigenvalues],
                             "pole_errors": self.pole_errors.tolist(),
                             "max_pole_error": self.max_pole_error, "norm_K": self.norm_K,
                             "kappa_V": self.kappa_V}
        if self.q is not None:
            d["q"] = self.q.tolist()
        if self.notes:
            d["notes"] = list(self.notes)
        if self.details:
            d["details"] = dict(self.details)
        return d


# ---------------------------------------------------------------------------------------------
# Shared helpers
# ---------------------------------------------------------------------------------------------

def check_system(A, B, poles) -> tuple[np.ndarray, np.ndarray, tuple[complex, ...]]:
    """A, B and the poles as arrays, checked: A square, B with n rows, finite, poles closed
    under conjugation.  Raises :class:`PlacementError`."""
    try:
        A = np.array(A, dtype=float)
        B = np.array(B, dtype=float)
        poles = tuple(complex(p) for p in np.atleast_1d(np.asarray(poles, dtype=complex)))
    except (TypeError, ValueError) as e:
        raise PlacementError(f"A, B and the poles must be numeric: {e}") from None
    if A.ndim != 2 or A.shape[0] != A.shape[1] or A.shape[0] == 0:
        raise PlacementError(f"A must be a non-empty square matrix, got shape {A.shape}")
    n = A.shape[0]
    if B.ndim == 1:
        B = B.reshape(-1, 1)
    if B.ndim != 2 or B.shape[0] != n or B.shape[1] == 0:
        raise PlacementError(f"B must have {n} rows and at least one column, got shape "
                             f"{B.shape}")
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
        raise PlacementError("A and B must be finite")
    if not all(math.isfinite(p.real) and math.isfinite(p.imag) for p in poles):
        raise PlacementError("the poles must be finite")
    remaining = list(poles)
    while remaining:
        p = remaining.pop(0)
        if abs(p.imag) <= 1e-9 * max(1.0, abs(p)):
            continue
        j = min(range(len(remaining)), key=lambda k: abs(remaining[k] - p.conjugate()),
                default=None)
        if j is None or abs(remaining[j] - p.conjugate()) > 1e-9 * max(1.0, abs(p)):
            raise PlacementError(f"the poles are not closed under conjugation: {p} has no "
                                 f"partner {p.conjugate()}")
        remaining.pop(j)
    return A, B, poles


def is_controllable(A: np.ndarray, B: np.ndarray) -> bool:
    """(A, B) completely controllable, by the engine's crate search (§2.4.4) and its
    tolerance."""
    from ..canonical import controllability_indices

    B = np.asarray(B, dtype=float)
    if B.ndim == 1:
        B = B.reshape(-1, 1)
    return sum(controllability_indices(A, B)) == np.asarray(A).shape[0]


def gain_norm(K: np.ndarray) -> float:
    """‖K‖, the Frobenius norm (for K = q p with ‖q‖ = 1 it equals ‖p‖)."""
    return float(np.linalg.norm(np.asarray(K, dtype=float)))


def eigenvector_condition(A_closed: np.ndarray) -> float:
    """κ(V) = ‖V‖ ‖V⁻¹‖ (2-norm) of the unit-column eigenvector matrix of A + B K (inf when
    A + B K is defective)."""
    with np.errstate(all="ignore"):
        _, V = np.linalg.eig(np.asarray(A_closed, dtype=float))
        V = V / np.linalg.norm(V, axis=0)
        kappa = float(np.linalg.cond(V))
    return kappa if math.isfinite(kappa) else math.inf


def assess(method: str, A: np.ndarray, B: np.ndarray, K: np.ndarray,
           poles: Sequence[complex], *, q: np.ndarray | None = None,
           notes: Sequence[str] = (), details: Mapping[str, Any] | None = None) -> Placement:
    """The :class:`Placement` of a gain K: its closed-loop eigenvalues matched to ``poles``
    (each desired pole to a distinct eigenvalue, least total distance), the errors, ‖K‖, κ(V)."""
    from ..stages import match_poles

    K = np.asarray(K, dtype=float)
    A_closed = A + B @ K
    with np.errstate(all="ignore"):
        eig = np.linalg.eigvals(A_closed)
    matched, errors = match_poles(eig, poles)
    worst = float(errors.max()) if len(errors) else 0.0
    return Placement(method=method, K=K, poles=tuple(poles), eigenvalues=matched,
                     pole_errors=errors, max_pole_error=worst, norm_K=gain_norm(K),
                     kappa_V=eigenvector_condition(A_closed), q=q, notes=tuple(notes),
                     details=dict(details or {}))


def _require_controllable(method: str, A: np.ndarray, B: np.ndarray) -> None:
    from ..canonical import controllability_indices

    n_bar = sum(controllability_indices(A, B))
    if n_bar < A.shape[0]:
        raise PlacementError(f"{method}: (A, B) is not completely controllable ({n_bar} of "
                             f"{A.shape[0]} states); only luenberger places the poles of a "
                             f"partially controllable system")


# ---------------------------------------------------------------------------------------------
# The registry
# ---------------------------------------------------------------------------------------------

def place(method: str, A, B, poles, *, q=None, objective: str = "norm",
          selection: str = "rows") -> Placement:
    """K of u = K x + v placing the eigenvalues of A + B K at ``poles``, by ``method``.

    Parameters
    ----------
    method : {"luenberger", "ackermann", "direct", "modal", "robust"}
    A : (n, n) array_like
    B : (n, m) array_like
    poles : n desired poles, closed under conjugation (luenberger also takes the n̄ poles of
        the controllable part)
    q : (m,) array_like, optional
        ``direct`` only: the vector of K = q p (normalised); None chooses it
        (:func:`thesis1.methods.direct.choose_q`).
    objective : {"norm", "condition"}
        ``direct`` only, when q is chosen: minimise ‖K‖ or κ(V).
    selection : {"rows", "columns"}
        ``luenberger`` only: the crate search scheme (§2.4.4).

    Returns
    -------
    Placement

    Raises
    ------
    PlacementError
        Unknown method, bad arguments, or a method that does not apply (one line).
    """
    if method not in METHODS:
        from ..models import did_you_mean

        raise PlacementError(f"unknown method {method!r}{did_you_mean(str(method), METHODS)}; "
                             f"methods: {', '.join(METHODS)}")
    if objective not in ("norm", "condition"):
        raise PlacementError(f"objective must be 'norm' or 'condition', got {objective!r}")
    if q is not None and method != "direct":
        raise PlacementError(f"q is for method 'direct', not {method!r}")
    A, B, poles = check_system(A, B, poles)
    n = A.shape[0]
    if method == "luenberger":
        from .luenberger import luenberger_gain

        K, placed, notes = luenberger_gain(A, B, poles, selection=selection)
        return assess(method, A, B, K, placed, notes=notes)
    if len(poles) != n:
        raise PlacementError(f"{method}: expected {n} poles (one per state), got {len(poles)}")
    _require_controllable(method, A, B)
    with np.errstate(all="ignore"):
        if method == "ackermann":
            from .ackermann import ackermann_gain

            return assess(method, A, B, ackermann_gain(A, B, poles), poles)
        if method == "direct":
            from .direct import direct_placement

            return direct_placement(A, B, poles, q=q, objective=objective)
        if method == "modal":
            from .modal import modal_placement

            return modal_placement(A, B, poles)
        from .robust import robust_gain

        K, notes = robust_gain(A, B, poles)
        return assess(method, A, B, K, poles, notes=notes)
