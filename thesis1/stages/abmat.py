"""ABMAT: the oil-film damping coefficients and the state-space matrices A, B (eq. 3.2/3.5,
3.12, 4.2) — built once by :meth:`thesis1.system.System.from_model`; this stage shows them."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..bearing import DampingCoefficients
from ..system import System, nondimensional_scaling, scaling_frequency
from .base import Context

__all__ = ["Abmat", "abmat"]


@dataclass(frozen=True)
class Abmat:
    """ABMAT: the damping coefficients (rotors) and the state-space matrices."""

    name: ClassVar[str] = "ABMAT"
    system: System
    #: cond(A) (2-norm) of the A the stages use.
    condition_A: float = math.nan
    #: A rotor's cond(A) in m, m/s and in eq. 3.14's non-dimensional states (the lecture's
    #: "does normalisation matter?"), whichever states it runs in; None for a general system.
    condition_A_physical: float | None = None
    condition_A_nondimensional: float | None = None
    #: ω of the non-dimensional states (rad/s), for a rotor.
    reference_frequency: float | None = None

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
    system = ctx.system
    cond = _condition(system.A)
    rotor = getattr(ctx.model, "rotor", None)
    if rotor is None:
        return Abmat(system=system, condition_A=cond)
    sc = system.scaling
    if sc is None and scaling_frequency(rotor.clearance, rotor.mass, rotor.spring_stiffness,
                                        rotor.reference_frequency) is None:
        return Abmat(system=system, condition_A=cond)    # no ω to scale by (k_s = 0 …)
    if sc is None:                   # physical states: the non-dimensional A for comparison
        sc = nondimensional_scaling(rotor, system.A, system.B.shape[1])
        physical, nondim = cond, _condition(sc.states_of(system.A))
    else:
        physical, nondim = _condition(sc.A), cond
    return Abmat(system=system, condition_A=cond, condition_A_physical=physical,
                 condition_A_nondimensional=nondim, reference_frequency=sc.omega)


def _condition(A: np.ndarray) -> float:
    """cond(A) in the 2-norm (inf when A is singular or not finite)."""
    with np.errstate(all="ignore"):
        try:
            c = float(np.linalg.cond(A))
        except np.linalg.LinAlgError:
            return math.inf
    return c if math.isfinite(c) else math.inf
