"""The System: what every stage, presenter and analysis works on.

A model (:mod:`thesis1.model`) is what the user wrote: a rotor (INTER 1–8) or the matrices of
a general system.  :func:`System.from_model` is the one place that tells the two apart; after it,
nothing branches on "is it a rotor?":

* A, B (and C), the state labels, units and directions (for the rotor (x, ẋ, y, ẏ), the x and y
  directions of §4.1.1);
* for a rotor, its damping coefficients (ABMAT's first table);
* THESIS1's RUN1/RUN2 defaults (dt, steps, x0), which differ between rotors and general systems
  (:mod:`thesis1.run_defaults`, with the state names and the scales of eq. 3.13–3.14: plain
  Python, read by the app's first frame before numpy is loaded).

Validation builds the System once (:func:`thesis1.model.build_model`) and the pipeline uses that
same object, so A, B and the crate search are not computed twice.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .bearing import DampingCoefficients, damping_coefficients, state_matrices
from .canonical import Crate, crate_search, uncontrollable_subspace
from .run_defaults import (rotor_frequency, run_defaults, scaling_frequency, state_names,
                           state_scale)

__all__ = ["System", "RunPlan", "Scaling", "nondimensional_scaling", "scaling_frequency"]


@dataclass(frozen=True)
class RunPlan:
    """How RUN1 or RUN2 samples the response: step, number of steps, start."""

    dt: float
    steps: int
    x0: np.ndarray


@dataclass(frozen=True, eq=False)
class Scaling:
    """The non-dimensional states and inputs of eq. 3.13–3.14 and the way back.

    With ω the reference frequency, the states are x_n = D x, D = diag(1/c, 1/(cω), 1/c,
    1/(cω)) (x/c, ẋ/(cω), y/c, ẏ/(cω)), and the inputs u_n = f/(M c ω²), i.e. f = S u_n with
    S = M c ω² I.  Time stays in seconds, so ẋ_n = A_n x_n + B_n u_n with

        A_n = D A D⁻¹,   B_n = D B S   (eq. 3.14: A_n = ω L [[0, 1/L, 0, 0], …], B_n = ω e₂, ω e₄)

    has the eigenvalues of A (a similarity), and a gain K_n of u_n = K_n x_n is, in newtons per
    metre and per m/s, K = S K_n D (:meth:`physical_gain`).  Outputs keep their units:
    C_n = C D⁻¹.

    Attributes
    ----------
    omega : ω, rad/s
    state_scale : the diagonal of D (x_n = D x)
    input_scale : the diagonal of S (f = S u_n)
    A : the physical dynamic matrix (m, m/s)
    """

    omega: float
    state_scale: np.ndarray
    input_scale: np.ndarray
    A: np.ndarray

    def states_of(self, A: np.ndarray) -> np.ndarray:
        """A physical dynamic matrix in the non-dimensional states: D A D⁻¹ (eq. 3.14)."""
        d = self.state_scale
        return d[:, None] * np.asarray(A, dtype=float) / d[None, :]

    def physical_gain(self, K: np.ndarray) -> np.ndarray:
        """K of f = K x (N per m and per m/s) from K_n of u_n = K_n x_n: S K_n D."""
        K = np.asarray(K, dtype=float)
        return self.input_scale[:, None] * K * self.state_scale[None, :]

def nondimensional_scaling(rotor, A: np.ndarray, inputs: int) -> Scaling:
    """The :class:`Scaling` of eq. 3.13–3.14 for a rotor with physical A and ``inputs``
    forces: ω from :func:`~thesis1.run_defaults.rotor_frequency` (``rotor.reference_frequency``,
    by default √(k_s/M)); ValueError when there is none."""
    c, M = rotor.clearance, rotor.mass
    omega = rotor_frequency(rotor)
    d = np.array(state_scale(c, omega))
    s = np.full(inputs, M * c * omega * omega)
    return Scaling(omega=float(omega), state_scale=d, input_scale=s, A=A)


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
    scaling : for a rotor with ``states = "nondimensional"``, the :class:`Scaling` of
        eq. 3.14 (A, B, C are then the non-dimensional ones); else None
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
    scaling: Scaling | None = None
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
        labels, units = state_names(model)
        (dt1, steps1, x01), (dt2, steps2, x02) = run_defaults(model)
        run1, run2 = RunPlan(dt1, steps1, np.array(x01)), RunPlan(dt2, steps2, np.array(x02))
        rotor = model.rotor
        if rotor is not None:
            with np.errstate(all="ignore"):
                damping = damping_coefficients(rotor)
                A, B = state_matrices(rotor, damping)
            if rotor.states == "nondimensional":      # eq. 3.13–3.14
                sc = nondimensional_scaling(rotor, A, B.shape[1])
                d = sc.state_scale
                return cls(A=sc.states_of(A), B=d[:, None] * B * sc.input_scale,
                           C=None if C is None else C / d[None, :],
                           state_labels=labels, state_units=units,
                           directions=("x", "x", "y", "y"),
                           input_units=("f/(Mcw²)", "f/(Mcw²)"), damping=damping,
                           run1=run1, run2=run2, scaling=sc)
            return cls(A=A, B=B, C=C, state_labels=labels, state_units=units,
                       directions=("x", "x", "y", "y"), input_units=("N", "N"),
                       damping=damping, run1=run1, run2=run2)
        A = np.array(model.A, dtype=float)
        B = np.array(model.B, dtype=float)
        return cls(A=A, B=B, C=C, state_labels=labels, state_units=units, directions=labels,
                   input_units=("",) * B.shape[1], damping=None, run1=run1, run2=run2)
