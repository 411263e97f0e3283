"""The sections and the one-line summary of every stage result, under THESIS1's headings.

One function pair per result type, registered with :func:`thesis1.present.results.sections`
and :func:`~thesis1.present.results.summary`; the results themselves hold numbers, arrays and
their notes only.  RUN2's STEP MEASURES and SPECIFICATIONS AGAINST ACHIEVED tables are written
here too (:func:`measures_table`, :func:`spec_table`), and DEIG's POLES FROM SPECIFICATIONS
(:func:`specs_formulas`).

Nothing here computes a result: every figure shown was computed by the stage.
"""

from __future__ import annotations

import math
import textwrap
from typing import Any, Iterable, Sequence

import numpy as np

from ..numbers import complex_text, measure_text
from ..placement.sensitivity import HIGH_PRECISION_DIGITS
from ..poles import (POLE_WARNING, SPlane, Stability, correct_digits, placement_status,
                     pole_text)
from ..specs import rise_time_factor
from ..stages.abmat import Abmat
from ..stages.atra import Atra
from ..stages.coe import Coe
from ..stages.com import Com
from ..stages.deig import Deig
from ..stages.eigen import Eigen
from ..stages.gain import Gain
from ..stages.obs import Obs
from ..stages.run1 import Response
from ..stages.run2 import ClosedLoopResponse, Measures
from ..stages.seig import Seig
from ..stages.tmat import Tmat
from ..findings import Finding
from .findings import finding_text
from .results import Kind, Role, Section, sections, summary

__all__ = ["measures_table", "spec_table", "specs_formulas", "form_text", "error_text",
           "measure_text", "MEASURES_WIDTH", "abmat_condition_notes", "warning_sections",
           "note_sections", "stability_text", "measures_subject", "RESPONSE_HEADINGS",
           "STAGE_TITLES", "stage_title", "coe_verdict", "obs_verdict", "separation_verdict",
           "observer_source"]


# -- the stages' titles (the app's stage panel) ---------------------------------------------

#: What each stage computes, in a few words (the app's title line over a stage).
STAGE_TITLES = {
    "ABMAT": "state-space matrices A, B from the oil-film coefficients",
    "EIGEN": "open-loop eigenvalues and modes",
    "RUN1": "open-loop response",
    "COM": "controllability matrix and the selected vectors P",
    "TMAT": "P⁻¹, the rows e_i and the transformation T",
    "ATRA": "the companion form Â = T A T⁻¹, B̂ = T B",
    "SEIG": "the rows k_i of Â and B̂",
    "DEIG": "the desired companion matrix",
    "GAIN": "the feedback gain K = K̂ T",
    "OBS": "the estimator x̂' = A x̂ + B u + L (y − C x̂), checked",
    "COE": "the closed loop A + B K, checked",
    "RUN2": "closed-loop response",
    "FREQ": "frequency response and unbalance, open and closed loop (§3.2.4)",
    "MARGINS": "stability margins at the plant input",
}


def stage_title(result: Any) -> str:
    """The title of a stage's result (by its stage name, :data:`STAGE_TITLES`)."""
    return STAGE_TITLES[result.name]


# -- findings as sections ------------------------------------------------------------------

def warning_sections(stage: str, items: Iterable[Finding]) -> list[Section]:
    """One WARNING section per finding, its words after its stage (``"COM: cond(P) = …"``)."""
    return [Section.warning(finding_text(f, with_stage=True)) for f in items]


def note_sections(stage: str, items: Iterable[Finding]) -> list[Section]:
    """One NOTE section per finding, its words alone."""
    return [Section.note(finding_text(f)) for f in items]



def stability_text(s: Stability) -> str:
    """How the eigenvalues lie (:func:`thesis1.poles.stability`): "asymptotically stable",
    "marginally stable (on the imaginary axis: …)", or "NOT stable: " and why — each
    eigenvalue with Re > 0, each repeated axis eigenvalue short of eigenvectors and how it
    grows."""
    if s.asymptotic:
        return s.verdict
    if s.verdict == "marginally stable":
        return f"marginally stable (on the imaginary axis: {pole_text(s.on_axis)})"
    reasons = [f"{complex_text(z, 4)} has Re > 0" for z in s.right_half]
    for centre, size, kernel in s.defective:
        times = {2: "double", 3: "triple"}.get(size, f"{size}-fold")
        growth = size - kernel
        reasons.append(f"{complex_text(centre, 4)} is a {times} eigenvalue on the imaginary "
                       f"axis with {kernel} eigenvector{'s' if kernel != 1 else ''} (it grows "
                       f"like t{'' if growth == 1 else '^' + str(growth)})")
    return "NOT stable: " + "; ".join(reasons)


# -- ABMAT … SEIG --------------------------------------------------------------------------

@summary.register
def _(r: Abmat) -> str:
    return (f"ABMAT: A is {r.A.shape[0]}×{r.A.shape[1]}, "
            f"B is {r.B.shape[0]}×{r.B.shape[1]}")


@sections.register
def _(r: Abmat) -> list[Section]:
    out = []
    if r.damping is not None:
        out.append(Section("DAMPING COEFFICIENTS", r.damping.as_dict(), Kind.COEFFICIENTS))
    out.append(Section("DYNAMIC MATRIX", r.A))
    out.append(Section("INPUT MATRIX", r.B))
    if r.C is not None:
        out.append(Section("OUTPUT MATRIX", r.C))
    return out + [Section.note(t) for t in abmat_condition_notes(r)]


def abmat_condition_notes(r: Abmat) -> list[str]:
    """What the states are and cond(A) in both forms (eq. 3.14's scaling, for a rotor)."""
    if r.condition_A_physical is None:
        return [f"cond(A) = {r.condition_A:.3g}"]
    w = f"ω = {r.reference_frequency:.6g} rad/s"
    out = []
    if r.system.scaling is not None:
        out.append(f"states x/c, x'/(cω), y/c, y'/(cω) and inputs f/(M c ω²) of eq. 3.14, "
                   f"{w}; time stays in seconds, so the eigenvalues are the physical "
                   f"model's; GAIN also gives K in N per m and per m/s")
    out.append(f"cond(A) = {r.condition_A_physical:.3g} in m, m/s; "
               f"{r.condition_A_nondimensional:.3g} in the non-dimensional states of "
               f"eq. 3.14 ({w})")
    return out


@summary.register
def _(r: Eigen) -> str:
    st = ", ".join(f"{k}: {'inf' if math.isinf(v) else format(v, '.4g')} s"
                   for k, v in r.settling_times.items())
    tail = f"; 2 % settling {st}" if r.stable else ""
    return f"EIGEN: {pole_text(r.eigenvalues)} — {stability_text(r.open_loop_stability)}{tail}"


@sections.register
def _(r: Eigen) -> list[Section]:
    return [Section("EIGEN SOLUTION", r.eigenvalues, Kind.EIGENVALUES),
            Section("STABILITY", "open loop: " + stability_text(r.open_loop_stability),
                    Kind.TEXT),
            Section("MODES", list(r.modes), Kind.MODES),
            Section("S-PLANE", SPlane.of(open_loop=r.eigenvalues), Kind.SPLANE)]


@summary.register
def _(r: Com) -> str:
    s = f"COM: controllability indices ({', '.join(map(str, r.indices))}), rank {r.rank}"
    if not r.controllable:
        s += (f" — partially controllable; uncontrollable: "
              f"{pole_text(r.uncontrollable_eigenvalues)}")
    return s


@sections.register
def _(r: Com) -> list[Section]:
    out = [Section("CONTROLLABILITY MATRIX (B,BA,..(B1,B2)", r.Q),
           Section(f"CRATE SEARCH BY {r.crate.selection.upper()}", r.crate, Kind.CRATE),
           Section("SELECTED CONTROLLABILITY MATRIX", r.P)]
    if not r.controllable:
        n = r.Q.shape[0]
        out.append(Section("PARTIALLY CONTROLLABLE",
                           f"only {r.rank} of {n} states are controllable; "
                           f"these eigenvalues cannot be moved:", Kind.TEXT))
        out.append(Section("UNCONTROLLABLE EIGENVALUES", r.uncontrollable_eigenvalues,
                           Kind.EIGENVALUES))
    return out + warning_sections("COM", r.warnings)


@summary.register
def _(r: Tmat) -> str:
    return f"TMAT: T is {r.T.shape[0]}×{r.T.shape[1]}, cond(T) = {r.condition_T:.3g}"


@sections.register
def _(r: Tmat) -> list[Section]:
    return [Section("INVERSE MATRIX", r.P_inverse),
            Section("TRANSPOSE MATRIX", r.e),
            Section("T-MATRIX", r.T)] + warning_sections("TMAT", r.warnings)


@summary.register
def _(r: Atra) -> str:
    return "ATRA: Â = T A T⁻¹ and B̂ = T B in companion form"


@sections.register
def _(r: Atra) -> list[Section]:
    return [Section("A-TFORMED MATRIX (A*T*AINV)", r.A_hat),
            Section("B-TFORMED MATRIX", r.B_hat)]


@summary.register
def _(r: Seig) -> str:
    return f"SEIG: rows k = ({', '.join(map(str, r.rows))}) of Â and B̂"


@sections.register
def _(r: Seig) -> list[Section]:
    return [Section("COEFF. OF CHARACTERISTIC MATRIX(SYSTEM)", r.A_rows),
            Section("INPUT B-MATRIX OF SYSTEM", r.B_rows)]


# -- DEIG ----------------------------------------------------------------------------------

def form_text(r: Deig) -> str:
    """The desired form DEIG used: one companion matrix, or the blocks and their poles."""
    if r.form == "companion":
        return (f"desired form: companion — one companion matrix of degree "
                f"{len(r.poles)} (eq. 2.71)")
    blocks = " | ".join(pole_text(b) for b in r.partition)
    return (f"desired form: blocks {r.sizes} — one companion block per controllability "
            f"index, poles dealt out by modulus: {blocks}")


def specs_formulas(specs: Any, poles) -> str:
    """How ``specs`` (a :class:`thesis1.model.schema.Specs`) gave ``poles``: the lecture's
    second-order formulas with the numbers (ζ from the overshoot, ωn from the 2 % settling or
    the rise time, the dominant pair, the other poles ``far`` times farther left)."""
    zeta, wn = specs.damping, specs.natural_frequency
    lines = []
    if specs.zeta is not None:
        lines.append(f"ζ = {zeta:.6g} (given)")
    else:
        lines.append(f"ζ = −ln OS / √(π² + ln² OS) = −ln {specs.overshoot:g} / "
                     f"√(π² + ln² {specs.overshoot:g}) = {zeta:.6g}   (overshoot OS)")
    if specs.wn is not None:
        lines.append(f"ωn = {wn:.6g} rad/s (given)")
    elif specs.settling_time is not None:
        lines.append(f"ωn = 4 / (ζ t_s) = 4 / ({zeta:.6g} × {specs.settling_time:g} s) = "
                     f"{wn:.6g} rad/s   (2 % settling time t_s)")
    else:
        lines.append(f"ωn = τ_r(ζ) / t_r = {rise_time_factor(zeta):.6g} / "
                     f"{specs.rise_time:g} s = {wn:.6g} rad/s   (10–90 % rise time t_r; "
                     f"τ_r = ωn t_r of ωn²/(s² + 2ζωn s + ωn²), solved exactly)")
    sigma, wd = zeta * wn, wn * (1.0 - zeta * zeta) ** 0.5
    lines.append(f"dominant pair −ζωn ± jωn√(1 − ζ²) = {-sigma:.6g} ± {wd:.6g}j   "
                 f"(roots of λ² + 2ζωn λ + ωn²)")
    rest = list(poles)[2:]
    if rest:
        lines.append(f"the other {len(rest)}: far · (−ζωn) · (1, 1.1, …) with far = "
                     f"{specs.far:g}: {pole_text(rest)}")
    return "\n".join(lines)


def deig_specs_text(r: Deig) -> str:
    """DEIG's POLES FROM SPECIFICATIONS ("" when the model gave poles)."""
    return specs_formulas(r.specs, r.asked) if r.specs is not None else ""


@summary.register
def _(r: Deig) -> str:
    tail = "" if r.form == "companion" else f" in blocks {r.sizes}"
    return f"DEIG: desired poles {pole_text(r.poles)}{tail}"


@sections.register
def _(r: Deig) -> list[Section]:
    out = [Section("DESIRED MATRIX", r.desired),
           Section("COEFFICIENT OF DESIRED MATRIX", r.desired_rows),
           Section("DESIRED FORM", form_text(r), Kind.TEXT)]
    specs = deig_specs_text(r)
    if specs:
        out.append(Section("POLES FROM SPECIFICATIONS", specs, Kind.TEXT))
    return out + note_sections("DEIG", r.notes) + warning_sections("DEIG", r.warnings)


# -- GAIN, COE -----------------------------------------------------------------------------

def placement_verdict(subject: str, worst: float, desired: Sequence[complex],
                      matched: Sequence[complex], errors: Sequence[float],
                      unreachable: Sequence[complex], reason: str) -> str:
    """The answer to "WHICH ARE SAME AS DESIRED ONES ?" for the eigenvalues named ``subject``
    (``closed-loop``, ``observer``): their digits when ``worst`` is ok, otherwise the
    :func:`placement_status` head and each desired pole missed by more than
    :data:`POLE_WARNING` with where it landed — `` — cannot be reached: {reason}`` after one
    of ``unreachable``."""
    digits = correct_digits(worst)
    status = placement_status(worst)
    if status == "ok":
        return f"{subject} eigenvalues match the desired ones ({digits} digits)"
    bad = []
    for d, z, e in zip(desired, matched, errors):
        if e <= POLE_WARNING:
            continue
        why = (f" — cannot be reached: {reason}"
               if any(abs(d - u) <= 1e-12 * max(1.0, abs(d)) for u in unreachable) else "")
        bad.append(f"{complex_text(d)} landed at {complex_text(z)} (error {e:.1e}){why}")
    head = (f"{subject} eigenvalues do NOT match the desired ones" if status == "failed" else
            f"{subject} eigenvalues match the desired ones to only {digits} digits")
    return head + ": " + "; ".join(bad)


@summary.register
def _(r: Gain) -> str:
    return "GAIN: K = " + "; ".join("[" + ", ".join(f"{v:.6g}" for v in row) + "]"
                                    for row in r.K)


@sections.register
def _(r: Gain) -> list[Section]:
    out = [Section("DIFFERENCE OF EIGEN VALUES", r.difference),
           Section("GAIN MATRIX", r.K_hat),
           Section("TRANSFORMED GAIN MATRIX", r.K)]
    if r.convention == "lecture":
        out.append(Section("GAIN IN THE LECTURE'S SIGN (u = -K x)", r.K_lecture))
    if r.K0 is not None:
        out.append(Section("OUTPUT FEEDBACK GAIN K0 (u = K0 y, eq. 2.6)", r.K0))
    if r.K_physical is not None:
        out.append(Section("GAIN IN PHYSICAL UNITS (N/m, N s/m): f = K x", r.K_physical))
    sign = ("sign convention: u = K x + v (eq. 2.69), closed loop A + B K"
            + ("; the lecture writes u = −K x, with −K" if r.convention == "lecture"
               else ""))
    out.append(Section.note(sign))
    if r.B_m_identity:
        out.append(Section.note("B̂ₘ, the rows k_i of B̂, is the identity here, so "
                                "K̂ = B̂ₘ⁻¹ (A*ₘ − Âₘ) is A*ₘ − Âₘ itself: the DIFFERENCE "
                                "and the GAIN MATRIX are the same (eq. 2.74)"))
    return out + note_sections("GAIN", r.notes)


def coe_verdict(r: Coe) -> str:
    """COE's answer to THESIS1's "WHICH ARE SAME AS DESIRED ONES ?" (LQR's chosen poles, the
    system that cannot be stabilised, or the match of every requested pole)."""
    if r.chosen:
        return (f"LQR chose the closed-loop poles (none was requested): "
                f"{pole_text(r.eigenvalues)}; the loop is {r.stability}")
    if r.unstabilisable:
        return (f"the system cannot be stabilised: the uncontrollable eigenvalue"
                f"{'s' if len(r.unstabilisable) > 1 else ''} "
                f"{pole_text(r.unstabilisable)} (Re ≥ 0) cannot be moved by any feedback")
    stay = (f"; the uncontrollable eigenvalues {pole_text(r.uncontrollable)} stay"
            if len(r.uncontrollable) else "")
    others = ""
    if len(r.other_eigenvalues):
        s = r.closed_loop_stability
        others = (f"; the other {len(r.other_eigenvalues)} eigenvalues (output "
                  f"feedback places only p = {len(r.desired)}) landed at "
                  f"{pole_text(r.other_eigenvalues)}"
                  + (f"; the loop is {s.verdict}" if s is not None else ""))
    how = "" if r.eig_error is None else (
        f" (A + B K's eigenvalues computed in {HIGH_PRECISION_DIGITS}-digit arithmetic; "
        f"eig in double precision reported {r.eig_error:.1e})")
    return placement_verdict("closed-loop", r.max_pole_error, r.desired, r.matched,
                             r.pole_errors, r.unreachable,
                             "(A, B) is not controllable there") + how + stay + others


@summary.register
def _(r: Coe) -> str:
    return f"COE: {coe_verdict(r)}"


@sections.register
def _(r: Coe) -> list[Section]:
    out = [Section("CLOSED LOOP MATRIX AFTER FEEDBACK(A+BK)", r.A_closed),
           Section("EIGEN SOLUTION", r.achieved, Kind.EIGENVALUES),
           Section("WHICH ARE SAME AS DESIRED ONES ?", coe_verdict(r), Kind.TEXT,
                   Role.VERDICT, ok=r.status == "ok")]
    if r.closed_loop_stability is not None:
        out.append(Section("STABILITY",
                           "closed loop: " + stability_text(r.closed_loop_stability), Kind.TEXT))
    if len(r.uncontrollable):
        out.append(Section("UNCONTROLLABLE EIGENVALUES (UNMOVED)", r.uncontrollable,
                           Kind.EIGENVALUES))
    if len(r.other_eigenvalues):
        out.append(Section("THE OTHER EIGENVALUES (NOT PLACED BY OUTPUT FEEDBACK)",
                           r.other_eigenvalues, Kind.EIGENVALUES))
    if r.k_r is not None:
        out.append(Section("REFERENCE GAIN k_r", r.k_r))
    if r.open_loop is not None:
        out.append(Section("S-PLANE", SPlane.of(r.open_loop, r.desired, r.achieved),
                           Kind.SPLANE))
    return out + warning_sections("COE", r.warnings)


# -- OBS -----------------------------------------------------------------------------------

def obs_verdict(r: Obs) -> str:
    """OBS's answer for A − L C."""
    if r.undetectable:
        return (f"the estimation error cannot decay: the unobservable eigenvalue"
                f"{'s' if len(r.undetectable) > 1 else ''} "
                f"{pole_text(r.undetectable)} (Re ≥ 0) cannot be moved by any L "
                f"((A, C) is not detectable)")
    stay = (f"; the unobservable eigenvalues {pole_text(r.unobservable)} stay"
            if len(r.unobservable) else "")
    return placement_verdict("observer", r.max_pole_error, r.desired, r.matched,
                             r.pole_errors, r.unreachable,
                             "(A, C) is not observable there") + stay


def separation_verdict(r: Obs) -> str:
    """OBS's answer for the 2n closed loop (the separation of §2.1)."""
    st = placement_status(r.combined_max_error)
    e = r.combined_max_error
    n2 = len(r.combined_eigenvalues)
    if st == "ok":
        return (f"the {n2} eigenvalues of the loop with the observer are those of A + B K "
                f"and A − L C ({correct_digits(e)} digits; largest relative error {e:.1e})")
    head = ("the loop with the observer does NOT have the poles of A + B K and A − L C"
            if st == "failed" else
            f"the loop with the observer has the poles of A + B K and A − L C to only "
            f"{correct_digits(e)} digits")
    return f"{head}: largest relative error {e:.1e}"


def observer_source(r: Obs) -> str:
    """Where the observer's poles come from: the model's ``observer_poles``, or the speed."""
    return "observer_poles" if r.speed is None else \
        f"speed {r.speed:g} × the controller's poles"


@summary.register
def _(r: Obs) -> str:
    L = "; ".join("[" + ", ".join(f"{v:.6g}" for v in row) + "]" for row in r.L)
    s = (f"OBS: observability indices ({', '.join(map(str, r.indices))}), rank "
         f"{r.rank}; L = {L}; {obs_verdict(r)}")
    if not r.observable:
        s += f"; unobservable: {pole_text(r.unobservable)}"
    return s


@sections.register
def _(r: Obs) -> list[Section]:
    d = r.design
    n = r.L.shape[0]
    out = [Section("OBSERVER POLES", f"{observer_source(r)}: {pole_text(r.requested)}",
                   Kind.TEXT),
           Section("OBSERVABILITY MATRIX (C',A'C',..(C1',C2')", r.Q),
           Section(f"CRATE SEARCH BY {r.crate.selection.upper()} ON (A',C') "
                   f"(b_i = c_i')", r.crate, Kind.CRATE),
           Section("SELECTED OBSERVABILITY MATRIX", d.P)]
    if not r.observable:
        out.append(Section("PARTIALLY OBSERVABLE",
                           f"only {r.rank} of {n} states are observable from y = C x; "
                           f"these eigenvalues cannot be moved by any L (the estimation "
                           f"error keeps them):", Kind.TEXT))
        out.append(Section("UNOBSERVABLE EIGENVALUES", r.unobservable, Kind.EIGENVALUES))
    out += [Section("T-MATRIX OF (A',C')", d.transformation.T),
            Section("A'-TFORMED MATRIX (T*A'*TINV)", d.A_hat),
            Section("B'-TFORMED MATRIX (T*C')", d.B_hat),
            Section("DESIRED OBSERVER MATRIX", d.desired),
            Section("DIFFERENCE OF EIGEN VALUES", d.difference),
            Section("GAIN MATRIX OF (A',C')", d.K_hat),
            Section("OBSERVER GAIN MATRIX L = -(KHAT*T)'", r.L),
            Section("OBSERVER MATRIX (A-LC)", r.A_observer),
            Section("EIGEN SOLUTION", r.eigenvalues, Kind.EIGENVALUES),
            Section("WHICH ARE SAME AS DESIRED OBSERVER POLES ?", obs_verdict(r), Kind.TEXT,
                    Role.VERDICT, ok=r.observer_ok),
            Section("CLOSED LOOP WITH OBSERVER (X,XHAT): [A BK; LC A+BK-LC]", r.combined),
            Section("IN (X,E), E = X-XHAT: [A+BK -BK; 0 A-LC]", r.combined_xe),
            Section("EIGEN SOLUTION (2N)", r.combined_eigenvalues, Kind.EIGENVALUES),
            Section("WHICH ARE THOSE OF A+BK AND A-LC ?", separation_verdict(r),
                    Kind.TEXT, Role.VERDICT, ok=r.separation_ok)]
    return out + note_sections("OBS", r.notes) + warning_sections("OBS", r.warnings)


# -- RUN1, RUN2 ----------------------------------------------------------------------------

@summary.register
def _(r: Response) -> str:
    tail = ""
    if r.u is not None:
        tail = "; peak |u| " + ", ".join(f"{v:.4g}" for v in r.u_peak)
    over = f"; OVERFLOW at t = {r.trajectory.overflow_at:g} s" \
        if r.trajectory.overflow_at is not None else ""
    return (f"{r.name}: {len(r.t)} samples, dt = {r.dt:g} s, x0 = "
            f"({', '.join(f'{v:.4g}' for v in r.x0)}){tail}{over}")


#: THESIS1's headings of the responses (RUN1's free response, RUN2's closed loop).
RESPONSE_HEADINGS = {"RUN1": "OPEN LOOP STATES OF SYSTEM",
                     "RUN2": "CLOSED LOOP STATES AFTER STATE FEEDBACK"}


@sections.register
def _(r: Response) -> list[Section]:
    return [Section(RESPONSE_HEADINGS[r.name], r, Kind.TRACE)] + \
        warning_sections(r.name, r.warnings)


def error_text(r: ClosedLoopResponse) -> str:
    """The estimation error ‖x − x̂‖ at the start, at its peak and at the end."""
    norms = r.estimation_error_norm
    if norms is None or not len(norms):
        return "no samples"
    if float(norms.max()) == 0.0:
        return "‖x − x̂‖ = 0 throughout: x(0) = x̂(0) and the estimate never departs"
    k = int(np.argmax(norms))
    return (f"‖x − x̂‖ (over all states, each in its unit) = {norms[0]:.4g} at t = 0 "
            f"(x̂(0) = 0), peak {norms[k]:.4g} at "
            f"t = {r.t[k]:.4g} s, {norms[-1]:.4g} at t = {r.t[-1]:.4g} s "
            f"({norms[-1] / norms[k]:.2e} of the peak)")


@summary.register
def _(r: ClosedLoopResponse) -> str:
    s = summary.dispatch(Response)(r)
    if r.estimation_error is not None:
        s += "; estimate: " + error_text(r)
    return s


@sections.register
def _(r: ClosedLoopResponse) -> list[Section]:
    out = [Section(RESPONSE_HEADINGS[r.name], r, Kind.TRACE)]
    er = r.error_response()
    if er is not None:
        out.append(Section("ESTIMATION ERROR X-XHAT (XHAT(0) = 0)", er, Kind.TRACE))
        out.append(Section("ESTIMATION ERROR", error_text(r), Kind.TEXT))
    if r.measures is not None:
        out.append(Section("STEP MEASURES", measures_table(r.measures), Kind.TEXT))
        if r.measures.specs:
            out.append(Section("SPECIFICATIONS AGAINST ACHIEVED",
                               spec_table(r.measures), Kind.TEXT))
    return out + warning_sections(r.name, r.warnings)


# -- RUN2's measures as text ---------------------------------------------------------------

#: The widest line of the STEP MEASURES table (an 80-column terminal, less the listing's
#: one-space indent of a text section).
MEASURES_WIDTH = 78


def _row(cells: list[tuple[str, int]]) -> str:
    """One line of a measures table: the first cell left-aligned, the others right."""
    (first, w0), rest = cells[0], cells[1:]
    return f" {first:<{w0}}" + "".join(f" {c:>{w}}" for c, w in rest)


#: (heading, width) of the columns: a step response's, and a decay's (from x0).
_STEP_COLUMNS = (("signal", 8), ("initial", 10), ("final", 10), ("overshoot", 9),
                 ("rise 10-90%", 11), ("settle 2%", 11), ("ss error", 10))
_DECAY_COLUMNS = (("state", 8), ("initial", 10), ("peak |x|", 10), ("at t", 10),
                  ("settled 2%", 11), ("final", 10))


def _step_rows(m: Measures) -> list[str]:
    lines = [_row(list(_STEP_COLUMNS))]
    widths = [w for _, w in _STEP_COLUMNS]
    for s in m.signals:
        cells = [f"{s.label} {s.unit}".strip(), f"{s.initial:.4g}", measure_text(s.final),
                 measure_text(s.overshoot, percent=True), measure_text(s.rise_time, "s"),
                 measure_text(s.settling_time, "s"), measure_text(s.steady_state_error)]
        lines.append(_row(list(zip(cells, widths))))
    return lines


def _decay_rows(m: Measures) -> list[str]:
    lines = [_row(list(_DECAY_COLUMNS))]
    widths = [w for _, w in _DECAY_COLUMNS]
    for s in m.signals:
        d = s.decay
        cells = [f"{s.label} {s.unit}".strip(), f"{s.initial:.4g}",
                 "-" if d is None else f"{d.peak:.4g}",
                 "-" if d is None else measure_text(d.peak_time, "s"),
                 "-" if d is None else measure_text(d.settling_time, "s"),
                 measure_text(s.final)]
        lines.append(_row(list(zip(cells, widths))))
    return lines


def measures_subject(m: Measures) -> str:
    """What RUN2 measured: the outputs of a reference step, or the states from x0."""
    return "states from x0" if m.from_x0 else "outputs y = C x (reference step)"


def measures_table(m: Measures) -> str:
    """RUN2's measures as lines of text, at most :data:`MEASURES_WIDTH` characters each.

    With a reference step: overshoot, rise and settling time of each output; from x0 (an
    initial-condition response, nothing to overshoot): the decay of each state — its peak |x|
    and when, and when the envelope of |x| falls for good within 2 % of that peak."""
    lines = [f" of the {measures_subject(m)}:"]
    if m.from_x0:
        lines += _decay_rows(m)
        lines.append(" peak |x|: largest |x − x∞|; settled 2%: its envelope within 2 % of it")
        lines.append(" (no reference step: no overshoot or rise time to measure)")
    else:
        lines += _step_rows(m)
    if m.u_peak:
        lines += _wrap("peak |u|: " + ", ".join(
            f"u{i + 1} = {v:.6g}" + (f" {u}" if u else "")
            for i, (v, u) in enumerate(zip(m.u_peak, m.input_units))))
    if m.estimate_settling is not None:
        lines += _wrap(f"estimation error ‖x − x̂‖ within 2 % of its peak from t = "
                       f"{measure_text(m.estimate_settling, 's')}")
    for n in m.notes:
        lines += _wrap(f"({finding_text(n)})")
    return "\n".join(lines)


def _wrap(text: str) -> list[str]:
    """A sentence under a measures table, in lines of at most :data:`MEASURES_WIDTH`."""
    return textwrap.wrap(text, MEASURES_WIDTH - 1, initial_indent=" ", subsequent_indent="  ",
                         break_on_hyphens=False)


def spec_table(m: Measures) -> str:
    """Specification against achieved, one row per quantity."""
    lines = [f" {'':<14} {'specified':>14} {'achieved':>14}  signal   met"]
    for r in m.specs:
        pct = r.quantity == "overshoot"
        spec = measure_text(r.spec, r.unit, pct) + ("" if r.given else " *")
        met = "-" if r.met is None else ("yes" if r.met else "NO")
        lines.append(f" {r.quantity:<14} {spec:>14} {measure_text(r.achieved, r.unit, pct):>14}  "
                     f"{r.signal:<8} {met}")
    if any(not r.given for r in m.specs):
        lines.append(" * implied by ζ and ωn (second-order formulas), not specified")
    return "\n".join(lines)
