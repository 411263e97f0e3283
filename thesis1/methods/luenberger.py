"""THESIS1's method: the multi-input controllable companion form (§2.4.3–2.4.7).

Nothing is re-implemented here: :func:`luenberger_gain` runs the engine's own stages COM, TMAT,
ATRA, SEIG, DEIG and GAIN (:mod:`thesis1.stages`) on a bare (A, B), so that the K it returns
is, bit for bit, the K of ``thesis1 run``: the crate search for the controllability indices
(§2.4.4), T of eq. 2.63, Â = T A T⁻¹ (eq. 2.58), and K̂ = B̂_m⁻¹ (A*_m − Â_m) (eq. 2.74),
K = K̂ T (eq. 2.76).
"""

from __future__ import annotations

import numpy as np

from . import PlacementError

__all__ = ["luenberger_gain", "STAGES"]

#: The stages of the companion-form construction, in THESIS1's order.
STAGES = ("COM", "TMAT", "ATRA", "SEIG", "DEIG", "GAIN")


def luenberger_gain(A, B, poles, selection: str = "rows"
                    ) -> tuple[np.ndarray, tuple[complex, ...], tuple[str, ...]]:
    """K of u = K x by the engine's stages COM … GAIN.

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
    placed : the poles actually placed (DEIG's: for a partially controllable system given n
        poles, those left after removing the closest match of each uncontrollable eigenvalue)
    notes : GAIN's notes
    """
    from ..models import Model
    from ..stages import Abmat, Context, PIPELINE, StageError

    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n = A.shape[0]
    poles = tuple(complex(p) for p in poles)
    model = Model(name="(A, B)", pole_sets=(poles,), A=tuple(map(tuple, A.tolist())),
                  B=tuple(map(tuple, B.tolist())), selection=selection, method="luenberger")
    labels = tuple(f"x{i + 1}" for i in range(n))
    ctx = Context(model=model, poles=poles).with_result(
        Abmat(A=A, B=B, C=None, damping=None, state_labels=labels, state_units=("",) * n))
    stages = dict(PIPELINE)
    with np.errstate(all="ignore"):
        for name in STAGES:
            try:
                ctx = ctx.with_result(stages[name](ctx))
            except (StageError, np.linalg.LinAlgError) as e:
                raise PlacementError(f"luenberger: {name}: {e}") from None
    return ctx["GAIN"].K, ctx["DEIG"].poles, ctx["GAIN"].notes
