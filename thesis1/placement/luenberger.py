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
from .errors import PlacementError

__all__ = ["luenberger_gain"]


def _placeable(poles: list[complex], n: int, n_bar: int, uncontrollable: np.ndarray
               ) -> tuple[complex, ...]:
    if len(poles) == n_bar:
        return tuple(poles)
    if len(poles) != n:
        raise PlacementError(f"luenberger: expected {n_bar} poles for the controllable part, "
                             f"got {len(poles)}")
    for z in uncontrollable:
        j = min(range(len(poles)), key=lambda k: abs(poles[k] - z))
        poles.pop(j)
    return tuple(poles)


def luenberger_gain(A, B, poles, selection: str = "rows"
                    ) -> tuple[np.ndarray, tuple[complex, ...], tuple[str, ...]]:
    """K of u = K x by the companion form.

    Parameters
    ----------
    A : (n, n) array
    B : (n, m) array
    poles : n poles, or the n̄ poles of the controllable part of a partially controllable
        system (§2.4.6)
    selection : {"rows", "columns"}: the crate search scheme

    Returns
    -------
    K : (m, n) array
    placed : the poles actually placed (for a partially controllable system given n poles,
        those left after removing the closest match of each uncontrollable eigenvalue)
    notes : what the user should know (inputs given zero gain)
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n = A.shape[0]
    crate = canonical.crate_search(A, B, selection)
    unc = np.zeros(0, dtype=complex)
    if crate.rank < n:
        P = canonical.selected_controllability_matrix(A, B, crate.indices)
        W1 = canonical.transformation(A, P, crate.indices).complement
        unc = np.linalg.eigvals(canonical.uncontrollable_part(A, W1))
    placed = _placeable([complex(p) for p in poles], n, crate.rank, unc)
    with np.errstate(all="ignore"):
        try:
            design = canonical.companion_design(A, B, placed, selection)
        except np.linalg.LinAlgError as e:
            raise PlacementError(f"luenberger: {e}") from None
    unused = [i + 1 for i, p in enumerate(design.crate.indices) if not p]
    notes = ((f"input(s) {', '.join(map(str, unused))} not selected by the crate search: "
              f"zero gain",) if unused else ())
    return design.K, placed, notes
