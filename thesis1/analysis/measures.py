"""Measures of a run beyond RUN2's own: how fast an observer should be.

RUN2 measures its response itself (:class:`thesis1.stages.run2.Measures`: with a reference step
overshoot, rise and settling time and the steady-state error; from x0 the decay — peak |x| and
the envelope's 2 % settling; peak |u|, specs against achieved); every measure, here as there,
is :mod:`thesis1.step_info`'s.

:func:`observer_speeds` runs a model through the stages once per observer speed s (the
observer's poles = the controller's × s, ``observer = { speed = s }``) and puts side by side
what the speed buys and costs:

==================  ============================================================================
‖L‖                 the Frobenius norm of the observer gain
noise DC gain       ‖(A − L C)⁻¹ L‖₂: with a constant sensor error v (y = C x + v) the estimation
                    error settles at e = (A − L C)⁻¹ L v (from ė = (A − L C) e − L v)
noise H2            ‖(sI − (A − L C))⁻¹ L‖_H2 = √trace X, (A − L C) X + X (A − L C)ᵀ + L Lᵀ = 0:
                    the RMS estimation error per unit white sensor noise
estimate settling   when ‖x − x̂‖ stays within 2 % of its peak in RUN2 (x̂(0) = 0); when RUN2
                    starts at x = x̂ = 0 (a reference step from rest: the error stays 0), of
                    e' = (A − L C) e from e(0) = RUN1's x0, sampled as RUN2
response settling   the slowest 2 % settling time of RUN2's measured signals
peak |u|            the largest |u_i| in RUN2 (the estimate starts at 0, so the effort differs
                    from state feedback's)
==================  ============================================================================

The first row is state feedback without an observer (x measured), for reference; a model that
gives its own ``observer_poles`` has them in a row "given".
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from ..findings import Finding, Severity, Stopped
from ..simulate import propagate
from ..stages.run2 import Measures
from ..step_info import settling_of_norm

__all__ = ["noise_dc_gain", "noise_h2", "SpeedRow", "SpeedComparison",
           "observer_speeds", "parse_speeds", "observer_speeds_all"]


def noise_dc_gain(A_observer: np.ndarray, L: np.ndarray) -> float:
    """‖(A − L C)⁻¹ L‖₂: the steady estimation error per unit constant sensor error (inf when
    A − L C is singular)."""
    try:
        G = np.linalg.solve(A_observer, L)
    except np.linalg.LinAlgError:
        return math.inf
    return float(np.linalg.norm(G, 2))


def noise_h2(A_observer: np.ndarray, L: np.ndarray) -> float:
    """The H2 norm of (sI − F)⁻¹ L, F = A − L C: √trace X with F X + X Fᵀ + L Lᵀ = 0, solved as
    the n² × n² Kronecker system (numpy only); inf when F is not asymptotically stable."""
    F = np.asarray(A_observer, dtype=float)
    n = F.shape[0]
    if not np.all(np.linalg.eigvals(F).real < 0):
        return math.inf
    eye = np.eye(n)
    lhs = np.kron(eye, F) + np.kron(F, eye)
    X = np.linalg.solve(lhs, -(L @ L.T).reshape(-1, order="F")).reshape((n, n), order="F")
    return float(math.sqrt(max(0.0, float(np.trace(X)))))


@dataclass(frozen=True)
class SpeedRow:
    """One observer speed on one model (``label``: the speed, "none" without an observer,
    "given" for the model's own ``observer_poles``)."""

    label: str
    speed: float | None
    observer_poles: tuple[complex, ...]
    L: np.ndarray | None
    norm_L: float
    noise_dc: float
    noise_h2: float
    estimate_settling: float | None
    response_settling: float
    u_peak: float
    status: str
    notes: tuple[Finding, ...] = ()


@dataclass(frozen=True)
class SpeedComparison:
    """The rows of :func:`observer_speeds` for one model and pole set."""

    model: str
    pole_set: int
    poles: tuple[complex, ...]
    rows: tuple[SpeedRow, ...]
    #: speed → why it was not run, a :class:`~thesis1.findings.Stopped`: the model's refusal
    #: (``MODEL``, ``model-refused``) or the stage that stopped the run
    skipped: dict[float, Stopped] = field(default_factory=dict)


def _row(label: str, speed: float | None, result) -> SpeedRow:
    resp = result["RUN2"]
    m: Measures = resp.measures
    settle = max((s.settling_time for s in m.signals if s.settling_time is not None),
                 default=math.nan)
    u_peak = max(m.u_peak) if m.u_peak else math.nan
    if resp.trajectory.overflow_at is not None:
        u_peak = settle = math.inf
    notes = list(result.warnings) + list(m.notes)
    if "OBS" not in result:
        return SpeedRow(label, None, (), None, math.nan, math.nan, math.nan, None, settle, u_peak,
                        "ok" if result.ok else "FAILED", tuple(notes))
    o = result["OBS"]
    estimate = m.estimate_settling
    if estimate is None:                  # e ≡ 0 in RUN2: the error's own decay from RUN1's x0
        e0 = result.system.run1.x0
        traj = propagate(o.A_observer, e0, resp.dt, resp.steps)
        estimate = settling_of_norm(traj.t, traj.x)
        if traj.overflow_at is not None or (estimate is not None and not
                                            np.isfinite(traj.x[-1]).all()):
            estimate = math.inf
        notes.append(Finding("OBS", "estimate-from-x0", Severity.NOTE))
    return SpeedRow(label, speed, tuple(o.desired), o.L, float(np.linalg.norm(o.L)),
                    noise_dc_gain(o.A_observer, o.L), noise_h2(o.A_observer, o.L),
                    estimate, settle, u_peak, o.status if result.ok else "FAILED",
                    tuple(notes))


def observer_speeds(model, speeds: Sequence[float], pole_set: int = 1) -> SpeedComparison:
    """Run ``model`` with ``observer = { speed = s }`` for each s (and once without an
    observer) and compare ‖L‖, the noise gains, the settling of the estimate and of the
    response, and the peak effort.

    Raises
    ------
    ValueError
        The model has no output matrix C, or ``pole_set`` is out of range.
    """
    from ..model import ModelError
    from ..stages import run
    from .compare import model_refused

    if model.C is None:
        raise ValueError(f"model {model.name!r} has no output matrix C: no observer to compare")
    if not 1 <= pole_set <= len(model.pole_sets):
        raise ValueError(f"model {model.name!r} has {len(model.pole_sets)} pole set(s), not "
                         f"{pole_set}")
    base = model.with_values(observer_poles=None, observer=None) \
        if getattr(model, "has_observer", False) else model
    rows = []
    skipped: dict[float, Stopped] = {}
    plain = run(base, pole_set)
    if plain.error is None:
        rows.append(_row("none", None, plain))
    if getattr(model, "observer_poles", None) is not None:
        given = run(model, pole_set)
        if given.error is None:
            rows.append(_row("given", None, given))
    for s in speeds:
        try:
            variant = model.with_values(observer={"speed": s})
        except ModelError as e:
            skipped[s] = model_refused(e)
            continue
        result = run(variant, pole_set)
        if result.error is not None:
            skipped[s] = result.error
            continue
        rows.append(_row(f"{s:g}", float(s), result))
    return SpeedComparison(model.name, pole_set, tuple(model.pole_sets[pole_set - 1]),
                           tuple(rows), skipped)


def parse_speeds(text: str) -> tuple[float, ...]:
    """``"2,5,10"`` → (2.0, 5.0, 10.0); ValueError naming the bad item (each must be a positive
    number)."""
    out = []
    for item in text.split(","):
        item = item.strip()
        try:
            v = float(item)
        except ValueError:
            raise ValueError(f"expected positive numbers separated by commas, got "
                             f"{item!r}") from None
        if not (v > 0 and math.isfinite(v)):
            raise ValueError(f"each speed must be a positive number, got {item!r}")
        out.append(v)
    return tuple(out)



def observer_speeds_all(models, speeds: Sequence[float], pole_set: int = 1,
                        path: str | None = None, named: bool = False
                        ) -> list[SpeedComparison]:
    """:func:`observer_speeds` for each model with an output matrix C — ``thesis1 compare FILE
    --observer-speeds 2,5,10``.  Models without C are left out, unless they were named
    (``named``): then, as when no model has C, a :class:`~thesis1.model.ModelError` naming
    the file and the model (the caller names its option as the field; exit 2)."""
    from ..model import ModelError

    if named:
        missing = next((m for m in models if m.C is None), None)
        if missing is not None:
            raise ModelError("no output matrix C: no observer to compare", path=path,
                             model=missing.name)
    chosen = [m for m in models if m.C is not None]
    if not chosen:
        raise ModelError("no model has an output matrix C: no observer to compare", path=path)
    return [observer_speeds(m, speeds, pole_set) for m in chosen]
