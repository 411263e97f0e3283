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

from typing import Mapping

import numpy as np

from ..models import did_you_mean
from .errors import PlacementError
from .result import (Placement, assess, check_system, eigenvector_condition, gain_norm,
                     is_controllable, require_controllable)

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
        (:func:`thesis1.placement.direct.choose_q`).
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
    require_controllable(method, A, B)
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
