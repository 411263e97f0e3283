"""RUN2 (and FCN2): the closed-loop response and its step measures.

Without an observer, ẋ = (A + B K) x + B k_r r with u = K x + k_r r (eq. 2.69).  With one (OBS,
§2.1), the loop has 2n states and is propagated as such, exactly:

    [x ]'   [ A      B K         ] [x ]   [B k_r r]
    [x̂ ]  = [ L C    A + B K − L C] [x̂ ] + [B k_r r],     u = K x̂ + k_r r,   x̂(0) = 0,

in the coordinates (x, e), e = x − x̂, where OBS's S M S is block triangular (ė = (A − L C) e):
the error, which starts at x(0) and decays, is then propagated itself rather than found as the
difference of two nearly equal numbers, and x̂ = x − e.

The step measures (:class:`Measures`) are those of y = C x when the model gives a reference step:
overshoot, 10–90 % rise time, 2 % settling time and the steady-state error; else (an
initial-condition response, nothing to overshoot or rise to) the decay of each state from x0:
its peak |x − x∞| and when, and when the envelope of |x − x∞| falls within 2 % of that peak for
good (:class:`~thesis1.step_info.Decay`).  Both give the peak |u| of each input; with ``specs`` the specification and
what was achieved side by side (:class:`SpecRow`).  Each figure is measured by
:mod:`thesis1.step_info` (one definition of each measure, the settling band included).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Sequence

import numpy as np

from ..findings import Finding, Severity
from ..simulate import Trajectory, propagate
from ..specs import overshoot_of_damping, rise_time_factor, settling_time_of
from ..step_info import (SignalMeasures, decay_measures, settling_of_norm, signal_measures,
                         slowest_settling)
from .base import Context, StageError
from .coe import Coe
from .gain import Gain
from .run1 import Response, conditioning_warning, overflow_warning, run_plan, sampling_warning

__all__ = ["run2", "ClosedLoopResponse", "Measures", "SpecRow", "spec_rows",
           "OVERSHOOT_TOLERANCE", "TIME_TOLERANCE"]

#: A specified overshoot counts as met up to this much more (absolute: 0.005 is half a per cent)…
OVERSHOOT_TOLERANCE = 0.005
#: … a specified settling or rise time up to this fraction longer.
TIME_TOLERANCE = 0.05


# -- specifications against what was achieved ------------------------------------------------

@dataclass(frozen=True)
class SpecRow:
    """One specification beside what the step response achieved.

    ``given`` is False for a figure the specs imply but did not state (the second-order
    prediction from ζ and ωn); ``achieved`` is the worst over the measured signals (named in
    ``signal``); ``met`` compares them within :data:`OVERSHOOT_TOLERANCE` /
    :data:`TIME_TOLERANCE`.
    """

    quantity: str
    unit: str
    spec: float
    given: bool
    achieved: float | None
    signal: str
    met: bool | None


def spec_rows(specs: Any, signals: Sequence[SignalMeasures]) -> tuple[SpecRow, ...]:
    """Overshoot, settling time and rise time: specified (or implied by ζ, ωn) and achieved.

    The implied figures are the second-order ones: OS = exp(−πζ/√(1 − ζ²)), t_s = 4/(ζωn)
    (2 %), t_r = τ_r(ζ)/ωn (10–90 %, :func:`thesis1.specs.rise_time_factor`).
    """
    zeta, wn = specs.damping, specs.natural_frequency
    implied = {"overshoot": overshoot_of_damping(zeta),
               "settling_time": settling_time_of(zeta, wn),
               "rise_time": rise_time_factor(zeta) / wn}
    steps = [s for s in signals if s.step]
    rows = []
    for key, unit, attr in (("overshoot", "", "overshoot"), ("settling_time", "s",
                                                              "settling_time"),
                            ("rise_time", "s", "rise_time")):
        given = getattr(specs, key, None)
        spec = float(given) if given is not None else implied[key]
        values = [(getattr(s, attr), s.label) for s in steps]
        if any(v is None for v, _ in values):
            achieved, who = None, next(lab for v, lab in values if v is None)
        elif values:
            achieved, who = max(values, key=lambda p: p[0])
        else:
            achieved, who = None, ""
        if achieved is None:
            met = None if not values else False
        elif key == "overshoot":
            met = achieved <= spec + OVERSHOOT_TOLERANCE
        else:
            met = achieved <= spec * (1.0 + TIME_TOLERANCE)
        rows.append(SpecRow(key.replace("_", " "), unit, spec, given is not None, achieved, who,
                            met))
    return tuple(rows)


# -- the measures of RUN2 ----------------------------------------------------------------------

@dataclass(frozen=True)
class Measures:
    """RUN2's measures: one :class:`SignalMeasures` per output (reference step) or state
    (from x0, with its :class:`~thesis1.step_info.Decay`), the peak |u| per input, the estimate's settling (with an
    observer), and the specs against what was achieved.  ``notes`` say why a figure is missing."""

    signals: tuple[SignalMeasures, ...]
    u_peak: tuple[float, ...]
    input_units: tuple[str, ...]
    t_end: float
    estimate_settling: float | None = None
    specs: tuple[SpecRow, ...] = ()
    notes: tuple[Finding, ...] = ()
    #: True for an initial-condition response (no reference step): the signals are the states
    #: and each carries its :class:`~thesis1.step_info.Decay` in place of overshoot and rise time.
    from_x0: bool = False


@dataclass(frozen=True)
class ClosedLoopResponse(Response):
    """RUN2's :class:`Response`, with the observer's estimation error e = x − x̂ (propagated
    itself, when there is an observer) and the step measures."""

    estimation_error: np.ndarray | None = None
    measures: Measures | None = None

    @property
    def estimation_error_norm(self) -> np.ndarray | None:
        """‖x − x̂‖ at each sample (over all states, each in its unit; None without an
        observer)."""
        e = self.estimation_error
        if e is None:
            return None
        return np.linalg.norm(e, axis=1) if len(e) else np.zeros(0)

    @property
    def x_hat(self) -> np.ndarray | None:
        """The estimate x̂ = x − e at each sample (None without an observer)."""
        return None if self.estimation_error is None else self.x - self.estimation_error

    def error_response(self) -> Response | None:
        """The estimation error as a trace of its own (for the text report and the app)."""
        e = self.estimation_error
        if e is None:
            return None
        return Response(name="RUN2",
                        trajectory=Trajectory(t=self.t, x=e), x0=e[0] if len(e) else self.x0,
                        dt=self.dt, steps=self.steps,
                        state_labels=tuple(f"e({lab})" for lab in self.state_labels),
                        state_units=self.state_units, settling_time=self.settling_time)


def _measures(ctx: Context, t: np.ndarray, x: np.ndarray, y: np.ndarray | None,
              u: np.ndarray, final_state: np.ndarray | None, error: np.ndarray | None,
              stable: bool) -> Measures:
    system = ctx.system
    ref = ctx.model.run2.reference
    notes: list[Finding] = []
    if not stable:
        notes.append(Finding("RUN2", "no-steady-state", Severity.NOTE))
    signals = []
    if ref is not None and y is not None:
        from_x0 = False
        y_final = system.C @ final_state if final_state is not None else \
            np.full(system.outputs, math.nan)
        for i in range(y.shape[1]):
            signals.append(signal_measures(t, y[:, i], float(y_final[i]), float(ref[i]),
                                           f"y{i + 1}"))
    else:                       # an initial-condition response: how each state dies out
        from_x0 = True
        x_final = final_state if final_state is not None else np.full(system.n, math.nan)
        for i in range(x.shape[1]):
            m = signal_measures(t, x[:, i], float(x_final[i]), 0.0, system.state_labels[i],
                                system.state_units[i])
            signals.append(replace(m, overshoot=None, peak_time=None, rise_time=None,
                                   decay=decay_measures(t, x[:, i], float(x_final[i]))))
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    fast = [s for s in signals if s.rise_time is not None and s.rise_time < dt]
    if fast:
        notes.append(Finding("RUN2", "rise-unresolved", Severity.NOTE,
                             {"signal": fast[0].label, "rise_time": fast[0].rise_time,
                              "dt": dt}))
    if stable and any(s.settling_time == math.inf for s in signals):
        notes.append(Finding("RUN2", "not-settled", Severity.NOTE, {"t_end": float(t[-1])}))
    u_peak = tuple(float(v) for v in (np.max(np.abs(u), axis=0) if len(u)
                                      else np.zeros(u.shape[1])))
    est = settling_of_norm(t, error) if error is not None else None
    specs = getattr(ctx.model, "specs", None)
    rows = spec_rows(specs, signals) if specs is not None and stable else ()
    if rows and from_x0:
        notes.append(Finding("RUN2", "specs-need-step", Severity.NOTE))
    return Measures(signals=tuple(signals), u_peak=u_peak,
                    input_units=system.input_units, t_end=float(t[-1]) if len(t) else 0.0,
                    estimate_settling=est, specs=rows, notes=tuple(notes),
                    from_x0=from_x0)


def _spec_warnings(measures: Measures) -> tuple[Finding, ...]:
    """``spec-missed``: a specified figure the response does not meet (``achieved`` None: not
    reached within the run)."""
    return tuple(Finding("RUN2", "spec-missed", Severity.WARNING,
                         {"quantity": r.quantity, "unit": r.unit, "achieved": r.achieved,
                          "signal": r.signal, "spec": r.spec})
                 for r in measures.specs if r.given and r.met is False)


def run2(ctx: Context) -> ClosedLoopResponse:
    """RUN2: the closed-loop response, propagated exactly (with OBS: the 2n system of x and x̂,
    x̂(0) = 0), the control effort u (eq. 2.69) and the step measures.

    THESIS1's defaults for a rotor: dt = 0.1 s, 5000 steps, x0 = (c cos φ, 0, c sin φ, 0).
    """
    system, K, c = ctx.system, ctx.get(Gain).K, ctx.get(Coe)
    plan = run_plan(ctx, closed=True)
    ref = ctx.model.run2.reference
    u_ref = None
    if ref is not None:
        if c.k_r is None:
            raise StageError("RUN2", "no-reference-gain")
        u_ref = c.k_r @ np.asarray(ref, dtype=float)
    n = system.n
    observer = ctx["OBS"] if "OBS" in ctx else None
    if observer is None:
        M, z0, eigenvalues = c.A_closed, plan.x0, c.eigenvalues
        forcing = None if u_ref is None else system.B @ u_ref
    else:                       # (x, e) with x̂(0) = 0: e(0) = x(0); B u reaches x only
        M, z0 = observer.combined_xe, np.concatenate([plan.x0, plan.x0])
        eigenvalues = observer.combined_eigenvalues
        forcing = None if u_ref is None else np.concatenate([system.B @ u_ref, np.zeros(n)])
    traj = propagate(M, z0, plan.dt, plan.steps, forcing)
    x = traj.x[:, :n]
    error = traj.x[:, n:] if observer is not None else None
    x_hat = x - error if error is not None else None
    u = (x if x_hat is None else x_hat) @ K.T
    if u_ref is not None:
        u = u + u_ref
    y = x @ system.C.T if (ref is not None and system.C is not None) else None
    stable = bool(len(eigenvalues) and np.all(np.real(eigenvalues) < 0))
    final_state = None
    if stable:
        z_final = np.zeros(len(z0)) if forcing is None else -np.linalg.solve(M, forcing)
        final_state = z_final[:n]
    measures = _measures(ctx, traj.t, x, y, u, final_state, error, stable)
    return ClosedLoopResponse(
        name="RUN2",
        trajectory=Trajectory(t=traj.t, x=x, overflow_at=traj.overflow_at), x0=plan.x0,
        dt=plan.dt, steps=plan.steps, state_labels=system.state_labels,
        state_units=system.state_units, u=u,
        reference=None if ref is None else np.asarray(ref, dtype=float), y=y,
        warnings=overflow_warning("RUN2", traj, eigenvalues) + _spec_warnings(measures)
        + sampling_warning("RUN2", plan.dt, eigenvalues)
        + conditioning_warning("RUN2", traj),
        settling_time=slowest_settling(eigenvalues),
        input_units=system.input_units, estimation_error=error, measures=measures)
