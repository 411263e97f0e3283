"""DEIG: the desired companion matrix (eq. 2.71) and its rows k_i."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from .. import canonical
from ..poles import complex_pair, pole_text
from .base import Context, Section, StageError, as_lists
from .com import Com
from .seig import Seig

__all__ = ["Deig", "deig", "placeable_poles"]


@dataclass(frozen=True)
class Deig:
    """DEIG: the poles to place, their characteristic coefficients, A* and its rows k_i."""

    name: ClassVar[str] = "DEIG"
    title: ClassVar[str] = "the desired companion matrix"
    poles: tuple[complex, ...]
    coefficients: np.ndarray
    desired: np.ndarray
    desired_rows: np.ndarray

    def summary(self) -> str:
        return f"DEIG: desired poles {pole_text(self.poles)}"

    def sections(self) -> list[Section]:
        return [Section("DESIRED MATRIX", self.desired),
                Section("COEFFICIENT OF DESIRED MATRIX", self.desired_rows)]

    def to_json(self) -> dict[str, Any]:
        return {"poles": [complex_pair(p) for p in self.poles],
                "coefficients": np.asarray(self.coefficients, dtype=float).tolist(),
                "desired": as_lists(self.desired), "desired_rows": as_lists(self.desired_rows)}


def placeable_poles(ctx: Context) -> tuple[complex, ...]:
    """The n̄ poles to place: all of them, or — for a partially controllable system given n
    poles — those left after removing the closest match of each uncontrollable eigenvalue."""
    c = ctx.get(Com)
    poles = list(ctx.poles)
    if len(poles) == c.rank:
        return tuple(poles)
    if len(poles) != c.Q.shape[0]:
        raise StageError(f"expected {c.rank} poles for the controllable part, got {len(poles)}")
    for z in c.uncontrollable_eigenvalues:
        j = min(range(len(poles)), key=lambda k: abs(poles[k] - z))
        poles.pop(j)
    return tuple(poles)


def deig(ctx: Context) -> Deig:
    """DEIG: the desired companion matrix of eq. 2.71 (degree n̄) and its rows k_i."""
    poles = placeable_poles(ctx)
    AD = canonical.companion_matrix(poles) if poles else np.zeros((0, 0))
    rows = ctx.get(Seig).rows
    return Deig(poles=poles, coefficients=canonical.characteristic_coefficients(poles),
                desired=AD, desired_rows=AD[[k - 1 for k in rows], :])
