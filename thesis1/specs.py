"""The second-order formulas behind desired poles given as specifications (the lecture's).

For ωn² / (s² + 2ζωn s + ωn²), 0 < ζ < 1:

* overshoot OS = exp(−πζ / √(1 − ζ²)), and back: ζ = −ln OS / √(π² + ln² OS)
  (:func:`overshoot_of_damping`, :func:`damping_of_overshoot`);
* 2 % settling time t_s = 4 / (ζωn) (:func:`settling_time_of`);
* 10–90 % rise time t_r = τ_r(ζ) / ωn, τ_r solved exactly (:func:`rise_time_factor`);
* the dominant pair −ζωn ± jωn√(1 − ζ²) and the other poles ``far`` times farther left
  (:func:`poles_from_specs`).

A bottom-layer module (the standard library only): the model's validation
(:mod:`thesis1.model.schema`) and the stages (DEIG, RUN2's specs against achieved) both use it.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["damping_of_overshoot", "overshoot_of_damping", "settling_time_of",
           "SETTLING_TIME_CONSTANTS", "rise_time_factor", "poles_from_specs"]




def damping_of_overshoot(overshoot: float) -> float:
    """ζ = −ln OS / √(π² + ln² OS), the damping whose step response overshoots by OS."""
    L = math.log(overshoot)
    return -L / math.sqrt(math.pi ** 2 + L * L)


def overshoot_of_damping(zeta: float) -> float:
    """OS = exp(−πζ / √(1 − ζ²)), the overshoot of the second-order step response."""
    return math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta))


#: The 2 % settling time is this many time constants of the envelope e^{−ζωn t} (e⁻⁴ ≈ 1.8 %);
#: :func:`settling_time_of` and :func:`thesis1.step_info.pole_settling_time` both use it.
SETTLING_TIME_CONSTANTS = 4.0


def settling_time_of(zeta: float, wn: float) -> float:
    """t_s = 4 / (ζωn), the 2 % settling time (four time constants of the envelope)."""
    return SETTLING_TIME_CONSTANTS / (zeta * wn)


def rise_time_factor(zeta: float) -> float:
    """ωn t_r of the 10–90 % rise of ωn² / (s² + 2ζωn s + ωn²), 0 < ζ < 1, solved exactly.

    The unit step response y(τ) = 1 − e^{−ζτ} (cos βτ + ζ/β sin βτ), β = √(1 − ζ²), τ = ωn t,
    rises monotonically until its first peak at τ = π/β; the crossings of 0.1 and 0.9 are found
    by bisection there.  (Nise's fit 1 + 1.039ζ − 0.417ζ² + 1.76ζ³ agrees to about 2 %.)
    """
    if not 0 < zeta < 1:
        raise ValueError(f"zeta must be in (0, 1), got {zeta!r}")
    beta = math.sqrt(1.0 - zeta * zeta)

    def y(tau: float) -> float:
        return 1.0 - math.exp(-zeta * tau) * (math.cos(beta * tau)
                                              + zeta / beta * math.sin(beta * tau))

    def crossing(level: float) -> float:
        lo, hi = 0.0, math.pi / beta
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if y(mid) < level:
                lo = mid
            else:
                hi = mid
            if hi - lo <= 1e-15 * hi:
                break
        return 0.5 * (lo + hi)

    return crossing(0.9) - crossing(0.1)


def poles_from_specs(specs: Any, n: int) -> tuple[complex, ...]:
    """The ``n`` desired poles a :class:`thesis1.model.schema.Specs` gives.

    The dominant pair −ζωn ± jωn√(1 − ζ²) (ζ from the overshoot, ζ = −ln OS / √(π² + ln² OS);
    ωn from the 2 % settling time, ωn = 4 / (ζ t_s), or from the rise time or given); the other
    n − 2 poles real and distinct, ``far`` times farther left than the pair:
    far·Re(λ₁)·(1, 1.1, 1.2, …).
    """
    if n < 2:
        raise ValueError(f"specs give a dominant pair: they need at least 2 states, got {n}")
    p1, p2 = specs.dominant_pair()
    base = specs.far * p1.real
    return (p1, p2) + tuple(complex(base * (1.0 + 0.1 * k), 0.0) for k in range(n - 2))
