"""The System: what every stage, presenter and analysis works on.

A model (:mod:`thesis1.model`) is what the user wrote: a rotor (INTER 1–8) or the matrices of
a general system.  :func:`System.from_model` is the one place that tells the two apart; after it,
nothing branches on "is it a rotor?":

* A, B (and C), the state labels, units and directions (for the rotor (x, ẋ, y, ẏ), the x and y
  directions of §4.1.1);
* for a rotor, its damping coefficients (ABMAT's first table);
* THESIS1's RUN1/RUN2 defaults (dt, steps, x0), which differ between rotors and general systems.

Validation builds the System once (:func:`thesis1.model.build_model`) and the pipeline uses that
same object, so A, B and the crate search are not computed twice.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .bearing import DampingCoefficients, damping_coefficients, state_matrices
from .canonical import Crate, crate_search, uncontrollable_subspace

__all__ = ["System", "RunPlan"]


@dataclass(frozen=True)
class RunPlan:
    """How RUN1 or RUN2 samples the response: step, number of steps, start."""

    dt: float
    steps: int
    x0: np.ndarray


@dataclass(frozen=True, eq=False)
class System:
    """A linear system ẋ = A x + B u (y = C x) with the names of its states.

    Attributes
    ----------
    A, B : (n, n), (n, m) float arrays
    C : (p, n) float array or None
    state_labels, state_units : one per state (the rotor: x, x', y, y' in m, m/s)
    directions : the direction each state belongs to (a mode is assigned the direction whose
        states carry most of its eigenvector, §4.1.1)
    input_units : one per input (the rotor: N)
    damping : the squeeze-film damping coefficients of a rotor (eq. 3.2/3.5, 3.12), else None
    run1, run2 : THESIS1's defaults for RUN1 and RUN2 (before the model's own settings)
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray | None
    state_labels: tuple[str, ...]
    state_units: tuple[str, ...]
    directions: tuple[str, ...]
    input_units: tuple[str, ...]
    damping: DampingCoefficients | None
    run1: RunPlan
    run2: RunPlan
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    def crate(self, selection: str = "rows") -> Crate:
        """The crate search of (A, B) (§2.4.4), computed once per selection: validation (the
        pole count against n̄) and COM use the same one."""
        if selection not in self._cache:
            with np.errstate(all="ignore"):
                self._cache[selection] = crate_search(self.A, self.B, selection)
        return self._cache[selection]

    def uncontrollable(self, selection: str = "rows") -> tuple[np.ndarray, np.ndarray]:
        """W₁ and the uncontrollable eigenvalues (:func:`thesis1.canonical.uncontrollable_subspace`)
        of :meth:`crate`'s search, computed once: validation (the partial-controllability split)
        and COM use the same ones."""
        key = ("uncontrollable", selection)
        if key not in self._cache:
            with np.errstate(all="ignore"):
                self._cache[key] = uncontrollable_subspace(self.A, self.B,
                                                            self.crate(selection).indices)
        return self._cache[key]

    @property
    def n(self) -> int:
        """The number of states."""
        return self.A.shape[0]

    @property
    def m(self) -> int:
        """The number of inputs."""
        return self.B.shape[1]

    @property
    def outputs(self) -> int:
        """The number of outputs (0 without C)."""
        return 0 if self.C is None else self.C.shape[0]

    @classmethod
    def from_model(cls, model) -> "System":
        """The System of a :class:`thesis1.model.Model` — the one rotor-vs-(A, B) branch.

        A rotor's A and B are eq. 4.2 with the damping of eq. 3.2 (or 3.5) rotated by
        eq. 3.12 (ABMAT); a general system's are taken as given.
        """
        C = np.array(model.C, dtype=float) if model.C is not None else None
        rotor = model.rotor
        if rotor is not None:
            with np.errstate(all="ignore"):
                damping = damping_coefficients(rotor)
                A, B = state_matrices(rotor, damping)
            c, phi = rotor.clearance, rotor.attitude_angle_rad
            # THESIS1 starts RUN1 from (c sin φ, 0, c cos φ, 0) and RUN2 from
            # (c cos φ, 0, c sin φ, 0): its own swap of sin and cos, kept (README).
            start1 = np.array([c * math.sin(phi), 0.0, c * math.cos(phi), 0.0])
            start2 = np.array([c * math.cos(phi), 0.0, c * math.sin(phi), 0.0])
            return cls(A=A, B=B, C=C, state_labels=("x", "x'", "y", "y'"),
                       state_units=("m", "m/s", "m", "m/s"), directions=("x", "x", "y", "y"),
                       input_units=("N", "N"), damping=damping,
                       run1=RunPlan(0.01, 30, start1), run2=RunPlan(0.1, 5000, start2))
        A = np.array(model.A, dtype=float)
        B = np.array(model.B, dtype=float)
        n, m = B.shape
        labels = tuple(f"x{i + 1}" for i in range(n))
        e1 = np.zeros(n)
        e1[0] = 1.0
        tracking = model.run2.reference is not None
        return cls(A=A, B=B, C=C, state_labels=labels, state_units=("",) * n,
                   directions=labels, input_units=("",) * m, damping=None,
                   run1=RunPlan(0.05, 200, e1),
                   run2=RunPlan(0.05, 200, np.zeros(n) if tracking else e1))
