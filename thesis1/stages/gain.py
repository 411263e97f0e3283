"""GAIN: A*ₘ − Âₘ, K̂ = B̂ₘ⁻¹ (A*ₘ − Âₘ) (eq. 2.74) and K = K̂ T (eq. 2.76); or K by another
method of chapter 2 (:mod:`thesis1.placement`)."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from .. import canonical
from ..findings import Finding, Severity
from ..placement import PlacementError, place
from .base import Context, StageError
from .com import Com
from .deig import Deig
from .seig import Seig
from .tmat import Tmat

__all__ = ["Gain", "gain"]


@dataclass(frozen=True)
class Gain:
    """GAIN: the difference, K̂ and K of u = K x + v (eq. 2.69)."""

    name: ClassVar[str] = "GAIN"
    difference: np.ndarray
    K_hat: np.ndarray
    K: np.ndarray
    method: str = "luenberger"
    #: what the method reports (Findings)
    notes: tuple[Finding, ...] = ()
    B_m_identity: bool = False
    convention: str = "thesis"
    #: With non-dimensional states (eq. 3.14): K in N per m and per m/s, f = K_physical x,
    #: placing the same poles on the physical A, B; else None.
    K_physical: np.ndarray | None = None
    #: method "output" (§2.2): K₀ (m × p) of u = K₀ y; K = K₀ C.
    K0: np.ndarray | None = None

    @property
    def K_lecture(self) -> np.ndarray:
        """K in the lecture's sign, u = −K x (the negative of the thesis's K)."""
        return -self.K


def gain(ctx: Context) -> Gain:
    """GAIN (:func:`_gain`), and with non-dimensional states (eq. 3.14) K in physical units,
    K_physical = S K D (:meth:`thesis1.system.Scaling.physical_gain`)."""
    g = _gain(ctx)
    sc = ctx.system.scaling
    if sc is None:
        return g
    return replace(g, K_physical=sc.physical_gain(g.K))


def _gain(ctx: Context) -> Gain:
    """GAIN: K̂_c = B̂ₘ⁻¹ (A*ₘ − Âₘ) on the first n̄ columns (eq. 2.74), K̂ = [K̂_c, 0],
    K = K̂ T (eq. 2.76).  Inputs the crate search did not use get zero gain.

    A model whose ``method`` is not "luenberger" gets its K from :func:`thesis1.placement.place`
    (ackermann, direct, modal, robust) instead; K̂ and the difference are then empty and the
    notes say what the method reports (the q chosen, poles it misses)."""
    method = ctx.model.method
    if method != "luenberger":
        try:
            placement = place(method, ctx.system.A, ctx.system.B, ctx.get(Deig).poles,
                              q=ctx.model.direct_q if method == "direct" else None,
                              objective=ctx.model.direct_objective, selection=ctx.model.selection,
                              C=ctx.system.C if method == "output" else None,
                              **({"Q": ctx.model.lqr_Q, "R": ctx.model.lqr_R}
                                 if method == "lqr" else {}))
        except PlacementError as e:
            raise StageError("GAIN", e.code, **e.values) from None
        empty = np.zeros((0, 0))
        K0 = placement.details.get("K0") if method == "output" else None
        return Gain(difference=empty, K_hat=empty, K=placement.K, method=method,
                    notes=(Finding("GAIN", "placement-method", Severity.NOTE,
                                   {"method": method, "output": K0 is not None}),)
                    + tuple(placement.notes),
                    convention=ctx.model.convention, K0=K0)
    c, s, d = ctx.get(Com), ctx.get(Seig), ctx.get(Deig)
    try:
        difference, K_hat = canonical.companion_gain(s.A_rows, s.B_rows, d.desired_rows,
                                                     c.indices)
    except np.linalg.LinAlgError:
        raise StageError("GAIN", "singular-B-m") from None
    m = s.B_rows.shape[1]
    notes = []
    unused = [i + 1 for i in range(m) if not c.indices[i]]
    if unused:
        notes.append(Finding("GAIN", "unused-inputs", Severity.NOTE, {"inputs": tuple(unused)}))
    used = [i for i in range(m) if c.indices[i]]
    Bm = s.B_rows[:, used]
    identity = bool(Bm.size and np.allclose(Bm, np.eye(len(used)), rtol=0, atol=1e-12))
    return Gain(difference=difference, K_hat=K_hat, K=K_hat @ ctx.get(Tmat).T,
                notes=tuple(notes), B_m_identity=identity,
                convention=ctx.model.convention)
