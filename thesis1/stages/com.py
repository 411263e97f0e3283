"""COM: the controllability matrix Q, the crate search for the indices p_i, and P
(eq. 2.53–2.57); the uncontrollable eigenvalues of a partially controllable system (§2.4.6)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from .. import canonical
from ..numbers import pole_text
from ..poles import CONDITION_WARNING, complex_pair, digits_at_risk
from .base import Context, Kind, Section, as_lists

__all__ = ["Com", "com", "ROBUST_HINT", "BLOCKS_HINT", "companion_method", "accuracy_hint"]

ROBUST_HINT = 'try method = "robust"'
BLOCKS_HINT = 'try desired_form = "blocks", then method = "robust"'


@dataclass(frozen=True)
class Com:
    """COM: the controllability matrix, the crate search and P."""

    name: ClassVar[str] = "COM"
    title: ClassVar[str] = "controllability matrix and the selected vectors P"
    Q: np.ndarray
    crate: canonical.Crate
    P: np.ndarray
    uncontrollable_eigenvalues: np.ndarray
    condition_P: float
    complement: np.ndarray
    warnings: tuple[str, ...] = ()

    @property
    def indices(self) -> tuple[int, ...]:
        return self.crate.indices

    @property
    def rank(self) -> int:
        return self.crate.rank

    @property
    def controllable(self) -> bool:
        return self.rank == self.Q.shape[0]

    def summary(self) -> str:
        s = f"COM: controllability indices ({', '.join(map(str, self.indices))}), rank {self.rank}"
        if not self.controllable:
            s += (f" — partially controllable; uncontrollable: "
                  f"{pole_text(self.uncontrollable_eigenvalues)}")
        return s

    def sections(self) -> list[Section]:
        out = [Section("CONTROLLABILITY MATRIX (B,BA,..(B1,B2)", self.Q),
               Section(f"CRATE SEARCH BY {self.crate.selection.upper()}", self.crate, Kind.CRATE),
               Section("SELECTED CONTROLLABILITY MATRIX", self.P)]
        if not self.controllable:
            n = self.Q.shape[0]
            out.append(Section("PARTIALLY CONTROLLABLE",
                               f"only {self.rank} of {n} states are controllable; "
                               f"these eigenvalues cannot be moved:", Kind.TEXT))
            out.append(Section("UNCONTROLLABLE EIGENVALUES", self.uncontrollable_eigenvalues,
                               Kind.EIGENVALUES))
        return out + [Section.warning(w) for w in self.warnings]

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"Q": as_lists(self.Q), "indices": list(self.indices),
                             "rank": self.rank, "selection": self.crate.selection,
                             "crate": [list(r) for r in self.crate.cells], "P": as_lists(self.P),
                             "condition_P": self.condition_P}
        if not self.controllable:
            d["uncontrollable_eigenvalues"] = [complex_pair(z)
                                               for z in self.uncontrollable_eigenvalues]
        return d


def companion_method(ctx: Context) -> bool:
    """True when K comes from the companion form (T matters), i.e. method "luenberger"."""
    return ctx.model.method == "luenberger"


def accuracy_hint(ctx: Context) -> str:
    """What to try when digits are lost: the block desired form first (if not in use), then
    the robust method."""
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
    warnings: tuple[str, ...] = ()
    if P.shape[1] and companion_method(ctx) and not cond <= CONDITION_WARNING:
        warnings = (f"COM: cond(P) = {cond:.1e}: the selected controllability vectors are "
                    f"nearly dependent and the companion form may lose up to "
                    f"{digits_at_risk(cond)} digits; {accuracy_hint(ctx)}",)
    return Com(Q=canonical.controllability_matrix(A, B), crate=crate, P=P,
               uncontrollable_eigenvalues=unc, condition_P=cond, complement=W1,
               warnings=warnings)
