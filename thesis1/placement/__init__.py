"""The pole-placement methods of chapter 2 of the thesis, side by side.

THESIS1 ships one method, the multi-input controllable companion form (§2.4, ``luenberger``).
Chapter 2 explains four more; thesis1 implements them on the same (A, B) and in the same sign
convention (u = K x + v, closed loop A + B K):

============  ==========================================================================
luenberger    §2.4.3–2.4.7: THESIS1's companion form (the engine's stages COM … GAIN)
ackermann     §2.3.1, eq. 2.22: K = −(0 … 0 1) Q⁻¹ Δ(A); single input only
direct        §2.3.3–2.3.4 (Fallside–Seraji): K = q p, p from eq. 2.34 for (A, B q);
              q given, or chosen on the unit sphere (see :func:`thesis1.placement.direct.choose_q`)
modal         §2.3.2, eq. 2.31: the pseudo-inverse modal design (often only approximate)
robust        scipy.signal.place_poles (Tits–Yang), converted to u = K x
output        §2.2, eq. 2.6–2.7: output feedback u = K₀ y, p = rank C poles placed by the
              eigenvector construction (:mod:`thesis1.placement.output`); K = K₀ C
lqr           LQR beside placement: K = −R⁻¹ Bᵀ P, P of the Riccati equation
              (:mod:`thesis1.placement.lqr`); the poles are chosen, not requested
============  ==========================================================================

:func:`place` dispatches to one module per method and returns a :class:`Placement`: K and
what it really achieves — the closed-loop eigenvalues matched to the desired poles, the
relative error of each, ‖K‖ and κ(V).  No method hides a miss: on the thesis rotor the
single-input route (A, B q) is barely controllable and its exact K places the poles only to
about 1e-5 in double precision; the Placement says so.

>>> from thesis1.placement import place
>>> placement = place("ackermann", [[0, 1], [0, 0]], [[0], [1]], [-1, -2])
>>> placement.K                                   # u = K x: the lecture's K = [2, 3], u = −K x
array([[-2., -3.]])
"""

from __future__ import annotations

from dataclasses import replace
from typing import Mapping

import numpy as np

from ..canonical import crate_search, selected_controllability_matrix
from ..choices import DIRECT_OBJECTIVES, METHODS
from ..model.errors import did_you_mean
from ..model.schema import method_not_applicable
from ..poles import PoleSplitError, sort_eigenvalues, split_requested
from .ackermann import ackermann_gain
from .direct import direct_placement
from .errors import PlacementError, _complexes, note
from .luenberger import luenberger_gain
from .lqr import lqr_gain
from .modal import modal_placement
from .output import output_gain
from .result import (Placement, assess, check_system, eigenvector_condition, gain_norm,
                     is_controllable)
from .robust import robust_gain

__all__ = ["METHODS", "Placement", "PlacementError", "place", "assess", "check_system",
           "eigenvector_condition", "gain_norm", "is_controllable", "not_applicable",
           "other_eigenvalues"]

#: METHODS (thesis1.choices, where it is declared once) is the comparison's order.
#: What each method is, in one line (for tables and help texts).
DESCRIPTIONS: Mapping[str, str] = {
    "luenberger": "multi-input controllable companion form, THESIS1 (§2.4)",
    "ackermann": "Ackermann's formula, single input (§2.3.1, eq. 2.22)",
    "direct": "Fallside–Seraji direct design K = q p (§2.3.3–2.3.4, eq. 2.34)",
    "modal": "pseudo-inverse modal control (§2.3.2, eq. 2.31)",
    "robust": "Tits–Yang robust placement (scipy.signal.place_poles)",
    "output": "output feedback u = K0 y, p = rank C poles (§2.2, eq. 2.6–2.7)",
    "lqr": "linear-quadratic regulator K = −R⁻¹ Bᵀ P (the poles chosen, not placed)",
}


def place(method: str, A, B, poles, *, q=None, objective: str = "norm",
          selection: str = "rows", form: str = "companion", C=None, Q=None,
          R=None) -> Placement:
    """K of u = K x + v placing the eigenvalues of A + B K at ``poles``, by ``method``.

    Parameters
    ----------
    method : {"luenberger", "ackermann", "direct", "modal", "robust"}
    A : (n, n) array_like
    B : (n, m) array_like
    poles : n desired poles, closed under conjugation, or — for a partially controllable
        system — the n̄ poles of its controllable part
    q : (m,) array_like, optional
        ``direct`` only: the vector of K = q p (normalised); None chooses it
        (:func:`thesis1.placement.direct.choose_q`).
    objective : {"norm", "condition"}
        ``direct`` only, when q is chosen: minimise ‖K‖ or κ(V).
    selection : {"rows", "columns"}
        ``luenberger`` only: the crate search scheme (§2.4.4).
    form : {"companion", "blocks"}
        ``luenberger`` only: the desired form (:func:`thesis1.canonical.desired_form`).
    C : (p, n) array_like, optional
        ``output`` only (required there): y = C x; ``poles`` are then p = rank C poles, K is
        K₀ C and ``details["K0"]`` holds K₀ (m × p).

    Returns
    -------
    Placement
        Judged against every requested pole: on a partially controllable system given n poles,
        a pole no feedback can reach shows with its true error (and a note), never dropped.

    Notes
    -----
    A partially controllable system (§2.4.6) is split by the orthogonal staircase of the crate
    search: with V = [V₁ W₁] orthonormal, V₁ spanning the controllable subspace,
    Vᵀ A V = [[A₁₁, A₁₂], [0, A₂₂]] and Vᵀ B = [B₁; 0].  Every method places the n̄ poles on
    (A₁₁, B₁); K = [K₁, 0] Vᵀ; the eigenvalues of A₂₂ stay.

    Raises
    ------
    PlacementError
        Unknown method, bad arguments, a wrong pole count, or a method that does not apply
        (one line).
    """
    if method not in METHODS:
        raise PlacementError(f"unknown method {method!r}{did_you_mean(str(method), METHODS)}; "
                             f"methods: {', '.join(METHODS)}")
    if objective not in DIRECT_OBJECTIVES:
        raise PlacementError(f"objective must be 'norm' or 'condition', got {objective!r}")
    if q is not None and method != "direct":
        raise PlacementError(f"q is for method 'direct', not {method!r}")
    if (Q is not None or R is not None) and method != "lqr":
        raise PlacementError(f"Q and R are for method 'lqr', not {method!r}")
    A, B, poles = check_system(A, B, poles)
    n, m = B.shape
    if method == "lqr":                  # the poles are LQR's choice: judged against them
        K = lqr_gain(A, B, Q, R)
        chosen = sort_eigenvalues(np.linalg.eigvals(A + B @ K))
        return assess(method, A, B, K, tuple(chosen),
                      notes=(note("lqr-chose-poles", poles=_complexes(chosen)),))
    if method == "output":
        return _place_output(A, B, C, poles)
    if C is not None:
        raise PlacementError(f"C is for method 'output', not {method!r}")
    reason = not_applicable(method, m, poles)
    if reason:
        raise PlacementError(f"{method}: {reason}")
    crate = crate_search(A, B, selection)
    n_bar = crate.rank
    if n_bar == n and len(poles) != n:
        raise PlacementError(f"{method}: expected {n} poles (one per state), got {len(poles)}")
    if method == "luenberger":
        K, _, notes = luenberger_gain(A, B, poles, selection=selection, form=form, crate=crate)
        return assess(method, A, B, K, poles, notes=notes)
    if n_bar == n:
        return _place_controllable(method, A, B, poles, q, objective)
    # partially controllable: place on the controllable part (A11, B1) of the staircase
    P = selected_controllability_matrix(A, B, crate.indices)
    V = np.linalg.qr(P, mode="complete")[0] if n_bar else np.eye(n)
    A_bar, B_bar = V.T @ A @ V, V.T @ B
    A11, B1, A22 = A_bar[:n_bar, :n_bar], B_bar[:n_bar], A_bar[n_bar:, n_bar:]
    unc = sort_eigenvalues(np.linalg.eigvals(A22))
    try:
        requested = split_requested(poles, n_bar, unc)
    except PoleSplitError as e:
        raise PlacementError(f"{method}: {e}", "placement-poles",
                             method=method, split=e.code, **e.values) from None
    if n_bar:
        reduced = _place_controllable(method, A11, B1, requested.placed, q, objective)
        K1, reduced_notes, q_used, details = reduced.K, reduced.notes, reduced.q, reduced.details
    else:
        K1, reduced_notes, q_used, details = np.zeros((m, 0)), (), None, {}
    K = np.hstack([K1, np.zeros((m, n - n_bar))]) @ V.T
    notes = (note("placed-on-controllable-part", rank=n_bar, n=n, uncontrollable=_complexes(unc)),)
    if requested.unreachable:
        notes += (note("unreachable-by-feedback", poles=_complexes(requested.unreachable)),)
    return assess(method, A, B, K, poles, q=q_used, notes=notes + tuple(reduced_notes),
                  details=details)


#: Why a method does not apply (ackermann with m > 1, robust with a pole repeated more than
#: rank B times or beyond 96 states), or None: the model layer's own check, also used at load.
not_applicable = method_not_applicable


def _place_output(A, B, C, poles) -> Placement:
    """Output feedback (§2.2): K₀ from :func:`thesis1.placement.output.output_gain`, K = K₀ C,
    judged on the p poles asked; the other n − p eigenvalues named in a note."""
    if C is None:
        raise PlacementError("output: needs the output matrix C (u = K₀ y = K₀ C x, eq. 2.6)")
    try:
        C = np.array(C, dtype=float)
    except (TypeError, ValueError) as e:
        raise PlacementError(f"output: C must be numeric: {e}") from None
    if C.ndim != 2 or C.shape[1] != A.shape[0]:
        raise PlacementError(f"output: C must have {A.shape[0]} columns, got shape {C.shape}")
    with np.errstate(all="ignore"):
        K0, cond = output_gain(A, B, C, poles)
    K = K0 @ C
    placed = assess("output", A, B, K, poles, details={"K0": K0, "condition_CV": cond})
    others = other_eigenvalues(np.linalg.eigvals(A + B @ K), placed.eigenvalues)
    return replace(placed, notes=(note("output-places-p", p=len(poles), n=int(A.shape[0]),
                                       others=_complexes(others)),))


def other_eigenvalues(eigenvalues, matched) -> np.ndarray:
    """The eigenvalues left once each of ``matched`` (a subset, as match_poles returns it) is
    taken out once, slowest first."""
    rest = list(np.asarray(eigenvalues, dtype=complex))
    for z in np.asarray(matched, dtype=complex):
        if rest:
            j = int(np.argmin([abs(r - z) for r in rest]))
            rest.pop(j)
    return sort_eigenvalues(np.asarray(rest, dtype=complex))


def _place_controllable(method: str, A, B, poles, q, objective) -> Placement:
    with np.errstate(all="ignore"):
        if method == "ackermann":
            return assess(method, A, B, ackermann_gain(A, B, poles), poles)
        if method == "direct":
            return direct_placement(A, B, poles, q=q, objective=objective)
        if method == "modal":
            return modal_placement(A, B, poles)
        K, notes = robust_gain(A, B, poles)
        return assess(method, A, B, K, poles, notes=notes)
