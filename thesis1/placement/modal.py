"""Modal control by the pseudo-inverse (§2.3.2).

With M the modal matrix of A (eq. 2.24), z = M⁻¹ x decouples the plant: ż = Λ z + B_n u,
Λ = M⁻¹ A M = diag(λ_i) (eq. 2.26–2.27), B_n = M⁻¹ B.  Asking the closed loop to keep the
modes and move only the eigenvalues, Λ + B_n K M = Λ' (eq. 2.28–2.29), gives

    K = (B_nᴴ B_n)⁻¹ B_nᴴ (Λ' − Λ) M⁻¹                               (eq. 2.31)

the pseudo-inverse solution, because B_n (n × m) cannot be inverted for m < n.  It is exact
only when B_n (Λ' − Λ) lies in the range of B_n — in general it is not, and the poles of
A + B K land near, not on, the desired ones: :func:`modal_placement` says where each lands.

The pairing of Λ' with Λ matters.  The thesis notes that "the desired closed-loop eigenvalues
must be in the same form with the open-loop eigenvalues" for K to be real: each open-loop
complex pair is given a desired complex pair, each real eigenvalue a real pole, slowest with
slowest.  When the forms differ (e.g. four real poles for the rotor's two complex pairs) K
comes out complex; its real part is then the best real K in the same weighted least-squares
sense (the weight M⁻ᴴ M⁻¹ is real for a conjugate-closed M), and the notes say so.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..poles import POLE_WARNING
from .errors import PlacementError, note
from .result import assess

__all__ = ["modal_gain", "pair_poles", "modal_placement", "DIAGONALIZABLE_LIMIT"]

#: M with a larger condition number counts as singular: A is not (numerically) diagonalizable
#: (eq. 2.24).  A defective eigenvalue perturbed by rounding gives κ(M) ≈ 1/√ε ≈ 7e7 or more.
DIAGONALIZABLE_LIMIT = 1e7


def _form_order(values: np.ndarray) -> list[int]:
    """Indices of ``values`` in the order: complex pairs (slowest first, +Im then −Im), then
    the real ones (slowest first)."""
    values = np.asarray(values, dtype=complex)
    scale = max(1.0, float(np.max(np.abs(values)))) if len(values) else 1.0
    real = [i for i, v in enumerate(values) if abs(v.imag) <= 1e-9 * scale]
    upper = [i for i, v in enumerate(values) if v.imag > 1e-9 * scale]
    lower = [i for i, v in enumerate(values) if v.imag < -1e-9 * scale]
    out: list[int] = []
    free = list(lower)
    for i in sorted(upper, key=lambda i: (-values[i].real, values[i].imag)):
        j = min(free, key=lambda j: abs(values[j] - values[i].conjugate()))
        free.remove(j)
        out += [i, j]
    out += free                                     # unpaired (not conjugate-closed)
    out += sorted(real, key=lambda i: -values[i].real)
    return out


def pair_poles(eigenvalues, poles) -> np.ndarray:
    """Λ' of eq. 2.29: the desired pole given to each open-loop eigenvalue, in the order of
    ``eigenvalues`` — complex pairs to complex pairs, real to real, slowest to slowest."""
    eigenvalues = np.asarray(eigenvalues, dtype=complex)
    poles = np.asarray(poles, dtype=complex)
    target = np.empty(len(eigenvalues), dtype=complex)
    target[_form_order(eigenvalues)] = poles[_form_order(poles)]
    return target


def modal_gain(A, B, poles) -> tuple[np.ndarray, np.ndarray, bool]:
    """K of eq. 2.31, its complex form, and whether K had to be taken as its real part.

    Parameters
    ----------
    A : (n, n) array, diagonalizable
    B : (n, m) array
    poles : n desired poles

    Returns
    -------
    K : (m, n) real array, u = K x
    K_complex : (m, n) the pseudo-inverse solution before taking the real part
    realified : True when K_complex was not real (the desired poles differ in form from the
        open-loop eigenvalues)
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    lam, M = np.linalg.eig(A)
    cond = np.linalg.cond(M)
    if not np.isfinite(cond) or cond > DIAGONALIZABLE_LIMIT:
        raise PlacementError(f"modal: A is not diagonalizable (its modal matrix M has condition "
                             f"number {cond:.3g} > {DIAGONALIZABLE_LIMIT:.0e}); eq. 2.24 needs "
                             f"n independent eigenvectors", "modal-not-diagonalizable",
                             cond=float(cond), limit=DIAGONALIZABLE_LIMIT)
    target = pair_poles(lam, poles)
    M_inv = np.linalg.inv(M)
    B_n = M_inv @ B                                         # eq. 2.26
    D = np.diag(target - lam)                               # Λ' − Λ
    K_complex = np.linalg.pinv(B_n) @ D @ M_inv             # eq. 2.31
    scale = max(np.linalg.norm(K_complex), 1e-300)
    realified = bool(np.linalg.norm(K_complex.imag) > 1e-9 * scale)
    return np.real(K_complex), K_complex, realified


def modal_placement(A, B, poles):
    """The :class:`~thesis1.placement.Placement` of eq. 2.31, with a note for each pole that
    lands more than 1e-6 (relative) away from where it was asked."""
    K, _, realified = modal_gain(A, B, poles)
    placement = assess("modal", A, B, K, poles)
    notes = []
    if realified:
        notes.append(note("modal-realified"))
    misses = tuple((complex(d), complex(z), float(e))
                   for d, z, e in zip(placement.poles, placement.eigenvalues, placement.pole_errors)
                   if e > POLE_WARNING)
    if misses:
        notes.append(note("modal-approximate", misses=misses))
    else:
        notes.append(note("modal-places-every-pole"))
    return dataclasses.replace(placement, notes=tuple(notes))
