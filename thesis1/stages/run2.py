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
good (:class:`Decay`).  Both give the peak |u| of each input; with ``specs`` the specification and
what was achieved side by side (:class:`SpecRow`).  :func:`signal_measures` and
:func:`decay_measures` measure one sampled signal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Sequence

import numpy as np

from ..numbers import measure_text
from ..simulate import Trajectory, propagate
from ..specs import overshoot_of_damping, rise_time_factor, settling_time_of
from .base import Context, StageError
from .coe import Coe
from .gain import Gain
from .run1 import (Response, conditioning_warning, overflow_warning, run_plan, sampling_warning,
                   slowest_settling)

__all__ = ["run2", "ClosedLoopResponse", "Measures", "SignalMeasures", "SpecRow", "Decay",
           "signal_measures", "decay_measures", "settling_of_norm", "spec_rows", "SETTLING_BAND", "RISE_LOW",
           "RISE_HIGH", "OVERSHOOT_TOLERANCE", "TIME_TOLERANCE"]

#: The band of the settling time: 2 % of the change.
SETTLING_BAND = 0.02
#: The rise time runs from 10 % to 90 % of the change.
RISE_LOW, RISE_HIGH = 0.1, 0.9
#: A specified overshoot counts as met up to this much more (absolute: 0.005 is half a per cent)…
OVERSHOOT_TOLERANCE = 0.005
#: … a specified settling or rise time up to this fraction longer.
TIME_TOLERANCE = 0.05


# -- measuring one signal ---------------------------------------------------------------------

@dataclass(frozen=True)
class SignalMeasures:
    """The step measures of one sampled signal s(t).

    Attributes
    ----------
    label, unit : the signal (``y1``, or a state's label and unit)
    initial : s(0)
    final : the steady state s(∞) of the propagated system (exact equilibrium), NaN when the
        loop has none (not asymptotically stable)
    target : what s should settle at: the reference r_i for an output, 0 for a state
    overshoot : (peak − s(∞)) / |s(∞) − s(0)| beyond the final value (0 when it never passes
        it), None when s does not change (s(0) = s(∞))
    peak_time : when the overshoot peaks (None without overshoot)
    rise_time : from 10 % to 90 % of the change (None when the change is zero or not reached
        within the run)
    settling_time : from when |s − s(∞)| stays within 2 % of |s(∞) − s(0)| (of the peak
        |s − s(∞)| when s(0) = s(∞)); inf when still outside at the end of the run
    steady_state_error : target − s(∞)
    decay : for a response from x0 without a reference step (nothing to overshoot or rise to):
        its :class:`Decay` — then ``overshoot``, ``peak_time`` and ``rise_time`` are None
    """

    label: str
    unit: str
    initial: float
    final: float
    target: float
    overshoot: float | None
    peak_time: float | None
    rise_time: float | None
    settling_time: float | None
    steady_state_error: float | None
    decay: "Decay | None" = None

    @property
    def step(self) -> bool:
        """Whether the signal makes a change (overshoot and rise time are defined)."""
        return self.overshoot is not None


def _crossing(t: np.ndarray, p: np.ndarray, level: float) -> float | None:
    """The first time p(t) reaches ``level`` (p rising from below), linearly interpolated."""
    above = np.flatnonzero(p >= level)
    if not len(above):
        return None
    k = int(above[0])
    if k == 0:
        return float(t[0])
    p0, p1 = p[k - 1], p[k]
    return float(t[k - 1] + (level - p0) / (p1 - p0) * (t[k] - t[k - 1]))


def _settling(t: np.ndarray, d: np.ndarray, band: float) -> float:
    """The time after which d(t) ≥ 0 stays ≤ band: the last exit, linearly interpolated; 0 when
    d never leaves the band, inf when it is outside at the last sample."""
    outside = np.flatnonzero(d > band)
    if not len(outside):
        return 0.0
    j = int(outside[-1])
    if j + 1 >= len(t):
        return math.inf
    d0, d1 = d[j], d[j + 1]
    return float(t[j] + (d0 - band) / (d0 - d1) * (t[j + 1] - t[j]))


def _peak(t: np.ndarray, v: np.ndarray) -> tuple[float, float]:
    """The largest value of v and when, refined by the parabola through the three samples
    around the largest sample (exact for a smooth peak to O(dt³))."""
    k = int(np.argmax(v))
    if 0 < k < len(v) - 1:
        a, b, c = v[k - 1], v[k], v[k + 1]
        den = a - 2 * b + c
        if den < 0:
            delta = 0.5 * (a - c) / den
            return float(b - 0.25 * (a - c) * delta), float(t[k] + delta * (t[k + 1] - t[k]))
    return float(v[k]), float(t[k])


def signal_measures(t: Sequence[float], s: Sequence[float], final: float, target: float,
                    label: str = "", unit: str = "", band: float = SETTLING_BAND
                    ) -> SignalMeasures:
    """Overshoot, 10–90 % rise time, settling time and steady-state error of one signal.

    Parameters
    ----------
    t, s : the sample times and values
    final : s(∞), the steady state (NaN: none; then only the initial value is reported)
    target : the value s should settle at (the reference, or 0)
    band : the settling band, a fraction of the change (2 %)
    """
    t = np.asarray(t, dtype=float)
    s = np.asarray(s, dtype=float)
    s0 = float(s[0]) if len(s) else math.nan
    if not (len(s) and math.isfinite(final)):
        return SignalMeasures(label, unit, s0, final, target, None, None, None, None, None)
    change = final - s0
    deviation = np.abs(s - final)
    scale = float(deviation.max())
    sse = target - final
    if scale == 0.0:                                  # s ≡ s(∞)
        return SignalMeasures(label, unit, s0, final, target, None, None, None, 0.0, sse)
    if abs(change) <= 1e-12 * scale:                  # no change: a free transient around s(∞)
        return SignalMeasures(label, unit, s0, final, target, None, None, None,
                              _settling(t, deviation, band * scale), sse)
    sign = 1.0 if change > 0 else -1.0
    beyond, when = _peak(t, (s - final) * sign)
    overshoot = max(0.0, beyond) / abs(change)
    progress = (s - s0) / change
    t_low, t_high = _crossing(t, progress, RISE_LOW), _crossing(t, progress, RISE_HIGH)
    rise = None if t_low is None or t_high is None else t_high - t_low
    return SignalMeasures(label, unit, s0, final, target, overshoot,
                          when if overshoot > 0 else None, rise,
                          _settling(t, deviation, band * abs(change)), sse)


@dataclass(frozen=True)
class Decay:
    """How a signal s(t) started away from its steady state s(∞) dies out (an initial-condition
    response: no reference step, so no overshoot or rise time).

    Attributes
    ----------
    peak : the largest |s − s(∞)| (refined between samples by the parabola through the three
        around the largest sample); it may come after t = 0 (III's x grows from 473 to 820 µm)
    peak_time : when
    settling_time : when the envelope of |s − s(∞)| — max over τ ≥ t of |s(τ) − s(∞)| —
        falls within 2 % of ``peak`` for good: the last exit from that band, linearly
        interpolated; inf when still outside at the end of the run
    """

    peak: float
    peak_time: float
    settling_time: float


def decay_measures(t: Sequence[float], s: Sequence[float], final: float,
                   band: float = SETTLING_BAND) -> Decay | None:
    """The :class:`Decay` of one signal about its steady state ``final`` (None when there is
    none, NaN, or the signal never leaves it)."""
    t = np.asarray(t, dtype=float)
    s = np.asarray(s, dtype=float)
    if not (len(s) and math.isfinite(final)):
        return None
    deviation = np.abs(s - final)
    scale = float(deviation.max())
    if not (scale > 0.0 and math.isfinite(scale)):
        return None
    peak, when = _peak(t, deviation)
    return Decay(peak=peak, peak_time=when, settling_time=_settling(t, deviation, band * scale))


def settling_of_norm(t: Sequence[float], e: np.ndarray, band: float = SETTLING_BAND
                     ) -> float | None:
    """When ‖e(t)‖ stays within ``band`` of its peak (None when e ≡ 0)."""
    norms = np.linalg.norm(np.asarray(e, dtype=float), axis=1)
    peak = float(norms.max()) if len(norms) else 0.0
    if peak == 0.0 or not math.isfinite(peak):
        return None
    return _settling(np.asarray(t, dtype=float), norms, band * peak)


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
    (from x0, with its :class:`Decay`), the peak |u| per input, the estimate's settling (with an
    observer), and the specs against what was achieved.  ``notes`` say why a figure is missing."""

    of: str
    signals: tuple[SignalMeasures, ...]
    u_peak: tuple[float, ...]
    input_units: tuple[str, ...]
    t_end: float
    estimate_settling: float | None = None
    specs: tuple[SpecRow, ...] = ()
    notes: tuple[str, ...] = ()
    #: True for an initial-condition response (no reference step): the signals are the states
    #: and each carries its :class:`Decay` in place of overshoot and rise time.
    from_x0: bool = False


@dataclass(frozen=True)
class ClosedLoopResponse(Response):
    """RUN2's :class:`Response`, with the observer's estimation error e = x − x̂ (propagated
    itself, when there is an observer) and the step measures."""

    estimation_error: np.ndarray | None = None
    measures: Measures | None = None

    @property
    def x_hat(self) -> np.ndarray | None:
        """The estimate x̂ = x − e at each sample (None without an observer)."""
        return None if self.estimation_error is None else self.x - self.estimation_error

    def error_response(self) -> Response | None:
        """The estimation error as a trace of its own (for the text report and the app)."""
        e = self.estimation_error
        if e is None:
            return None
        return Response(name="RUN2", heading="ESTIMATION ERROR X-XHAT",
                        trajectory=Trajectory(t=self.t, x=e), x0=e[0] if len(e) else self.x0,
                        dt=self.dt, steps=self.steps,
                        state_labels=tuple(f"e({lab})" for lab in self.state_labels),
                        state_units=self.state_units, settling_time=self.settling_time)


def _measures(ctx: Context, t: np.ndarray, x: np.ndarray, y: np.ndarray | None,
              u: np.ndarray, final_state: np.ndarray | None, error: np.ndarray | None,
              stable: bool) -> Measures:
    system = ctx.system
    ref = ctx.model.run2.reference
    notes = []
    if not stable:
        notes.append("the closed loop is not asymptotically stable: no steady state, so no "
                     "overshoot, rise or settling time")
    signals = []
    if ref is not None and y is not None:
        of, from_x0 = "outputs y = C x (reference step)", False
        y_final = system.C @ final_state if final_state is not None else \
            np.full(system.outputs, math.nan)
        for i in range(y.shape[1]):
            signals.append(signal_measures(t, y[:, i], float(y_final[i]), float(ref[i]),
                                           f"y{i + 1}"))
    else:                       # an initial-condition response: how each state dies out
        of, from_x0 = "states from x0", True
        x_final = final_state if final_state is not None else np.full(system.n, math.nan)
        for i in range(x.shape[1]):
            m = signal_measures(t, x[:, i], float(x_final[i]), 0.0, system.state_labels[i],
                                system.state_units[i])
            signals.append(replace(m, overshoot=None, peak_time=None, rise_time=None,
                                   decay=decay_measures(t, x[:, i], float(x_final[i]))))
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    fast = [s for s in signals if s.rise_time is not None and s.rise_time < dt]
    if fast:
        notes.append(f"a rise within one sample interval ({fast[0].label}: "
                     f"{fast[0].rise_time:.3g} s < dt = {dt:g} s) is not resolved: lower "
                     f"run2.dt")
    if stable and any(s.settling_time == math.inf for s in signals):
        notes.append(f"not settled within the run (t = {t[-1]:.4g} s): lengthen run2.steps "
                     f"or run2.dt")
    u_peak = tuple(float(v) for v in (np.max(np.abs(u), axis=0) if len(u)
                                      else np.zeros(u.shape[1])))
    est = settling_of_norm(t, error) if error is not None else None
    specs = getattr(ctx.model, "specs", None)
    rows = spec_rows(specs, signals) if specs is not None and stable else ()
    if rows and from_x0:
        notes.append("the specs are figures of a step response: not measured without a "
                     "reference step (run2.reference, with C)")
    return Measures(of=of, signals=tuple(signals), u_peak=u_peak,
                    input_units=system.input_units, t_end=float(t[-1]) if len(t) else 0.0,
                    estimate_settling=est, specs=rows, notes=tuple(notes),
                    from_x0=from_x0)


def _spec_warnings(measures: Measures) -> tuple[str, ...]:
    out = []
    for r in measures.specs:
        if r.given and r.met is False:
            pct = r.quantity == "overshoot"
            what = "is not reached within the run" if r.achieved is None else \
                f"{measure_text(r.achieved, r.unit, pct)} ({r.signal})"
            out.append(f"RUN2: {r.quantity} {what} misses the specified "
                       f"{measure_text(r.spec, r.unit, pct)}")
    return tuple(out)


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
            raise StageError("the reference gain k_r could not be computed ((A + B K) or "
                             "C (A + B K)⁻¹ B is singular)")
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
        name="RUN2", heading="CLOSED LOOP STATES AFTER STATE FEEDBACK",
        trajectory=Trajectory(t=traj.t, x=x, overflow_at=traj.overflow_at), x0=plan.x0,
        dt=plan.dt, steps=plan.steps, state_labels=system.state_labels,
        state_units=system.state_units, u=u,
        reference=None if ref is None else np.asarray(ref, dtype=float), y=y,
        warnings=overflow_warning("RUN2", traj, eigenvalues) + _spec_warnings(measures)
        + sampling_warning("RUN2", plan.dt, eigenvalues)
        + conditioning_warning("RUN2", traj),
        settling_time=slowest_settling(eigenvalues),
        input_units=system.input_units, estimation_error=error, measures=measures)
