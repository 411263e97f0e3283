"""INV, TTRA and TMAT: P⁻¹, the rows e_i (eq. 2.61–2.62) and the transformation T (eq. 2.63)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .. import canonical
from ..findings import Finding, Severity
from ..poles import CONDITION_WARNING, digits_at_risk
from .base import Context
from .com import Com, accuracy_hint, companion_method

__all__ = ["Tmat", "tmat"]


@dataclass(frozen=True)
class Tmat:
    """INV, TTRA and TMAT: P⁻¹, the rows e_i and T."""

    name: ClassVar[str] = "TMAT"
    P_inverse: np.ndarray
    e: np.ndarray
    T: np.ndarray
    condition_T: float
    warnings: tuple[Finding, ...] = ()


def tmat(ctx: Context) -> Tmat:
    """INV, TTRA, TMAT: P⁻¹, the rows e_i = row k_i of P⁻¹ (eq. 2.62), and T (eq. 2.63),
    completed by W₁ᵀ for a partially controllable system (eq. 2.66–2.67)."""
    c = ctx.get(Com)
    tr = canonical.transformation(ctx.system.A, c.P, c.indices)
    cond = float(np.linalg.cond(tr.T))
    warnings: tuple[Finding, ...] = ()
    if companion_method(ctx) and not cond <= CONDITION_WARNING:
        warnings = (Finding("TMAT", "ill-conditioned-T", Severity.WARNING,
                            {"cond": cond, "digits": digits_at_risk(cond),
                             "hint": accuracy_hint(ctx)}),)
    return Tmat(P_inverse=tr.P_inverse, e=tr.e, T=tr.T, condition_T=cond, warnings=warnings)
