"""Every result type as plain JSON data, registered with
:func:`thesis1.present.results.to_json`: numpy arrays are left as they are (the writer,
:mod:`thesis1.present.json`, serialises them), complex numbers as ``[re, im]``.

The keys are the JSON contract of ``thesis1 run --format json``
(``/work/shared/tools/check_json_contract.py``); nothing here computes a result.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..analysis.measures import SpeedComparison, SpeedRow
from ..placement.direct import QChoice
from ..placement.result import Placement
from ..poles import complex_pair
from ..stages.abmat import Abmat
from ..stages.atra import Atra
from ..stages.coe import Coe
from ..stages.com import Com
from ..stages.deig import Deig
from ..stages.eigen import Eigen, Mode
from ..stages.gain import Gain
from ..stages.obs import Obs
from ..stages.run1 import Response
from ..stages.run2 import ClosedLoopResponse, Measures, SpecRow
from ..stages.seig import Seig
from ..stages.tmat import Tmat
from ..step_info import SignalMeasures
from .findings import Severity, findings_json, stopped_json
from .results import to_json
from .stage_sections import (coe_verdict, deig_specs_text, measures_subject, obs_verdict,
                             observer_source, separation_verdict)

__all__ = ["as_lists"]


def as_lists(a: np.ndarray | None) -> list | None:
    """A matrix as JSON's lists of rows (None stays None)."""
    return None if a is None else np.asarray(a, dtype=float).tolist()


def _finite(v: float) -> float | None:
    return None if math.isinf(v) or math.isnan(v) else v


def _num(v: float | None) -> float | None:
    return None if v is None or not math.isfinite(v) else v


@to_json.register
def _(r: Abmat) -> dict[str, Any]:
    d: dict[str, Any] = {"A": as_lists(r.A), "B": as_lists(r.B)}
    if r.C is not None:
        d["C"] = as_lists(r.C)
    if r.damping is not None:
        d["damping"] = r.damping.as_dict()
    d["states"] = "nondimensional" if r.system.scaling is not None else "physical"
    d["condition_A"] = r.condition_A
    if r.condition_A_physical is not None:
        d["condition_A_physical"] = r.condition_A_physical
        d["condition_A_nondimensional"] = r.condition_A_nondimensional
        d["reference_frequency"] = r.reference_frequency
    return d


@to_json.register
def _(m: Mode) -> dict[str, Any]:
    return {"eigenvalue": complex_pair(m.eigenvalue), "wn": m.natural_frequency,
            "zeta": _finite(m.damping_ratio), "time_constant": _finite(m.time_constant),
            "settling_time": _finite(m.settling_time), "direction": m.direction}


@to_json.register
def _(r: Eigen) -> dict[str, Any]:
    return {"eigenvalues": [complex_pair(z) for z in r.eigenvalues],
            "modes": [to_json(m) for m in r.modes],
            "settling_times": {k: _finite(v) for k, v in r.settling_times.items()},
            "stable": r.stable, "stability": r.stability}


@to_json.register
def _(r: Com) -> dict[str, Any]:
    d: dict[str, Any] = {"Q": as_lists(r.Q), "indices": list(r.indices),
                         "rank": r.rank, "selection": r.crate.selection,
                         "crate": [list(row) for row in r.crate.cells], "P": as_lists(r.P),
                         "condition_P": r.condition_P}
    if not r.controllable:
        d["uncontrollable_eigenvalues"] = [complex_pair(z) for z in r.uncontrollable_eigenvalues]
    return d


@to_json.register
def _(r: Tmat) -> dict[str, Any]:
    return {"P_inverse": as_lists(r.P_inverse), "e": as_lists(r.e),
            "T": as_lists(r.T), "condition_T": r.condition_T}


@to_json.register
def _(r: Atra) -> dict[str, Any]:
    return {"A_hat": as_lists(r.A_hat), "B_hat": as_lists(r.B_hat)}


@to_json.register
def _(r: Seig) -> dict[str, Any]:
    return {"rows": list(r.rows), "A_rows": as_lists(r.A_rows), "B_rows": as_lists(r.B_rows)}


@to_json.register
def _(r: Deig) -> dict[str, Any]:
    d: dict[str, Any] = {"poles": [complex_pair(p) for p in r.poles],
                         "coefficients": np.asarray(r.coefficients, dtype=float).tolist(),
                         "desired": as_lists(r.desired),
                         "desired_rows": as_lists(r.desired_rows), "form": r.form,
                         "sizes": list(r.sizes),
                         "partition": [[complex_pair(p) for p in b] for b in r.partition]}
    if r.unreachable:
        d["unreachable"] = [complex_pair(p) for p in r.unreachable]
    specs = deig_specs_text(r)
    if specs:
        d["specs_formulas"] = specs
    return d


@to_json.register
def _(r: Gain) -> dict[str, Any]:
    d: dict[str, Any] = {"difference": as_lists(r.difference),
                         "K_hat": as_lists(r.K_hat), "K": as_lists(r.K), "method": r.method}
    if r.convention == "lecture":
        d["K_lecture"] = as_lists(r.K_lecture)
    if r.K_physical is not None:
        d["K_physical"] = as_lists(r.K_physical)
    if r.K0 is not None:
        d["K0"] = as_lists(r.K0)
    if r.notes:
        d["notes"] = findings_json(r.notes, "GAIN", Severity.NOTE)
    return d


@to_json.register
def _(r: Coe) -> dict[str, Any]:
    d: dict[str, Any] = {"A_closed": as_lists(r.A_closed),
                         "eigenvalues": [complex_pair(z) for z in r.eigenvalues],
                         "desired": [complex_pair(z) for z in r.desired],
                         "matched": [complex_pair(z) for z in r.matched],
                         "pole_errors": r.pole_errors.tolist(),
                         "max_pole_error": r.max_pole_error, "digits": r.digits,
                         "status": r.status, "verdict": coe_verdict(r), "stability": r.stability}
    if r.chosen:                         # method lqr: "desired" holds the poles LQR chose
        d["chosen"] = True
    if len(r.uncontrollable):
        d["uncontrollable_eigenvalues"] = [complex_pair(z) for z in r.uncontrollable]
    if len(r.other_eigenvalues):
        d["other_eigenvalues"] = [complex_pair(z) for z in r.other_eigenvalues]
    d["residuals"] = r.residuals.tolist()
    d["max_residual"] = r.max_residual
    d["high_precision"] = r.high_precision
    d["exact_errors"] = r.exact_errors.tolist()
    d["rounding_errors"] = r.rounding_errors.tolist()
    d["max_exact_error"] = r.max_exact_error
    d["max_rounding_error"] = r.max_rounding_error
    d["rounding_method"] = r.rounding_method
    d["fragile"] = r.fragile
    if r.eig_error is not None:
        d["eig_error"] = r.eig_error
    if r.alternatives:
        d["alternatives"] = [{"try": t, "max_pole_error": e} for t, e in r.alternatives]
    if r.unreachable:
        d["unreachable"] = [complex_pair(z) for z in r.unreachable]
    if r.unstabilisable:
        d["unstabilisable"] = [complex_pair(z) for z in r.unstabilisable]
    if r.k_r is not None:
        d["k_r"] = as_lists(r.k_r)
    return d


@to_json.register
def _(r: Obs) -> dict[str, Any]:
    d = r.design
    out: dict[str, Any] = {
        "L": as_lists(r.L), "A_observer": as_lists(r.A_observer),
        "eigenvalues": [complex_pair(z) for z in r.eigenvalues],
        "requested": [complex_pair(z) for z in r.requested], "source": observer_source(r),
        "desired": [complex_pair(z) for z in r.desired],
        "matched": [complex_pair(z) for z in r.matched],
        "pole_errors": r.pole_errors.tolist(), "max_pole_error": r.max_pole_error,
        "digits": r.digits, "status": r.status, "verdict": obs_verdict(r),
        "indices": list(r.indices), "rank": r.rank, "observable": r.observable,
        "selection": r.crate.selection, "crate": [list(row) for row in r.crate.cells],
        "Q": as_lists(r.Q), "P": as_lists(d.P), "T": as_lists(d.transformation.T),
        "condition_T": r.condition_T, "A_hat": as_lists(d.A_hat),
        "B_hat": as_lists(d.B_hat), "desired_matrix": as_lists(d.desired),
        "difference": as_lists(d.difference), "K_hat": as_lists(d.K_hat),
        "combined": as_lists(r.combined), "combined_xe": as_lists(r.combined_xe),
        "block_residual": r.block_residual, "direct_error": r.direct_error,
        "combined_eigenvalues": [complex_pair(z) for z in r.combined_eigenvalues],
        "combined_expected": [complex_pair(z) for z in r.combined_expected],
        "combined_max_error": r.combined_max_error,
        "separation_verdict": separation_verdict(r),
        "exact_errors": r.exact_errors.tolist(), "rounding_errors": r.rounding_errors.tolist(),
        "max_exact_error": r.max_exact_error, "max_rounding_error": r.max_rounding_error,
        "rounding_method": r.rounding_method, "high_precision": r.high_precision}
    if not r.observable:
        out["unobservable_eigenvalues"] = [complex_pair(z) for z in r.unobservable]
    if r.unreachable:
        out["unreachable"] = [complex_pair(z) for z in r.unreachable]
    if r.undetectable:
        out["undetectable"] = [complex_pair(z) for z in r.undetectable]
    if r.notes:
        out["notes"] = findings_json(r.notes, "OBS", Severity.NOTE)
    if r.warnings:
        out["warnings"] = findings_json(r.warnings, "OBS")
    return out


# -- RUN1, RUN2 ----------------------------------------------------------------------------

@to_json.register
def _(r: Response) -> dict[str, Any]:
    d: dict[str, Any] = {"dt": r.dt, "steps": r.steps, "x0": r.x0, "t": r.t, "x": r.x,
                         "overflow_at": r.trajectory.overflow_at}
    if r.u is not None:
        d["u_peak"] = r.u_peak
        d["u"] = r.u
    if r.reference is not None:
        d["reference"] = r.reference
        d["y"] = r.y
    if r.warnings:
        d["warnings"] = findings_json(r.warnings, r.name)
    return d


@to_json.register
def _(r: ClosedLoopResponse) -> dict[str, Any]:
    d = to_json.dispatch(Response)(r)
    if r.estimation_error is not None:
        d["x_hat"] = r.x_hat
        d["estimation_error"] = r.estimation_error
        d["estimation_error_norm"] = r.estimation_error_norm
    if r.measures is not None:
        d["measures"] = to_json(r.measures)
    return d


@to_json.register
def _(s: SignalMeasures) -> dict[str, Any]:
    d: dict[str, Any] = {"label": s.label, "unit": s.unit, "initial": s.initial,
                         "final": s.final, "target": s.target, "overshoot": s.overshoot,
                         "peak_time": s.peak_time, "rise_time": s.rise_time,
                         "settling_time": s.settling_time,
                         "steady_state_error": s.steady_state_error}
    if s.decay is not None:
        d["decay"] = {"peak": s.decay.peak, "peak_time": s.decay.peak_time,
                      "settling_time": s.decay.settling_time}
    return d


@to_json.register
def _(r: SpecRow) -> dict[str, Any]:
    return {"quantity": r.quantity, "unit": r.unit, "spec": r.spec, "given": r.given,
            "achieved": r.achieved, "signal": r.signal, "met": r.met}


@to_json.register
def _(m: Measures) -> dict[str, Any]:
    d: dict[str, Any] = {"of": measures_subject(m), "signals": [to_json(s) for s in m.signals],
                         "u_peak": list(m.u_peak), "input_units": list(m.input_units),
                         "t_end": m.t_end}
    if m.estimate_settling is not None:
        d["estimate_settling"] = m.estimate_settling
    if m.specs:
        d["specs"] = [to_json(r) for r in m.specs]
    if m.notes:
        d["notes"] = findings_json(m.notes, "RUN2", Severity.NOTE)
    return d


# -- placement and analysis ----------------------------------------------------------------

@to_json.register
def _(c: QChoice) -> dict[str, Any]:
    return {"q": c.q.tolist(), "objective": c.objective, "value": _num(c.value),
            "default_value": _num(c.default_value), "gain": _num(c.gain),
            "evaluations": c.evaluations}


def _plain(v: Any) -> Any:
    """A placement's method-specific detail as data (a registered result type through
    :func:`to_json`)."""
    try:
        return to_json(v)
    except TypeError:
        return v


@to_json.register
def _(p: Placement) -> dict[str, Any]:
    d: dict[str, Any] = {"method": p.method, "K": np.asarray(p.K).tolist(),
                         "poles": [complex_pair(x) for x in p.poles],
                         "eigenvalues": [complex_pair(z) for z in p.eigenvalues],
                         "pole_errors": p.pole_errors.tolist(),
                         "max_pole_error": p.max_pole_error, "norm_K": p.norm_K,
                         "kappa_V": p.kappa_V}
    if p.q is not None:
        d["q"] = p.q.tolist()
    if p.notes:
        d["notes"] = findings_json(p.notes)
    if p.details:
        d["details"] = {k: _plain(v) for k, v in p.details.items()}
    return d


@to_json.register
def _(r: SpeedRow) -> dict[str, Any]:
    return {"label": r.label, "speed": r.speed,
            "observer_poles": [complex_pair(p) for p in r.observer_poles],
            "L": None if r.L is None else r.L.tolist(), "norm_L": _num(r.norm_L),
            "noise_dc_gain": _num(r.noise_dc), "noise_h2": _num(r.noise_h2),
            "estimate_settling": _num(r.estimate_settling),
            "response_settling": _num(r.response_settling), "u_peak": _num(r.u_peak),
            "status": r.status, "notes": findings_json(r.notes)}


@to_json.register
def _(c: SpeedComparison) -> dict[str, Any]:
    return {"model": c.model, "pole_set": c.pole_set,
            "poles": [complex_pair(p) for p in c.poles],
            "rows": [to_json(r) for r in c.rows],
            "skipped": {f"{k:g}": stopped_json(v) for k, v in c.skipped.items()}}
