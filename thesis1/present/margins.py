"""What the presenters show of MARGINS (:class:`thesis1.stages.margins.Margins`): its sections
for the listing and the app, its one-line summary, its JSON — registered with the one dispatch
of :mod:`thesis1.present.results`.

JSON (``stages.MARGINS``; null where a margin does not exist, e.g. no gain change upward makes
the loop unstable)::

    loop_at_a_time[i]        input i, the other loops closed: input, label, gain_margin (the
                             factor above 1), gain_margin_omega, gain_margin_low (below 1),
                             gain_margin_low_omega, phase_margin (deg), crossover (rad/s),
                             delay_margin (s), disk_margin, disk_margin_omega
    multiloop_disk_margin    2 / max σ̄(S − T);  multiloop_disk_omega
    sensitivity_peak_db      ‖S‖∞ = max σ̄((I + L)⁻¹), dB;  sensitivity_peak_omega (rad/s)
    complementary_peak_db    ‖T‖∞, dB
    iso14839_zone            "A" (< 9.5 dB), "B" (< 12), "C" (< 14), "D" (above)
    stable                   the closed loop is stable (else every margin is null)
    observer                 the same keys with the estimator in the loop (null: no OBS)
    lqr_guarantee            LQR with a diagonal R: gain 1/2 to ∞, phase ≥ 60° per loop
    findings                 [{stage, code, severity, message, values}]

Nothing here computes a result: the numbers are the stage's.
"""

from __future__ import annotations

import math
from typing import Any

from ..stages.margins import LoopMargins, LoopSet, Margins
from .findings import Severity, finding_text, findings_json
from .results import Kind, Role, Section, sections, summary, to_json

__all__ = ["margins_sections", "margins_summary", "margins_json", "loop_table", "HEADING",
           "sensitivity_text", "sensitivity_panels", "draw_sensitivity",
           "LQR_GUARANTEE"]

HEADING = "STABILITY MARGINS AT THE PLANT INPUT, L(s) = −K (sI − A)⁻¹ B"
LQR_GUARANTEE = "LQR (diagonal R) guarantees per loop: gain 1/2 to ∞, phase margin ≥ 60°"


def _f(x: float | None, fmt: str = ".7g") -> str:
    if x is None:
        return "none"
    if x == math.inf:
        return "inf"
    return format(x, fmt)


def _db(x: float | None) -> str:
    return "-" if x is None else ("inf" if x == math.inf else f"{x:.4g} dB")


def loop_table(s: LoopSet) -> str:
    """One row per input: the gain margins (factors), phase margin, crossover, delay margin,
    disk margin."""
    rows = ["  input  gain up       gain down     phase (deg)   at ω (rad/s)  delay (s)"
            "     disk margin"]
    for lm in s.loop_at_a_time:
        rows.append(f"  {lm.label:<6} {_f(lm.gain_margin):<13} {_f(lm.gain_margin_low):<13} "
                    f"{_f(lm.phase_margin, '.5g'):<13} {_f(lm.crossover, '.5g'):<13} "
                    f"{_f(lm.delay_margin, '.4g'):<13} {_f(lm.disk_margin, '.3e')}")
    return "\n".join(rows)


def _all_loops(s: LoopSet) -> str:
    return (f"  multi-loop disk margin 2/max σ̄(S − T) = {_f(s.multiloop_disk_margin, '.3e')} "
            f"at ω = {_f(s.multiloop_disk_omega, '.5g')} rad/s\n"
            f"  sensitivity peak ‖S‖∞ = {_db(s.sensitivity_peak_db)} at ω = "
            f"{_f(s.sensitivity_peak_omega, '.5g')} rad/s; ‖T‖∞ = "
            f"{_db(_to_db(s.complementary_peak))}\n"
            f"  ISO 14839-3 zone (magnetic-bearing rotors, as a reference: A < 9.5 dB, "
            f"B < 12, C < 14, D above): {s.iso14839_zone}")


def _to_db(x: float | None) -> float | None:
    if x is None:
        return None
    return math.inf if x == math.inf else (20 * math.log10(x) if x > 0 else -math.inf)


def _set_sections(s: LoopSet, title: str) -> list[Section]:
    if not s.stable:
        return [Section(title, "the closed loop is not stable: it has no margins", Kind.TEXT,
                        Role.WARNING)]
    return [Section(title + ": EACH INPUT, THE OTHER LOOPS CLOSED", loop_table(s), Kind.TEXT),
            Section(title + ": ALL INPUTS AT ONCE", _all_loops(s), Kind.TEXT)]


def _finding_section(f) -> Section:
    text = finding_text(f)
    return Section.note(text) if f.severity == Severity.NOTE else Section.warning(text)


@sections.register
def margins_sections(result: Margins) -> list[Section]:
    """MARGINS's blocks: the state feedback's margins per input and for all inputs, the same
    with the estimator (where OBS ran), LQR's guarantee, the findings."""
    out = [Section(HEADING, "gain margins: the factors on one input's gain (the others "
                   "closed) at which the loop goes unstable; phase margin mod(∠L, 360°) − 180° "
                   "at the gain crossover; delay margin: the smallest delay that destabilises; "
                   "disk margin α = 2/max|S − T|", Kind.TEXT)]
    out += _set_sections(result.state_feedback, "STATE FEEDBACK u = K x")
    if result.observer is not None:
        out += _set_sections(result.observer, "WITH THE ESTIMATOR u = K x̂ (DOYLE 1978)")
    if result.lqr_guarantee:
        out.append(Section.note(LQR_GUARANTEE))
    return out + [_finding_section(f) for f in result.warnings + result.notes]


@summary.register
def margins_summary(result: Margins) -> str:
    """One line: the smallest gain change that destabilises, the disk margin, ‖S‖∞."""
    s = result.state_feedback
    if not s.stable:
        return "MARGINS: the closed loop is not stable: no margins"
    changes = [lm.gain_change for lm in s.loop_at_a_time if lm.gain_change is not None]
    gain = (f"a gain change of {100 * min(changes):.2g} % destabilises" if changes
            else "no gain change destabilises")
    return (f"MARGINS: {gain}; disk margin {_f(s.multiloop_disk_margin, '.2e')}; "
            f"‖S‖∞ {_db(s.sensitivity_peak_db)} (ISO 14839-3 zone {s.iso14839_zone})")


def _loop_json(lm: LoopMargins) -> dict[str, Any]:
    return {"input": lm.input + 1, "label": lm.label,
            "gain_margin": lm.gain_margin, "gain_margin_omega": lm.gain_margin_omega,
            "gain_margin_low": lm.gain_margin_low,
            "gain_margin_low_omega": lm.gain_margin_low_omega,
            "phase_margin": lm.phase_margin, "crossover": lm.crossover,
            "delay_margin": lm.delay_margin, "disk_margin": lm.disk_margin,
            "disk_margin_omega": lm.disk_margin_omega}


def _set_json(s: LoopSet) -> dict[str, Any]:
    return {"stable": s.stable,
            "loop_at_a_time": [_loop_json(lm) for lm in s.loop_at_a_time],
            "multiloop_disk_margin": s.multiloop_disk_margin,
            "multiloop_disk_omega": s.multiloop_disk_omega,
            "sensitivity_peak_db": s.sensitivity_peak_db,
            "sensitivity_peak_omega": s.sensitivity_peak_omega,
            "complementary_peak_db": _to_db(s.complementary_peak),
            "iso14839_zone": s.iso14839_zone}


@to_json.register
def margins_json(result: Margins) -> dict[str, Any]:
    """MARGINS as plain data (the keys of this module's docstring)."""
    d = _set_json(result.state_feedback)
    d["observer"] = None if result.observer is None else _set_json(result.observer)
    d["method"] = result.method
    d["lqr_guarantee"] = result.lqr_guarantee
    d["findings"] = findings_json(result.warnings + result.notes)
    return d


# -- the figure: σ̄(S) and σ̄(T) against ω (plotext, as FREQ's Bode panels) -------------------

S_COLOR = "red"
T_COLOR = "blue"
PANEL_ROWS = 14


def draw_sensitivity(plt, s: LoopSet, width: int = 100, height: int = PANEL_ROWS,
                     mono: bool = False, title: str | None = None) -> str:
    """σ̄(S) (red / ``•``) and σ̄(T) (blue / ``+``) in dB against log₁₀ ω on one panel, the
    peak ‖S‖∞ marked by a horizontal line; returns the axis label."""
    import numpy as np

    from .bode import _curve, _frame

    w = np.asarray(s.omega, dtype=float)
    with np.errstate(divide="ignore"):
        sS = 20 * np.log10(np.asarray(s.sigma_S, dtype=float))
        sT = 20 * np.log10(np.asarray(s.sigma_T, dtype=float))
    _curve(plt, w, sS, S_COLOR, mono)
    _curve(plt, w, sT, T_COLOR, mono)
    both = np.concatenate([sS, sT])
    both = both[np.isfinite(both)]
    lo, hi = (float(both.min()), float(both.max())) if len(both) else (-1.0, 1.0)
    lo = max(lo, hi - 200.0)                 # the peak's neighbourhood, not the tails' depth
    _frame(plt, float(w[0]), float(w[-1]), lo, hi, width, height)
    if title:
        plt.title(title)
    return "σ̄(S), σ̄(T) (dB)"


def sensitivity_panels(result: Margins, width: int, mono: bool,
                       rows: int = PANEL_ROWS) -> list[str]:
    """The lines of MARGINS's figure: a panel for the state feedback, one for the loop with
    the estimator (each on a plotext figure of its own, with a legend line)."""
    from .bode import _legend, _panel

    out = []
    for s in (result.state_feedback, result.observer):
        if s is None or not s.stable or not len(s.omega):
            continue
        label, text = _panel(lambda fig: draw_sensitivity(fig, s, width=width, height=rows,
                                                          mono=mono), width, rows)
        head = "state feedback" if s.kind == "state feedback" else "with the estimator"
        out.append(f" {head}: {label}:   "
                   + _legend([("σ̄(S)", S_COLOR), ("σ̄(T)", T_COLOR)], mono)
                   + f"   ‖S‖∞ = {_db(s.sensitivity_peak_db)}")
        out.append(text)
    return out


def sensitivity_text(result: Margins, width: int = 100, mono: bool = True) -> str:
    """MARGINS's figure as text (plain markers when ``mono``, else ANSI colours)."""
    from .plots import drawn_text

    return drawn_text(lambda: sensitivity_panels(result, width, mono), mono=mono)
