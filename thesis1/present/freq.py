"""What the presenters show of FREQ (:class:`thesis1.stages.freq.Freq`): its sections for the
listing and the app, its one-line summary, its JSON — registered with the one dispatch of
:mod:`thesis1.present.results`.

JSON (``stages.FREQ``; shapes [output][input][omega] and [2][speed], x then y)::

    omega                      rad/s, increasing
    open_loop.magnitude        |G(jω)| of C (jωI − A)⁻¹ B (output unit per input unit)
    open_loop.phase            degrees, unwrapped along ω (``Freq.open_phase``)
    closed_loop.magnitude/.phase   the same of C (jωI − A − B K)⁻¹ B (from v, u = K x + v)
    characteristic_polynomial  Δ(s) of A, highest power first (eq. 3.18)
    peaks                      the open loop's resonances: channel, omega, magnitude_open,
                               magnitude_closed, reduction_db
    unbalance.speed, .amplitude_open, .amplitude_closed (m), .force (N), .force_peak …
    warnings, notes            FREQ's findings: {stage, code, severity, message, values}

Nothing here computes a result: the numbers are the stage's.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..stages.freq import Freq
from .findings import finding_json, finding_text
from .format import fortran_e, printable
from .results import Kind, Section
from .results import sections, summary, to_json

__all__ = ["freq_sections", "freq_summary", "freq_json", "polynomial_text", "shown_channels",
           "FEEDBACK_HEADING"]

FEEDBACK_HEADING = "WHAT THE FEEDBACK REMOVES AT EACH RESONANCE (OPEN LOOP)"
_SUP = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")


def _g(x: float, digits: int = 6) -> str:
    return "inf" if x == math.inf else ("-" if not math.isfinite(x) else f"{x:.{digits}g}")


def polynomial_text(coefficients: np.ndarray, var: str = "s") -> str:
    """``s⁴ + 1.414 s³ + …`` (highest power first; zeros left out)."""
    c = np.asarray(coefficients, dtype=float)
    n = len(c) - 1
    terms = []
    for k, a in enumerate(c):
        if a == 0:
            continue
        p = n - k
        mono = "" if p == 0 else (var if p == 1 else var + str(p).translate(_SUP))
        num = _g(abs(a), 8)
        num = "" if (num == "1" and p) else num
        body = f"{num} {mono}".strip() if num and mono else (num or mono)
        terms.append(("− " if a < 0 else "+ ") + body)
    if not terms:
        return "0"
    text = " ".join(terms)
    return text[2:] if text.startswith("+ ") else "−" + text[1:]


def shown_channels(result: Freq) -> list[tuple[int, int]]:
    """The channels the Bode plots draw: a rotor's direct displacement channels T₁₁ (x/U_x)
    and T₃₂ (y/U_y, eq. 3.21); otherwise every channel, up to four (the highest peaks)."""
    p, m = result.open_loop.shape[:2]
    labels = result.output_labels
    if "x" in labels and "y" in labels and m == 2 and result.input_labels == ("U_x", "U_y"):
        return [(labels.index("x"), 0), (labels.index("y"), 1)]
    pairs = [(i, j) for i in range(p) for j in range(m)]
    if len(pairs) <= 4:
        return pairs
    peak = {(i, j): float(np.nanmax(result.open_magnitude[i, j])) for i, j in pairs}
    return sorted(sorted(pairs, key=lambda ij: -peak[ij])[:4])


def _channel_table(result: Freq) -> str:
    n = len(result.characteristic_polynomial) - 1
    head = "  T_ij  output/input  " + " ".join(
        f"{('s' + str(n - 1 - k).translate(_SUP)) if n - 1 - k > 1 else ('s' if n - 1 - k == 1 else '1'):>15}"
        for k in range(n)) + "   eq."
    rows = [head]
    for ch in result.channels:           # coefficients below their rounding level are 0 (FREQ)
        io = f"{printable(result.output_labels[ch.output])}/{result.input_labels[ch.input]}"
        cells = " ".join(fortran_e(float(v)) for v in ch.numerator)
        rows.append(f"  {ch.name:<5} {io:<13} {cells}   {ch.equation or ''}".rstrip())
    return "\n".join(rows)


def _peak_table(result: Freq) -> str:
    rows = ["  T_ij  output/input    ω (rad/s)     |G| open    |G| closed   removed (dB)"]
    for p in result.peaks:
        io = f"{printable(result.output_labels[p.output])}/{result.input_labels[p.input]}"
        rows.append(f"  {p.channel:<5} {io:<13} {p.omega:>12.6g} {p.magnitude_open:>12.5g} "
                    f"{p.magnitude_closed:>12.5g} {_g(p.reduction_db, 5):>13}")
    return "\n".join(rows)


def _closed_peak_table(result: Freq) -> str:
    rows = ["  T_ij  output/input    ω (rad/s)   |G| closed"]
    for p in result.closed_peaks:
        io = f"{printable(result.output_labels[p.output])}/{result.input_labels[p.input]}"
        rows.append(f"  {p.channel:<5} {io:<13} {p.omega:>12.6g} {p.magnitude_closed:>12.5g}")
    return "\n".join(rows)


def _um(x: float) -> str:
    return f"{x * 1e6:.4g} µm"


def _db(a: float, b: float) -> str:
    return _g(20 * math.log10(a / b), 4) if a > 0 and b > 0 else "-"


def _unbalance_text(result: Freq) -> str:
    u = result.unbalance
    lines = [f"  m·e = {u.mass_eccentricity:g} kg·m, f = m e Ω² (cos Ωt, sin Ωt); "
             f"{len(u.speed)} speeds, {_g(u.speed[0], 4)}–{_g(u.speed[-1], 4)} rad/s",
             "  direction   peak open          at Ω (rad/s)   peak closed        at Ω (rad/s)"]
    for d, name in enumerate("xy"):
        lines.append(f"  {name:<11} {_um(u.peak_open[d]):<18} {u.peak_open_speed[d]:<14.6g} "
                     f"{_um(u.peak_closed[d]):<18} {u.peak_closed_speed[d]:<.6g}")
    for d, name in enumerate("xy"):
        w, top, low = u.peak_open_speed[d], u.peak_open[d], u.closed_at_open_peak[d]
        lines.append(f"  at the open-loop peak of {name} (Ω = {w:.6g} rad/s): open {_um(top)}, "
                     f"closed {_um(low)}: the feedback removes {_db(top, low)} dB, "
                     f"{_um(top - low)}")
    lines.append(f"  largest control force |K x| along the closed-loop orbit: "
                 f"{u.force_peak:.5g} N at Ω = {u.force_peak_speed:.6g} rad/s")
    return "\n".join(lines)


@sections.register
def freq_sections(result: Freq) -> list[Section]:
    """FREQ's blocks: Δ(s), the T_ij, the cross-term check, the grid, the resonances and
    what the feedback removes, the unbalance response, the warnings."""
    out = [Section("CHARACTERISTIC EQUATION Δ(s) = |sI − A| (EQ. 3.18)",
                   "open loop:   " + polynomial_text(result.characteristic_polynomial)
                   + "\nclosed loop: " + polynomial_text(result.closed_polynomial), Kind.TEXT),
           Section("TRANSFER FUNCTIONS T_ij(s) = N_ij(s)/Δ(s) OF G(s) = C|sI − A|⁻¹B "
                   "(EQ. 3.17, 3.19)", _channel_table(result), Kind.TEXT)]
    grid = ("a decade below the slowest to a decade above the fastest mode"
            + (" not at zero" if result.zero_modes else "") + ", with each peak added"
            if result.grid == "default" else "the model's freq")
    out.append(Section("FREQUENCY RESPONSE", (
        f"{len(result.omega)} frequencies, {_g(result.omega[0], 5)}–{_g(result.omega[-1], 5)} "
        f"rad/s ({grid}); one Schur reduction per loop; condition κ₁ of jωI − A (estimated) "
        f"at most "
        f"{result.condition_open:.2g} (open), {result.condition_closed:.2g} (closed); "
        f"N_ij/Δ reproduce G to {result.polynomial_error:.1e}"), Kind.TEXT))
    if result.peaks:
        out.append(Section(FEEDBACK_HEADING, _peak_table(result), Kind.TEXT))
    else:
        out.append(Section(FEEDBACK_HEADING, "no resonance (no |G| has a peak) in the grid",
                           Kind.TEXT))
    if result.closed_peaks:
        out.append(Section("RESONANCES OF THE CLOSED LOOP", _closed_peak_table(result),
                           Kind.TEXT))
    if result.unbalance is not None:
        out.append(Section("UNBALANCE RESPONSE (STEADY-STATE ORBIT)", _unbalance_text(result),
                           Kind.TEXT))
    return out + [Section.note(finding_text(n)) for n in result.notes] + \
        [Section.warning(finding_text(w, with_stage=True)) for w in result.warnings]


@summary.register
def freq_summary(result: Freq) -> str:
    """One line: the grid, the largest resonance and what the feedback removes there, the
    unbalance peak open against closed."""
    text = (f"FREQ: {len(result.omega)} frequencies {_g(result.omega[0], 4)}–"
            f"{_g(result.omega[-1], 4)} rad/s")
    if result.peaks:
        q = max(result.peaks, key=lambda q: (q.omega, q.magnitude_open))
        text += (f"; resonance {q.channel} at {q.omega:.5g} rad/s, {_g(q.reduction_db, 3)} dB "
                 f"removed by the feedback")
    u = result.unbalance
    if u is not None:
        text += (f"; unbalance peak x {_um(u.peak_open[0])} open, {_um(u.peak_closed[0])} "
                 f"closed; |K x| ≤ {u.force_peak:.3g} N")
    return text


@to_json.register
def freq_json(result: Freq) -> dict[str, Any]:
    """FREQ as plain data (the keys documented in the README's JSON section)."""
    d: dict[str, Any] = {
        "omega": result.omega,
        "outputs": list(result.output_labels), "inputs": list(result.input_labels),
        "open_loop": {"magnitude": result.open_magnitude, "phase": result.open_phase},
        "closed_loop": {"magnitude": result.closed_magnitude, "phase": result.closed_phase},
        "characteristic_polynomial": result.characteristic_polynomial,
        "closed_loop_polynomial": result.closed_polynomial,
        "channels": [{"name": c.name, "output": c.output, "input": c.input,
                      "numerator": c.numerator, "equation": c.equation}
                     for c in result.channels],
        "peaks": [{"channel": p.channel, "output": p.output, "input": p.input,
                   "omega": p.omega, "magnitude_open": p.magnitude_open,
                   "magnitude_closed": p.magnitude_closed,
                   "reduction_db": p.reduction_db} for p in result.peaks],
        "closed_loop_peaks": [{"channel": p.channel, "output": p.output, "input": p.input,
                               "omega": p.omega, "magnitude": p.magnitude_closed}
                              for p in result.closed_peaks],
        "condition": {"open": result.condition_open, "closed": result.condition_closed},
        "polynomial_error": result.polynomial_error,
        "grid": result.grid,
        "notes": [finding_json(f) for f in result.notes],
        "warnings": [finding_json(f) for f in result.warnings],
    }
    ct = result.cross_terms
    if ct is not None:
        d["cross_terms"] = {"angle_deg": ct.angle_deg, "equation": ct.equation,
                            "vanish": ct.vanish, "cxy": ct.cxy, "cyx": ct.cyx,
                            "reduced_error": ct.reduced_error}
    u = result.unbalance
    if u is not None:
        d["unbalance"] = {
            "mass_eccentricity": u.mass_eccentricity, "speed": u.speed,
            "amplitude_open": u.amplitude_open, "amplitude_closed": u.amplitude_closed,
            "force": u.force,
            "peak_open": list(u.peak_open), "peak_open_speed": list(u.peak_open_speed),
            "peak_closed": list(u.peak_closed), "peak_closed_speed": list(u.peak_closed_speed),
            "closed_at_open_peak": list(u.closed_at_open_peak),
            "force_peak": u.force_peak, "force_peak_speed": u.force_peak_speed}
    return d
