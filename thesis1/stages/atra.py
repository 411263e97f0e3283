"""ATRA: the companion form Â = T A T⁻¹, B̂ = T B (eq. 2.58, 2.64–2.65)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .. import canonical
from .base import Context
from .tmat import Tmat

__all__ = ["Atra", "atra"]


@dataclass(frozen=True)
class Atra:
    """ATRA: Â and B̂."""

    name: ClassVar[str] = "ATRA"
    A_hat: np.ndarray
    B_hat: np.ndarray


def atra(ctx: Context) -> Atra:
    """ATRA: Â = T A T⁻¹ and B̂ = T B (eq. 2.58)."""
    A_hat, B_hat = canonical.transformed_system(ctx.system.A, ctx.system.B, ctx.get(Tmat).T)
    return Atra(A_hat=A_hat, B_hat=B_hat)
