"""ATRA: the companion form Â = T A T⁻¹, B̂ = T B (eq. 2.58, 2.64–2.65)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from .. import canonical
from .base import Context, Section, as_lists
from .tmat import Tmat

__all__ = ["Atra", "atra"]


@dataclass(frozen=True)
class Atra:
    """ATRA: Â and B̂."""

    name: ClassVar[str] = "ATRA"
    title: ClassVar[str] = "the companion form Â = T A T⁻¹, B̂ = T B"
    A_hat: np.ndarray
    B_hat: np.ndarray

    def summary(self) -> str:
        return "ATRA: Â = T A T⁻¹ and B̂ = T B in companion form"

    def sections(self) -> list[Section]:
        return [Section("A-TFORMED MATRIX (A*T*AINV)", self.A_hat),
                Section("B-TFORMED MATRIX", self.B_hat)]

    def to_json(self) -> dict[str, Any]:
        return {"A_hat": as_lists(self.A_hat), "B_hat": as_lists(self.B_hat)}


def atra(ctx: Context) -> Atra:
    """ATRA: Â = T A T⁻¹ and B̂ = T B (eq. 2.58)."""
    A_hat, B_hat = canonical.transformed_system(ctx.system.A, ctx.system.B, ctx.get(Tmat).T)
    return Atra(A_hat=A_hat, B_hat=B_hat)
