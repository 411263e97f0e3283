"""SEIG: the rows k_i of Â and B̂ — all that the companion form depends on (eq. 2.73)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .. import canonical
from .atra import Atra
from .base import Context
from .com import Com

__all__ = ["Seig", "seig"]


@dataclass(frozen=True)
class Seig:
    """SEIG: Âₘ and B̂ₘ, the rows k_i = p_1 + … + p_i of Â and B̂."""

    name: ClassVar[str] = "SEIG"
    rows: tuple[int, ...]
    A_rows: np.ndarray
    B_rows: np.ndarray


def seig(ctx: Context) -> Seig:
    """SEIG: rows k_i of Â and B̂ (Âₘ, B̂ₘ of eq. 2.73)."""
    rows = canonical.companion_rows(ctx.get(Com).indices)
    at = ctx.get(Atra)
    idx = [k - 1 for k in rows]
    return Seig(rows=rows, A_rows=at.A_hat[idx, :], B_rows=at.B_hat[idx, :])
