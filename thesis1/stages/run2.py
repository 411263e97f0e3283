"""RUN2 (and FCN2): the closed-loop response ẋ = (A + B K) x + B k_r r and the control effort."""

from __future__ import annotations

import numpy as np

from ..simulate import propagate
from .base import Context, StageError
from .coe import Coe
from .gain import Gain
from .run1 import Response, overflow_warning, run_plan

__all__ = ["run2"]


def run2(ctx: Context) -> Response:
    """RUN2: the closed-loop response ẋ = (A + B K) x + B k_r r, propagated exactly.

    THESIS1's defaults for a rotor: dt = 0.1 s, 5000 steps, x0 = (c cos φ, 0, c sin φ, 0).
    The control effort u = K x + k_r r (eq. 2.69) is returned with its peak per input.
    """
    system, K, c = ctx.system, ctx.get(Gain).K, ctx.get(Coe)
    plan = run_plan(ctx, closed=True)
    ref = ctx.model.run2.reference
    forcing = u_ref = None
    if ref is not None:
        if c.k_r is None:
            raise StageError("the reference gain k_r could not be computed ((A + B K) or "
                             "C (A + B K)⁻¹ B is singular)")
        u_ref = c.k_r @ np.asarray(ref, dtype=float)
        forcing = system.B @ u_ref
    traj = propagate(c.A_closed, plan.x0, plan.dt, plan.steps, forcing)
    u = traj.x @ K.T
    if u_ref is not None:
        u = u + u_ref
    y = traj.x @ system.C.T if (ref is not None and system.C is not None) else None
    return Response(name="RUN2", heading="CLOSED LOOP STATES AFTER STATE FEEDBACK",
                    trajectory=traj, x0=plan.x0, dt=plan.dt, steps=plan.steps,
                    state_labels=system.state_labels, state_units=system.state_units, u=u,
                    reference=None if ref is None else np.asarray(ref, dtype=float), y=y,
                    warnings=overflow_warning("RUN2", traj, c.eigenvalues),
                    input_units=system.input_units)
