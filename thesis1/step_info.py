"""The step and decay measures of a sampled response, each defined once: the settling time
(:func:`settling_time`, in the band :data:`SETTLING_BAND` = 2 %), the 10–90 % rise time, the
overshoot, the decay of an initial-condition response, and the pole estimate 4/|σ|.

RUN2's STEP MEASURES, ``thesis1 compare``'s settling column, the observer-speed comparison and
the plots' default window all measure here, as python-control measures in its one
``step_info`` — so that no two of them can disagree about when a response has settled.

* :func:`signal_measures` — overshoot, rise time, settling time and steady-state error of one
  signal that steps (:class:`SignalMeasures`);
* :func:`decay_measures` — peak |s − s(∞)|, when, and when its envelope falls within 2 % of it
  (:class:`Decay`);
* :func:`settling_of_norm`, :func:`state_settling_times` — the same band on ‖e(t)‖ and on each
  state against its own peak;
* :func:`pole_settling_time`, :func:`slowest_settling` — 4/|σ| (§4.1.1: "the settling time is
  approximately four times the time constant").
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .specs import SETTLING_TIME_CONSTANTS

__all__ = ["SETTLING_BAND", "RISE_LOW", "RISE_HIGH", "SignalMeasures", "Decay", "settling_time",
           "crossing_time", "peak_of", "signal_measures", "decay_measures", "settling_of_norm",
           "state_settling_times", "pole_settling_time", "slowest_settling"]

#: The band of the settling time: 2 % of the change.
SETTLING_BAND = 0.02
#: The rise time runs from 10 % to 90 % of the change.
RISE_LOW, RISE_HIGH = 0.1, 0.9


# -- measuring one signal ------------------------------------------------------------------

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


def crossing_time(t: np.ndarray, p: np.ndarray, level: float) -> float | None:
    """The first time p(t) reaches ``level`` (p rising from below), linearly interpolated."""
    above = np.flatnonzero(p >= level)
    if not len(above):
        return None
    k = int(above[0])
    if k == 0:
        return float(t[0])
    p0, p1 = p[k - 1], p[k]
    return float(t[k - 1] + (level - p0) / (p1 - p0) * (t[k] - t[k - 1]))


def settling_time(t: np.ndarray, d: np.ndarray, level: float, *,
                  interpolate: bool = True) -> float:
    """THE settling time: when d(t) ≥ 0 (a deviation from the steady state, or its norm)
    falls within ``level`` for good — its last exit from the band [0, level], linearly
    interpolated between the last sample outside and the next (``interpolate`` False: that
    next sample itself, the first sample inside for good; the plots' window).

    ``t[0]`` when d never leaves the band; inf when it is outside at the last sample (not
    settled within the record).

    >>> settling_time(np.array([0., 1., 2., 3.]), np.array([1., 0.5, 0.01, 0.]), 0.02)
    1.9795918367346939
    >>> settling_time(np.array([0., 1., 2., 3.]), np.array([1., 0.5, 0.01, 0.]), 0.02,
    ...               interpolate=False)
    2.0
    """
    t = np.asarray(t, dtype=float)
    d = np.asarray(d, dtype=float)
    outside = np.flatnonzero(d > level)
    if not len(outside):
        return float(t[0]) if len(t) else 0.0
    j = int(outside[-1])
    if j + 1 >= len(t):
        return math.inf
    if not interpolate:
        return float(t[j + 1])
    d0, d1 = d[j], d[j + 1]
    return float(t[j] + (d0 - level) / (d0 - d1) * (t[j + 1] - t[j]))


def peak_of(t: np.ndarray, v: np.ndarray) -> tuple[float, float]:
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
                              settling_time(t, deviation, band * scale), sse)
    sign = 1.0 if change > 0 else -1.0
    beyond, when = peak_of(t, (s - final) * sign)
    overshoot = max(0.0, beyond) / abs(change)
    progress = (s - s0) / change
    t_low, t_high = crossing_time(t, progress, RISE_LOW), crossing_time(t, progress, RISE_HIGH)
    rise = None if t_low is None or t_high is None else t_high - t_low
    return SignalMeasures(label, unit, s0, final, target, overshoot,
                          when if overshoot > 0 else None, rise,
                          settling_time(t, deviation, band * abs(change)), sse)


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
    peak, when = peak_of(t, deviation)
    return Decay(peak=peak, peak_time=when, settling_time=settling_time(t, deviation, band * scale))


def settling_of_norm(t: Sequence[float], e: np.ndarray, band: float = SETTLING_BAND
                     ) -> float | None:
    """When ‖e(t)‖ stays within ``band`` of its peak (None when e ≡ 0)."""
    norms = np.linalg.norm(np.asarray(e, dtype=float), axis=1)
    peak = float(norms.max()) if len(norms) else 0.0
    if peak == 0.0 or not math.isfinite(peak):
        return None
    return settling_time(np.asarray(t, dtype=float), norms, band * peak)


def state_settling_times(t: Sequence[float], x: np.ndarray, final: np.ndarray | None = None,
                         band: float = SETTLING_BAND) -> np.ndarray:
    """:func:`settling_time` of each state (column of ``x``) about its steady state ``final``
    (zero when not given), each in the band of its own peak |x_i − x_i∞| — a figure that does
    not depend on the states' units; RUN2's decay "settled 2%" of each state.  0 for a state
    that never moves, inf for one that does not settle (or is not finite)."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if x.ndim != 2:
        return np.zeros(0)
    if not len(t):
        return np.full(x.shape[1], math.inf)
    e = np.abs(x if final is None else x - np.asarray(final, dtype=float))
    out = []
    for i in range(x.shape[1]):
        peak = float(e[:, i].max())
        if peak == 0.0 or not math.isfinite(peak):
            out.append(0.0 if peak == 0.0 else math.inf)
        else:
            out.append(settling_time(t, e[:, i], band * peak))
    return np.array(out)


# -- from the poles ------------------------------------------------------------------------

def pole_settling_time(eigenvalue: complex) -> float:
    """The 2 % settling time of one mode e^{σt}, 4/|σ| (§4.1.1: four time constants; e⁻⁴ ≈ 1.8 %
    of the start); inf for a mode on or right of the imaginary axis."""
    sigma = complex(eigenvalue).real
    return SETTLING_TIME_CONSTANTS / -sigma if sigma < 0 else math.inf


def slowest_settling(eigenvalues: np.ndarray) -> float:
    """:func:`pole_settling_time` of the slowest pole (the largest real part): inf when a pole
    is on or right of the imaginary axis (nothing settles), 0 without poles."""
    re = np.real(np.asarray(eigenvalues, dtype=complex))
    if not len(re):
        return 0.0
    return pole_settling_time(complex(float(np.max(re)), 0.0))
