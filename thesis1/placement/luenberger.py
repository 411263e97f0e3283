"""THESIS1's method: the multi-input controllable companion form (§2.4.3–2.4.7).

Nothing is re-implemented here: :func:`luenberger_gain` is
:func:`thesis1.canonical.companion_design`, composed of the very functions the stages COM, TMAT,
ATRA, SEIG, DEIG and GAIN call, so that the K it returns is, bit for bit, the K of
``thesis1 run``: the crate search for the controllability indices (§2.4.4), T of eq. 2.63,
Â = T A T⁻¹ (eq. 2.58), and K̂ = B̂ₘ⁻¹ (A*ₘ − Âₘ) (eq. 2.74), K = K̂ T (eq. 2.76).
"""

from __future__ import annotations

import numpy as np

from .. import canonical
from ..findings import Finding
from ..poles import PoleSplitError, split_requested
from .errors import PlacementError, _complexes, note

__all__ = ["luenberger_gain"]


def luenberger_gain(A, B, poles, selection: str = "rows", form: str = "companion",
                    crate: canonical.Crate | None = None) -> tuple[np.ndarray, tuple[complex, ...], tuple[str, ...]]:
    """K of u = K x by the companion form.

    Parameters
    ----------
    A : (n, n) array
    B : (n, m) array
    poles : n poles, or the n̄ poles of the controllable part of a partially controllable
        system (§2.4.6)
    selection : {"rows", "columns"}: the crate search scheme
    form : {"companion", "blocks"}: the desired form (:func:`thesis1.canonical.desired_form`)
    crate : the crate search of (A, B), when the caller has made it already

    Returns
    -------
    K : (m, n) array
    placed : the poles given to the controllable part (:func:`thesis1.poles.split_requested`:
        for a partially controllable system given n poles, those an uncontrollable eigenvalue
        does not already meet)
    notes : what the user should know (inputs given zero gain, poles that cannot be reached)
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n = A.shape[0]
    if crate is None:
        crate = canonical.crate_search(A, B, selection)
    _, unc = canonical.uncontrollable_subspace(A, B, crate.indices)
    try:
        requested = split_requested(poles, crate.rank, unc)
    except PoleSplitError as e:
        raise PlacementError(f"luenberger: {e}", "placement-poles",
                             method="luenberger", split=e.code, **e.values) from None
    with np.errstate(all="ignore"):
        try:
            design = canonical.companion_design(A, B, requested.placed, selection, form=form,
                                                crate=crate)
        except np.linalg.LinAlgError as e:
            raise PlacementError(f"luenberger: {e}") from None
    unused = [i + 1 for i, p in enumerate(design.crate.indices) if not p]
    notes: tuple[Finding, ...] = ((note("unused-inputs", inputs=tuple(unused)),)
                                  if unused else ())
    if crate.rank < n:
        notes += (note("placed-on-controllable-part", rank=int(crate.rank), n=int(n),
                       uncontrollable=_complexes(unc)),)
    if requested.unreachable:
        notes += (note("unreachable-by-feedback", poles=_complexes(requested.unreachable)),)
    return design.K, requested.placed, notes
