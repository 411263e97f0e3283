"""RUN1 (and FCN1): the free response ẋ = A x, propagated exactly; the :class:`Response` that
RUN2 shares."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..poles import complex_text
from ..simulate import Trajectory, propagate
from ..system import RunPlan
from .base import Context, Kind, Section

__all__ = ["Response", "run1", "run_plan", "overflow_warning"]


@dataclass(frozen=True)
class Response:
    """RUN1 / RUN2: the sampled states (and, closed loop, the control effort)."""

    name: str
    heading: str
    trajectory: Trajectory
    x0: np.ndarray
    dt: float
    steps: int
    state_labels: tuple[str, ...]
    state_units: tuple[str, ...]
    u: np.ndarray | None = None
    reference: np.ndarray | None = None
    y: np.ndarray | None = None
    warnings: tuple[str, ...] = ()
    input_units: tuple[str, ...] = ()

    @property
    def title(self) -> str:
        return "open-loop response" if self.name == "RUN1" else "closed-loop response"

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

    def summary(self) -> str:
        tail = ""
        if self.u is not None:
            tail = "; peak |u| " + ", ".join(f"{v:.4g}" for v in self.u_peak)
        over = f"; OVERFLOW at t = {self.trajectory.overflow_at:g} s" \
            if self.trajectory.overflow_at is not None else ""
        return (f"{self.name}: {len(self.t)} samples, dt = {self.dt:g} s, x0 = "
                f"({', '.join(f'{v:.4g}' for v in self.x0)}){tail}{over}")

    def sections(self) -> list[Section]:
        return [Section(self.heading, self, Kind.TRACE)] + [Section.warning(w)
                                                           for w in self.warnings]

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"dt": self.dt, "steps": self.steps, "x0": self.x0,
                             "t": self.t, "x": self.x,
                             "overflow_at": self.trajectory.overflow_at}
        if self.u is not None:
            d["u_peak"] = self.u_peak
            d["u"] = self.u
        if self.reference is not None:
            d["reference"] = self.reference
            d["y"] = self.y
        if self.warnings:
            d["warnings"] = list(self.warnings)
        return d


def run_plan(ctx: Context, closed: bool) -> RunPlan:
    """dt, steps and x0 of RUN1 (``closed`` False) or RUN2: the System's THESIS1 defaults,
    overridden by the model's ``[model.run1]`` / ``[model.run2]``."""
    default = ctx.system.run2 if closed else ctx.system.run1
    settings = ctx.model.run2 if closed else ctx.model.run1
    return RunPlan(dt=default.dt if settings.dt is None else settings.dt,
                   steps=default.steps if settings.steps is None else settings.steps,
                   x0=default.x0.copy() if settings.x0 is None
                   else np.array(settings.x0, dtype=float))


def overflow_warning(stage: str, traj: Trajectory, eigenvalues: np.ndarray) -> tuple[str, ...]:
    """The warning of a response that overflowed: where, and which poles are unstable."""
    if traj.overflow_at is None:
        return ()
    unstable = [z for z in eigenvalues if z.real >= 0 and z.imag >= 0]
    head = f"{stage}: the response overflows at t = {traj.overflow_at:.6g} s and stops there; "
    if not unstable:
        return (head + "no pole is unstable: the growth is rounding error amplified by an "
                       "ill-conditioned matrix (see κ(V) in `thesis1 compare`)",)
    poles = ", ".join(f"{z.real:.6g}±{z.imag:.6g}j" if z.imag else complex_text(z)
                      for z in unstable)
    return (head + f"unstable poles: {poles}",)


def run1(ctx: Context) -> Response:
    """RUN1: the free (open-loop) response ẋ = A x, propagated exactly (x(t+dt) = e^{A dt} x(t)
    in place of THESIS1's Runge–Kutta DVERK).

    THESIS1's defaults for a rotor: dt = 0.01 s, 30 steps, x0 = (c sin φ, 0, c cos φ, 0).
    """
    system = ctx.system
    plan = run_plan(ctx, closed=False)
    traj = propagate(system.A, plan.x0, plan.dt, plan.steps)
    return Response(name="RUN1", heading="OPEN LOOP STATES OF SYSTEM", trajectory=traj,
                    x0=plan.x0, dt=plan.dt, steps=plan.steps,
                    state_labels=system.state_labels, state_units=system.state_units,
                    warnings=overflow_warning("RUN1", traj, ctx["EIGEN"].eigenvalues),
                    input_units=system.input_units)
