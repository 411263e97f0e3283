"""What a model's :class:`~thesis1.system.System` takes from THESIS1 before any matrix is
formed, in plain Python: the reference frequency ω and the state scales of eq. 3.13–3.14, the
states' names and units, and THESIS1's RUN1/RUN2 defaults (dt, steps, x0).  The System builds
its arrays from these; the app's first frame (the menu's RUN rows) and the check of a models
file read them without loading numpy.

Plain module: no numpy.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["rotor_frequency", "run_defaults", "scaling_frequency", "state_names",
           "state_scale"]


def scaling_frequency(clearance: float, mass: float, spring_stiffness: float,
                      reference_frequency: float | None = None) -> float | None:
    """ω of eq. 3.13: ``reference_frequency``, by default √(k_s/M) — or None when the scales
    1/(c ω) and M c ω² it gives are not finite, positive doubles (k_s = 0, or so small that
    √(k_s/M) underflows): then there is no non-dimensional form to work in."""
    omega = reference_frequency
    if omega is None:
        omega = math.sqrt(spring_stiffness / mass)
    if not (omega > 0 and clearance * omega > 0):        # c ω may underflow to 0
        return None
    state, force = 1.0 / (clearance * omega), mass * clearance * omega * omega
    ok = math.isfinite(state) and state > 0 and math.isfinite(force) and force > 0
    return float(omega) if ok else None


def state_scale(clearance: float, omega: float) -> tuple[float, float, float, float]:
    """The diagonal of D of eq. 3.14 (x_n = D x): 1/c, 1/(c ω), 1/c, 1/(c ω)."""
    return (1.0 / clearance, 1.0 / (clearance * omega), 1.0 / clearance,
            1.0 / (clearance * omega))


def rotor_frequency(rotor: Any) -> float:
    """The rotor's ω of eq. 3.13 (:func:`scaling_frequency` of its fields); ValueError when
    there is none (validation refuses such a rotor in the non-dimensional states)."""
    omega = scaling_frequency(rotor.clearance, rotor.mass, rotor.spring_stiffness,
                              rotor.reference_frequency)
    if omega is None:
        raise ValueError("no reference frequency: the scales 1/(c ω), M c ω² are not finite")
    return omega


def state_names(model: Any) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The states' labels and units: a rotor's x, x', y, y' (m, m/s), in the non-dimensional
    states of eq. 3.14 x/c, x'/(cw), y/c, y'/(cw); a general system's x1 … xn (no unit)."""
    rotor = model.rotor
    if rotor is None:
        n = len(model.A)
        return tuple(f"x{i + 1}" for i in range(n)), ("",) * n
    if rotor.states == "nondimensional":
        return ("x/c", "x'/(cw)", "y/c", "y'/(cw)"), ("-", "-", "-", "-")
    return ("x", "x'", "y", "y'"), ("m", "m/s", "m", "m/s")


def run_defaults(model: Any) -> tuple[tuple[float, int, tuple[float, ...]],
                                      tuple[float, int, tuple[float, ...]]]:
    """THESIS1's (dt, steps, x0) of RUN1 and of RUN2, before the model's own settings.

    A rotor: RUN1 from (c sin φ, 0, c cos φ, 0), RUN2 from (c cos φ, 0, c sin φ, 0) — THESIS1's
    own swap of sin and cos, kept (README) — in the states of eq. 3.14 when the model works in
    them (D x); dt = 0.01 s, 30 steps and 0.1 s, 5000 steps.  A general system: 0.05 s, 200
    steps, from e₁ (RUN2 from rest when it tracks a reference)."""
    rotor = model.rotor
    if rotor is not None:
        c, phi = rotor.clearance, rotor.attitude_angle_rad
        start1 = (c * math.sin(phi), 0.0, c * math.cos(phi), 0.0)
        start2 = (c * math.cos(phi), 0.0, c * math.sin(phi), 0.0)
        if rotor.states == "nondimensional":
            d = state_scale(c, rotor_frequency(rotor))
            start1 = tuple(di * x for di, x in zip(d, start1))
            start2 = tuple(di * x for di, x in zip(d, start2))
        return (0.01, 30, start1), (0.1, 5000, start2)
    n = len(model.A)
    e1 = (1.0,) + (0.0,) * (n - 1)
    tracking = model.run2.reference is not None
    return (0.05, 200, e1), (0.05, 200, (0.0,) * n if tracking else e1)
