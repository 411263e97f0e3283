"""ABMAT: the oil-film damping coefficients and the state-space matrices A, B (eq. 3.2/3.5,
3.12, 4.2) — built once by :meth:`thesis1.system.System.from_model`; this stage shows them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..bearing import DampingCoefficients
from ..system import System
from .base import Context

__all__ = ["Abmat", "abmat"]


@dataclass(frozen=True)
class Abmat:
    """ABMAT: the damping coefficients (rotors) and the state-space matrices."""

    name: ClassVar[str] = "ABMAT"
    title: ClassVar[str] = "state-space matrices A, B from the oil-film coefficients"
    system: System

    @property
    def A(self) -> np.ndarray:
        return self.system.A

    @property
    def B(self) -> np.ndarray:
        return self.system.B

    @property
    def C(self) -> np.ndarray | None:
        return self.system.C

    @property
    def damping(self) -> DampingCoefficients | None:
        return self.system.damping

    @property
    def state_labels(self) -> tuple[str, ...]:
        return self.system.state_labels

    @property
    def state_units(self) -> tuple[str, ...]:
        return self.system.state_units


def abmat(ctx: Context) -> Abmat:
    """ABMAT: the oil-film coefficients (eq. 3.2/3.5, rotated by eq. 3.12) and A, B (eq. 4.2).

    A general system's A and B are taken as given.  Both come from the context's
    :class:`~thesis1.system.System`, built once when the model was validated.
    """
    return Abmat(system=ctx.system)
