"""What a placement achieves (:class:`Placement`, :func:`assess`) and the checks every method
shares (:func:`check_system`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

from ..canonical import controllability_indices
from ..poles import match_poles, missing_conjugate
from .errors import PlacementError

__all__ = ["Placement", "assess", "check_system", "eigenvector_condition", "gain_norm",
           "is_controllable"]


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
    notes: tuple[Any, ...] = ()  # Findings (thesis1.findings) of GAIN
    details: Mapping[str, Any] = field(default_factory=dict)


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
    p = missing_conjugate(poles)
    if p is not None:
        raise PlacementError(f"the poles are not closed under conjugation: {p} has no "
                             f"partner {p.conjugate()}")
    return A, B, poles


def is_controllable(A: np.ndarray, B: np.ndarray) -> bool:
    """(A, B) completely controllable, by the engine's crate search (§2.4.4) and its
    tolerance."""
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

