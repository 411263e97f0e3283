"""COM: the controllability matrix Q, the crate search for the indices p_i, and P
(eq. 2.53–2.57); the uncontrollable eigenvalues of a partially controllable system (§2.4.6)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .. import canonical
from ..findings import Finding, Severity
from ..poles import CONDITION_WARNING, digits_at_risk
from .base import Context

__all__ = ["Com", "com", "ROBUST_HINT", "BLOCKS_HINT", "companion_method", "accuracy_hint"]

#: What :func:`accuracy_hint` advises, by name (the words are the presenters'): the robust
#: method, or the block desired form first and then the robust method.
ROBUST_HINT = "robust"
BLOCKS_HINT = "blocks"


@dataclass(frozen=True)
class Com:
    """COM: the controllability matrix, the crate search and P."""

    name: ClassVar[str] = "COM"
    Q: np.ndarray
    crate: canonical.Crate
    P: np.ndarray
    uncontrollable_eigenvalues: np.ndarray
    condition_P: float
    complement: np.ndarray
    warnings: tuple[Finding, ...] = ()

    @property
    def indices(self) -> tuple[int, ...]:
        return self.crate.indices

    @property
    def rank(self) -> int:
        return self.crate.rank

    @property
    def controllable(self) -> bool:
        return self.rank == self.Q.shape[0]


def companion_method(ctx: Context) -> bool:
    """True when K comes from the companion form (T matters), i.e. method "luenberger"."""
    return ctx.model.method == "luenberger"


def accuracy_hint(ctx: Context) -> str:
    """What to try when digits are lost, by name: :data:`BLOCKS_HINT` (the block desired form
    first, if not in use, then the robust method) or :data:`ROBUST_HINT`."""
    if companion_method(ctx) and ctx.model.desired_form != "blocks":
        return BLOCKS_HINT
    return ROBUST_HINT


def com(ctx: Context) -> Com:
    """COM: Q = [B, AB, …], the crate search for the indices p_i (§2.4.4), and P (eq. 2.55).

    For a partially controllable system (§2.4.6) P has n̄ < n columns and the eigenvalues of
    the uncontrollable part W₁ᵀ A W₁ are listed.
    """
    A, B = ctx.system.A, ctx.system.B
    crate = ctx.system.crate(ctx.model.selection)          # the one validation used
    P = canonical.selected_controllability_matrix(A, B, crate.indices)
    W1, unc = ctx.system.uncontrollable(ctx.model.selection)
    cond = float(np.linalg.cond(P)) if P.shape[1] else math.inf
    warnings: tuple[Finding, ...] = ()
    if P.shape[1] and companion_method(ctx) and not cond <= CONDITION_WARNING:
        warnings = (Finding("COM", "ill-conditioned-P", Severity.WARNING,
                            {"cond": cond, "digits": digits_at_risk(cond),
                             "hint": accuracy_hint(ctx)}),)
    return Com(Q=canonical.controllability_matrix(A, B), crate=crate, P=P,
               uncontrollable_eigenvalues=unc, condition_P=cond, complement=W1,
               warnings=warnings)
