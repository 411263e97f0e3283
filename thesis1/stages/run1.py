"""RUN1 (and FCN1): the free response ẋ = A x, propagated exactly; the :class:`Response` that
RUN2 shares."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..findings import Finding, Severity
from ..simulate import Trajectory, propagate
from ..step_info import slowest_settling
from ..system import RunPlan
from .base import Context

__all__ = ["Response", "run1", "run_plan", "overflow_warning", "sampling_warning",
           "conditioning_warning", "SAMPLING_LIMIT"]


@dataclass(frozen=True)
class Response:
    """RUN1 / RUN2: the sampled states (and, closed loop, the control effort)."""

    name: str
    trajectory: Trajectory
    x0: np.ndarray
    dt: float
    steps: int
    state_labels: tuple[str, ...]
    state_units: tuple[str, ...]
    u: np.ndarray | None = None
    reference: np.ndarray | None = None
    y: np.ndarray | None = None
    warnings: tuple[Finding, ...] = ()
    input_units: tuple[str, ...] = ()
    #: 2 % settling time of the propagated system's slowest pole (:func:`slowest_settling`):
    #: the plots' default window is a few of these.  None when not known.
    settling_time: float | None = None

    @property
    def t(self) -> np.ndarray:
        return self.trajectory.t

    @property
    def x(self) -> np.ndarray:
        return self.trajectory.x

    @property
    def u_peak(self) -> np.ndarray | None:
        if self.u is None:
            return None
        return np.max(np.abs(self.u), axis=0) if len(self.u) else np.zeros(self.u.shape[1])


def run_plan(ctx: Context, closed: bool) -> RunPlan:
    """dt, steps and x0 of RUN1 (``closed`` False) or RUN2: the System's THESIS1 defaults,
    overridden by the model's ``[model.run1]`` / ``[model.run2]``."""
    default = ctx.system.run2 if closed else ctx.system.run1
    settings = ctx.model.run2 if closed else ctx.model.run1
    return RunPlan(dt=default.dt if settings.dt is None else settings.dt,
                   steps=default.steps if settings.steps is None else settings.steps,
                   x0=default.x0.copy() if settings.x0 is None
                   else np.array(settings.x0, dtype=float))


def overflow_warning(stage: str, traj: Trajectory, eigenvalues: np.ndarray
                     ) -> tuple[Finding, ...]:
    """``overflow``: the response overflowed at ``at`` (s) and stops there; ``unstable`` the
    unstable poles (Re ≥ 0, one of each conjugate pair; empty: the growth is rounding error
    amplified by an ill-conditioned matrix)."""
    if traj.overflow_at is None:
        return ()
    unstable = tuple(complex(z) for z in eigenvalues if z.real >= 0 and z.imag >= 0)
    return (Finding(stage, "overflow", Severity.WARNING,
                    {"at": float(traj.overflow_at), "unstable": unstable}),)


#: dt · |Im λ| above this (π/4: fewer than 8 samples per period) is too coarse to draw the mode.
SAMPLING_LIMIT = math.pi / 4


def _round_down_125(x: float) -> float:
    """The largest 1, 2 or 5 × 10^k not above ``x`` (> 0)."""
    k = math.floor(math.log10(x))
    for m in (5.0, 2.0, 1.0):
        v = m * 10.0 ** k
        if v <= x * (1 + 1e-12):
            return float(f"{v:.12g}")
    return float(f"{10.0 ** (k - 1) * 5:.12g}")          # pragma: no cover


def sampling_warning(stage: str, dt: float, eigenvalues: np.ndarray) -> tuple[Finding, ...]:
    """``coarse-sampling``: a response sampled too coarsely for its fastest oscillation.

    A mode e^{σt} cos(ωt) sampled every dt turns by ω·dt per sample; above
    :data:`SAMPLING_LIMIT` = π/4 (fewer than 8 samples per period) the plot no longer shows the
    oscillation, and above π (the Nyquist limit ω = π/dt, ``aliased``) the samples alias to a
    slower one.  The values: ``dt``, the ``mode`` (its eigenvalue, +Im), ``turn`` = dt·|Im λ|,
    ``nyquist`` = π/dt, ``samples`` per period 2π/turn, and ``fine``, a dt that resolves it:
    π/(8 ω), rounded down to 1-2-5.
    """
    values = np.asarray(eigenvalues, dtype=complex)
    values = values[np.isfinite(values)]
    if not len(values) or not (dt > 0):
        return ()
    k = int(np.argmax(np.abs(values.imag)))
    omega = abs(float(values[k].imag))
    turn = dt * omega
    if not turn > SAMPLING_LIMIT:
        return ()
    lam = complex(float(values[k].real), omega)
    return (Finding(stage, "coarse-sampling", Severity.WARNING,
                    {"dt": float(dt), "mode": lam, "turn": turn, "nyquist": math.pi / dt,
                     "samples": 2 * math.pi / turn, "aliased": turn > math.pi,
                     "fine": _round_down_125(math.pi / (8 * omega))}),)


#: Above this condition number of e^(A dt) (:func:`thesis1.simulate.expm_condition`), Φ itself
#: carries a relative error of κ_exp·ε ≳ 1e-9, which the plain propagation amplifies along the
#: trace (direct on Model III, set 2, κ_exp = 1.7e9: 5–50 % of the peak depending on the OpenBLAS
#: kernel); thesis1 propagates in the Schur basis from κ_exp > 1e5 on
#: (:data:`thesis1.simulate.SCHUR_CONDITION`) and states the estimated accuracy.
TRAJECTORY_CONDITION_WARNING = 1e7
#: ... and says so whenever that estimate is above this fraction of the peak (the listing's
#: E15.8 shows 8 digits).
TRAJECTORY_ACCURACY_WARNING = 1e-8


def conditioning_warning(stage: str, traj: Trajectory) -> tuple[Finding, ...]:
    """``ill-conditioned-expm``: e^(A dt) is so ill-conditioned (a non-normal A with large
    entries: the ill-conditioned eigenvectors of a big gain) that the samples, computed in the
    Schur basis, are less accurate than :data:`TRAJECTORY_ACCURACY_WARNING` of the peak.  The
    values: ``condition`` (κ of e^(A dt)) and ``accuracy``
    (:attr:`thesis1.simulate.Trajectory.accuracy`, twice the largest change under
    rounding-level perturbations of A, as a fraction of the peak; inf when the perturbed
    propagations overflow; None when not estimated)."""
    kappa = traj.condition
    if traj.accuracy is not None:
        if not traj.accuracy > TRAJECTORY_ACCURACY_WARNING:
            return ()
    elif not kappa > TRAJECTORY_CONDITION_WARNING:
        return ()
    return (Finding(stage, "ill-conditioned-expm", Severity.WARNING,
                    {"condition": float(kappa),
                     "accuracy": None if traj.accuracy is None else float(traj.accuracy)}),)


def run1(ctx: Context) -> Response:
    """RUN1: the free (open-loop) response ẋ = A x, propagated exactly (x(t+dt) = e^{A dt} x(t)
    in place of THESIS1's Runge–Kutta DVERK).

    THESIS1's defaults for a rotor: dt = 0.01 s, 30 steps, x0 = (c sin φ, 0, c cos φ, 0).
    """
    system = ctx.system
    plan = run_plan(ctx, closed=False)
    traj = propagate(system.A, plan.x0, plan.dt, plan.steps)
    return Response(name="RUN1", trajectory=traj,
                    x0=plan.x0, dt=plan.dt, steps=plan.steps,
                    state_labels=system.state_labels, state_units=system.state_units,
                    warnings=overflow_warning("RUN1", traj, ctx["EIGEN"].eigenvalues)
                    + sampling_warning("RUN1", plan.dt, ctx["EIGEN"].eigenvalues)
                    + conditioning_warning("RUN1", traj),
                    settling_time=slowest_settling(ctx["EIGEN"].eigenvalues),
                    input_units=system.input_units)
