"""EIGEN: the open-loop eigenvalues (IMSL's EIGRF in THESIS1) and the modes as §4.1.1 reads them."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, Sequence

import numpy as np

from ..poles import Stability, damping_ratio, sort_order, stability
from ..step_info import pole_settling_time
from .base import Context

__all__ = ["Mode", "Eigen", "eigen", "modes"]


@dataclass(frozen=True)
class Mode:
    """One eigenvalue read as a mode (§4.1.1): ωn, ζ, time constant, 2 % settling time."""

    eigenvalue: complex
    natural_frequency: float
    damping_ratio: float
    time_constant: float
    settling_time: float
    direction: str


def modes(A: np.ndarray, directions: Sequence[str]) -> list[Mode]:
    """The modes of A, slowest first.

    ``directions[i]`` names the direction state i belongs to (for the rotor "x", "x", "y",
    "y"); a mode is given the direction whose states carry the largest part of its eigenvector.
    """
    values, vectors = np.linalg.eig(np.asarray(A, dtype=float))
    order = sort_order(values)
    names = list(dict.fromkeys(directions))
    member = np.array([[d == name for d in directions] for name in names], dtype=float)
    out = []
    for i in order:
        lam = complex(values[i])
        weight = member @ (np.abs(vectors[:, i]) ** 2)
        wn = abs(lam)
        sigma = -lam.real
        zeta = damping_ratio(lam)
        tc = 1.0 / sigma if sigma != 0 else math.inf
        out.append(Mode(eigenvalue=lam, natural_frequency=wn, damping_ratio=zeta,
                        time_constant=tc if tc > 0 else math.inf,
                        settling_time=pole_settling_time(lam),
                        direction=names[int(np.argmax(weight))]))
    return out


@dataclass(frozen=True)
class Eigen:
    """EIGEN: the eigenvalues of A and their modes."""

    name: ClassVar[str] = "EIGEN"
    eigenvalues: np.ndarray
    modes: tuple[Mode, ...]
    open_loop_stability: Stability

    @property
    def settling_times(self) -> dict[str, float]:
        """2 % settling time of each direction: that of its slowest mode (4/|σ|)."""
        out: dict[str, float] = {}
        for mode in self.modes:
            out[mode.direction] = max(out.get(mode.direction, 0.0), mode.settling_time)
        return out

    @property
    def stability(self) -> str:
        """"asymptotically stable", "marginally stable" or "unstable" (:func:`thesis1.poles.stability`)."""
        return self.open_loop_stability.verdict

    @property
    def stable(self) -> bool:
        """Asymptotically stable (a rigid-body double zero is not)."""
        return self.stability == "asymptotically stable"


def eigen(ctx: Context) -> Eigen:
    """EIGEN: eigenvalues of A, and per mode ωn, ζ, time constant, 2 % settling time (4/|σ|)
    and the direction it belongs to, as §4.1.1 reads them by hand."""
    ms = modes(ctx.system.A, ctx.system.directions)
    values = np.array([m.eigenvalue for m in ms], dtype=complex)
    return Eigen(eigenvalues=values, modes=tuple(ms),
                 open_loop_stability=stability(ctx.system.A, values))
