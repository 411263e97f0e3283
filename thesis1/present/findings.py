"""The words of every finding: one function per code, the only place a finding becomes text.

:func:`finding_text` turns a :class:`~thesis1.findings.Finding` (or a
:class:`~thesis1.findings.Stopped`) into the sentence the text listing, the app and the JSON's
``message`` show.  Register a code's words with :func:`words`::

    @words("ill-conditioned-P")
    def _(f):
        return f"cond(P) = {f['cond']:.1e}: ... may lose up to {f['digits']} digits"

A code with no registered words is a programming error (:class:`KeyError` names it); a test
checks that every code the engine emits has its words here.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Iterable

from ..findings import Finding, Severity, Stopped
from ..numbers import complex_text, measure_text, pole_text
from ..poles import POLE_WARNING, complex_pair

__all__ = ["words", "finding_text", "registered_codes", "finding_json", "stopped_json",
           "stopped_text", "json_values", "findings_json", "finding_line", "warning_lines",
           "Finding", "Severity", "Stopped"]

_WORDS: dict[str, Callable[[Finding | Stopped], str]] = {}


def words(code: str) -> Callable[[Callable[[Finding | Stopped], str]], Callable]:
    """Register the function that words ``code`` (one per code: a second one is an error)."""
    def register(fn: Callable[[Finding | Stopped], str]) -> Callable:
        if code in _WORDS:
            raise ValueError(f"the finding code {code!r} already has its words")
        _WORDS[code] = fn
        return fn
    return register


def finding_text(f: Finding | Stopped, *, with_stage: bool = False) -> str:
    """The sentence for ``f``; ``with_stage`` prefixes the stage (``"COM: ..."``)."""
    try:
        fn = _WORDS[f.code]
    except KeyError:
        raise KeyError(f"finding code {f.code!r} (stage {f.stage}) has no words in "
                       f"thesis1.present.findings") from None
    text = fn(f)
    return f"{f.stage}: {text}" if with_stage else text


def registered_codes() -> frozenset[str]:
    """Every code that has its words."""
    return frozenset(_WORDS)


#: The stage of a variant the models file refuses (a comparison's method not run): no stage ran.
MODEL = "MODEL"


def finding_line(f: Finding | Stopped) -> str:
    """One line for a list of findings (a comparison's notes, its skipped methods): a note's
    words alone, and a models file's refusal (stage ``MODEL``: the line a file naming it gets);
    a warning's or a stopped run's after its stage."""
    if isinstance(f, Finding) and f.severity == Severity.NOTE or f.stage == MODEL:
        return finding_text(f)
    return finding_text(f, with_stage=True)


def warning_lines(stage: str, items: Iterable[Finding]) -> tuple[str, ...]:
    """Each warning's words after its stage (``"RUN1: dt = …"``)."""
    return tuple(finding_text(f, with_stage=True) for f in items)


def stopped_text(s: Stopped | None) -> str:
    """Why a run stopped, as one line: ``"STAGE: ..."`` (None: it was told to stop early)."""
    if s is None:
        return "the run was stopped before it"
    return finding_text(s, with_stage=True)


def json_values(v: Any) -> Any:
    """A finding's figures as JSON holds them: complex numbers as ``[re, im]``
    (:func:`thesis1.poles.complex_pair`), tuples as lists, numpy scalars as numbers; NaN and
    inf are left to the writer (orjson writes ``null``)."""
    if isinstance(v, dict):
        return {k: json_values(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_values(x) for x in v]
    if isinstance(v, complex):
        return complex_pair(v)
    if hasattr(v, "item") and not isinstance(v, (str, bytes)):     # a numpy scalar
        return json_values(v.item())
    return v


def finding_json(f: Finding, stage: str = "",
                 severity: Severity = Severity.WARNING) -> dict[str, Any]:
    """``{stage, code, severity, message, values}`` (``stage`` and ``severity`` are kept for
    the callers' signature: a Finding carries its own)."""
    return {"stage": f.stage, "code": f.code, "severity": f.severity.value,
            "message": finding_text(f), "values": json_values(dict(f.values))}


def findings_json(items: Iterable[Finding], stage: str = "",
                  severity: Severity = Severity.WARNING) -> list[dict[str, Any]]:
    """:func:`finding_json` of each."""
    return [finding_json(f, stage, severity) for f in items]


def stopped_json(s: Stopped | None) -> dict[str, Any] | None:
    """``{stage, code, message}`` of a stopped run, None for one that ran to the end."""
    if s is None:
        return None
    return {"stage": s.stage, "code": s.code, "message": finding_text(s)}


# --- The codes, grouped by the stage that emits them.  Keep each group in its own block ----------
# (several people add codes at once: a block per stage keeps their edits apart).

# --- ABMAT, EIGEN, RUN1 --------------------------------------------------------------------------

def _hint(name: str) -> str:
    return ('try desired_form = "blocks", then method = "robust"' if name == "blocks"
            else 'try method = "robust"')


def _mode(z: complex) -> str:
    return f"{z.real:.6g}±{z.imag:.6g}j"


@words("overflow")
def _(f):
    head = f"the response overflows at t = {f['at']:.6g} s and stops there; "
    if not f["unstable"]:
        return (head + "no pole is unstable: the growth is rounding error amplified by an "
                       "ill-conditioned matrix (see κ(V) in `thesis1 compare`)")
    poles = ", ".join(_mode(z) if z.imag else complex_text(z) for z in f["unstable"])
    return head + f"unstable poles: {poles}"


@words("coarse-sampling")
def _(f):
    how = (f"beyond the Nyquist limit π/dt = {f['nyquist']:.3g} rad/s: the samples alias to a "
           f"slower oscillation" if f["aliased"] else
           f"{f['samples']:.2g} samples per period, fewer than 8: the plot cannot "
           f"show the oscillation")
    return (f"dt = {f['dt']:g} s is too coarse for the mode {_mode(f['mode'])} "
            f"(dt·|Im λ| = {f['turn']:.3g} > π/4; {how}); dt ≤ {f['fine']:g} s resolves it")


def _accuracy_text(accuracy: float) -> str:
    """The estimate rounded up to one significant digit ("7e-05"), so that it stays a bound."""
    if accuracy <= 0:
        return "full accuracy"
    exponent = math.floor(math.log10(accuracy))
    digit = math.ceil(accuracy / 10.0 ** exponent)
    if digit >= 10:
        digit, exponent = 1, exponent + 1
    return f"about {digit}e{exponent:+03d} of its peak"


@words("ill-conditioned-expm")
def _(f):
    accuracy = f["accuracy"]
    if accuracy is None:
        how = "the response is approximate"
    elif not math.isfinite(accuracy):
        how = ("the response is computed in the Schur basis, but its accuracy cannot be "
               "estimated (its perturbed propagations overflow)")
    else:
        how = (f"the response is computed in the Schur basis, accurate to "
               f"{_accuracy_text(accuracy)} (twice its largest change under "
               f"rounding-level perturbations of A)")
    return (f"e^(A dt) is ill-conditioned (condition number {f['condition']:.1e}): {how}; a "
            f"better-conditioned K helps (κ(V) in thesis1 compare)")

# --- COM, TMAT, ATRA, SEIG, DEIG, GAIN, placement methods ---------------------------------------

@words("ill-conditioned-P")
def _(f):
    return (f"cond(P) = {f['cond']:.1e}: the selected controllability vectors are nearly "
            f"dependent and the companion form may lose up to {f['digits']} digits; "
            f"{_hint(f['hint'])}")


@words("ill-conditioned-T")
def _(f):
    return (f"cond(T) = {f['cond']:.1e}: the companion form is ill-conditioned and may lose up "
            f"to {f['digits']} digits; {_hint(f['hint'])}")


@words("unreachable-poles")
def _(f):
    return (f"cannot be reached by any feedback (no uncontrollable eigenvalue is there): "
            f"{pole_text(f['poles'])}")


@words("met-by-uncontrollable")
def _(f):
    return f"met by the uncontrollable eigenvalues: {pole_text(f['poles'])}"


@words("blocks-merged")
def _(f):
    return (f"blocks merged from {tuple(f['indices'])} (the controllability indices) to "
            f"{tuple(f['sizes'])} so that every complex pair stays in one block")


@words("pole-count")
def _(f):
    return (f"expected {f['n_bar']} poles (the controllable part: {f['n_bar']} of {f['n']} "
            f"states) or {f['n']}, got {f['given']}")


@words("pair-split")
def _(f):
    a, b = f["pair"]
    return (f"{f['n_bar']} of the {f['given']} poles go to the controllable part "
            f"({f['n_bar']} of {f['n']} states) and the rest cannot be reached, but that "
            f"splits the pair {complex_text(a)}, {complex_text(b)}; give the {f['n_bar']} "
            f"poles of the controllable part, or the uncontrollable eigenvalues "
            f"{pole_text(f['uncontrollable'])} among the {f['n']}")


@words("placement-method")
def _(f):
    return (f"K by {f['method']}, not THESIS1's companion form"
            + (" (K = K0 C)" if f["output"] else ""))


@words("unused-inputs")
def _(f):
    return (f"input(s) {', '.join(map(str, f['inputs']))} not selected by the crate search: "
            f"zero gain")


def _vector(q) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in q) + ")"


def _pole(z: complex) -> str:
    z = complex(z)
    return f"{z.real:.6g}" if abs(z.imag) < 1e-12 * max(1.0, abs(z)) else \
        f"{z.real:.6g}{z.imag:+.6g}j"


@words("lqr-chose-poles")
def _gain_lqr_chose_poles(f):
    return f"LQR chose the poles {pole_text(f['poles'])} (not requested)"


@words("placed-on-controllable-part")
def _gain_placed_on_controllable_part(f):
    return (f"partially controllable ({f['rank']} of {f['n']} states): placed on the "
            f"controllable part; the uncontrollable eigenvalues {pole_text(f['uncontrollable'])} "
            f"stay")


@words("unreachable-by-feedback")
def _gain_unreachable_by_feedback(f):
    return f"cannot be reached by any feedback: {pole_text(f['poles'])}"


@words("output-places-p")
def _gain_output_places_p(f):
    return (f"output feedback places p = {f['p']} of the {f['n']} poles (eq. 2.7); the other "
            f"{len(f['others'])} landed at {pole_text(f['others'])}")


@words("q-given")
def _gain_q_given(f):
    return f"q = {_vector(f['q'])} given"


@words("q-chosen")
def _gain_q_chosen(f):
    what = "‖K‖" if f["objective"] == "norm" else "κ(V)"
    m = f["m"]
    if math.isinf(f["default_value"]):
        versus = f"q = (1, …, 1)/√{m} loses controllability"
    else:
        versus = (f"{f['gain']:.4g}× smaller than with q = (1, …, 1)/√{m} "
                  f"({f['default_value']:.6g})")
    return f"q = {_vector(f['q'])} chosen to minimise {what}: {f['value']:.6g}, {versus}"


@words("modal-realified")
def _gain_modal_realified(f):
    return ("the desired poles are not in the same form as the open-loop eigenvalues (complex "
            "pairs for complex pairs): K is the real part of eq. 2.31")


@words("modal-approximate")
def _gain_modal_approximate(f):
    return "approximate (B_n is not invertible, m < n): " + "; ".join(
        f"{_pole(d)} lands at {_pole(z)} (error {e:.2g})" for d, z, e in f["misses"])


@words("modal-places-every-pole")
def _gain_modal_places_every_pole(f):
    return "places every pole (B_n (Λ' − Λ) lies in the range of B_n)"


@words("robust-iterations-capped")
def _gain_robust_iterations_capped(f):
    return (f"{f['method']} given {f['count']} of {f['maxiter']} iterations (the budget "
            f"⌊{f['work']:,} / n³⌋ at n = {f['n']}); det V (eigenvector conditioning) is less "
            f"optimised")


@words("scipy-warning")
def _gain_scipy_warning(f):
    return "scipy: " + str(f["message"])


@words("robust-converged")
def _gain_robust_converged(f):
    if f["iterations"] is None:
        return f"{f['method']}: B has full rank, so K is solved directly (no iteration)"
    return f"{f['method']} converged after {f['iterations']} iteration(s)"


@words("singular-B-m")
def _(f):
    return "B̂_m, the rows k_i of B̂, is singular: cannot solve eq. 2.74"


@words("placement-failed")
def _gain_placement_failed(f):
    """A placement method's own line (an argument check, a library's message)."""
    return str(f["reason"])


@words("placement-poles")
def _gain_placement_poles(f):
    """The requested poles cannot be sorted out (split_requested's codes, in its words)."""
    inner = {k: v for k, v in f.values.items() if k not in ("split", "method")}
    return f"{f['method']}: " + finding_text(Stopped(f.stage, f["split"], inner))


@words("riccati-no-solution")
def _gain_riccati_no_solution(f):
    return f"lqr: the Riccati equation has no stabilising solution: {f['reason']}"


@words("ackermann-singular-Q")
def _gain_ackermann_singular_q(f):
    return "ackermann: Q = (b, A b, …) is singular: (A, b) is not controllable"


@words("modal-not-diagonalizable")
def _gain_modal_not_diagonalizable(f):
    return (f"modal: A is not diagonalizable (its modal matrix M has condition number "
            f"{f['cond']:.3g} > {f['limit']:.0e}); eq. 2.24 needs n independent eigenvectors")


@words("direct-not-controllable")
def _gain_direct_not_controllable(f):
    return ("direct: (A, B q) is not controllable: the coefficient matrix of eq. 2.34 is "
            "singular")


@words("direct-no-q")
def _gain_direct_no_q(f):
    return ("direct: no q on the unit sphere keeps (A, B q) controllable (the system is not "
            "cyclic); K = q p cannot place these poles")


@words("robust-scipy-failed")
def _gain_robust_scipy_failed(f):
    return f"robust: scipy.signal.place_poles: {f['reason']}"


@words("output-full-rank")
def _gain_output_full_rank(f):
    z = f["pole"]
    return (f"output: [A − λI, B] has full rank at λ = {z:g}: (A, B) cannot take that pole")


@words("output-CV-singular")
def _gain_output_cv_singular(f):
    return (f"output: C V is singular (cond {f['cond']:.1e}) for every choice of eigenvectors: "
            f"these poles cannot be placed by u = K₀ y")


# --- shared by COE and OBS: an unstable eigenvalue no feedback (no L) can move ------------------

@words("unmovable-unstable")
def _(f):
    z = f["eigenvalues"]
    plural = "s" if len(z) > 1 else ""
    if f["kind"] == "unobservable":
        return (f"not detectable: the unobservable eigenvalue{plural} {pole_text(z)} (Re ≥ 0) "
                f"cannot be moved by any L: the estimation error does not decay")
    return (f"not stabilisable: the uncontrollable eigenvalue{plural} {pole_text(z)} (Re ≥ 0) "
            f"cannot be moved by any feedback")

# --- COE (and output feedback) ------------------------------------------------------------------

@words("output-loop-not-stable")
def _coe_output_loop_not_stable(f):
    return (f"output feedback placed the {f['placed']} poles asked, but the loop is "
            f"{f['stability']}: the other eigenvalues {pole_text(f['others'])} are not all in "
            f"the left half-plane")


@words("partially-controllable")
def _coe_partially_controllable(f):
    return (f"{pole_text(f['poles'])} cannot be reached: (A, B) is only partially controllable "
            f"({f['rank']} of {f['n']} states); give the {f['rank']} poles of the controllable "
            f"part, or the uncontrollable eigenvalues {pole_text(f['uncontrollable'])} among "
            f"the {f['n']}")


def _tried_hint(better, tried) -> str:
    """What COE says of the alternatives it tried: the better ones, else their figures."""
    if better:
        return "; ".join(f"{t} places them to {e:.1e} here" for t, e in better)
    if tried:
        return ("no alternative tried does better here ("
                + ", ".join(f"{t}: {e:.1e}" for t, e in tried) + ")")
    return "no alternative applies here"


@words("pole-error")
def _coe_pole_error(f):
    resid = "" if f["residual"] is None else f"; largest residual {f['residual']:.1e}"
    factors = "A, B, K₀ and C" if f["output"] else "A, B and K"
    fragile = "; the gain is numerically fragile (rounding decides its poles)" \
        if f["fragile"] else ""
    return (f"largest relative pole error {f['error']:.1e} > {f['limit']:g} "
            f"({f['digits']} correct digits{resid}): the exact closed loop of the stored "
            f"{factors} misses by {f['exact']:.1e}, rounding-level changes of them move its "
            f"eigenvalues by {f['rounding']:.1e}{fragile}; "
            f"{_tried_hint(f['better'], f['tried'])}")

# --- OBS -----------------------------------------------------------------------------------------

@words("met-by-unobservable")
def _obs_met_by_unobservable(f):
    return f"met by the unobservable eigenvalues: {pole_text(f['poles'])}"


@words("partially-observable")
def _obs_partially_observable(f):
    return (f"{pole_text(f['poles'])} cannot be reached: (A, C) is only partially observable "
            f"({f['rank']} of {f['n']} states); give the unobservable eigenvalues "
            f"{pole_text(f['unobservable'])} among the observer's {f['n']} poles")


@words("observer-poles-unstable")
def _obs_observer_poles_unstable(f):
    return (f"observer pole(s) {pole_text(f['poles'])} not in the left half-plane: the "
            f"estimation error does not decay")


@words("observer-pole-error")
def _obs_observer_pole_error(f):
    fragile = ("; the observer gain is numerically fragile (rounding decides its poles)"
               if f["fragile"] else "")
    return (f"largest relative observer pole error {f['error']:.1e} > {f['limit']:g} "
            f"({f['digits']} correct digits): the exact A − L C of the stored A, L and C misses "
            f"by {f['exact']:.1e}, rounding-level changes of them move its eigenvalues by "
            f"{f['rounding']:.1e}{fragile}")


@words("combined-pole-error")
def _obs_combined_pole_error(f):
    return (f"the 2n eigenvalues of the loop with the observer miss those of A + B K and "
            f"A − L C by up to {f['error']:.1e} (relative)")


@words("combined-ill-conditioned")
def _obs_combined_ill_conditioned(f):
    return (f"the eigenvalues of the loop in (x, x̂) are ill-conditioned: computed from that "
            f"matrix they agree with those of A + B K and A − L C to only {f['direct']:.1e} "
            f"(relative) — a rounding-level change of its entries moves them that far; in "
            f"(x, e) the matrix is block triangular (zero block {f['residual']:.1e} ‖M‖) and "
            f"they keep {f['digits']} digits")


@words("observer-ill-conditioned-T")
def _obs_observer_ill_conditioned_t(f):
    return (f"cond(T) = {f['cond']:.1e} on (A', C'): the companion form may lose up to "
            f"{f['digits']} digits")


@words("observer-slower")
def _obs_observer_slower(f):
    return (f"the observer's slowest pole (Re {f['observer']:.4g}) is slower than the "
            f"controller's (Re {f['controller']:.4g}): the estimate lags the response (§2.1: "
            f"the estimator should converge fast compared with the system)")


@words("observer-needs-C")
def _obs_observer_needs_c(f):
    return "an observer needs an output matrix C (it estimates x from y = C x)"


@words("observer-poles")
def _obs_observer_poles(f):
    """The observer's poles cannot be sorted out (split_requested's codes, in its words)."""
    inner = {k: v for k, v in f.values.items() if k != "split"}
    return "observer poles: " + finding_text(Stopped(f.stage, f["split"], inner))


@words("singular-C-rows")
def _obs_singular_c_rows(f):
    return "the rows k_i of the transformed C' are singular: cannot solve eq. 2.74 for the observer"


@words("observer-design")
def _obs_observer_design(f):
    return f"observer: {f['reason']}"

# --- RUN2 and the step measures -------------------------------------------------------------------

def _spec_figure(v: float | None, unit: str, quantity: str) -> str:
    return measure_text(v, unit, quantity == "overshoot")


@words("spec-missed")
def _(f):
    what = "is not reached within the run" if f["achieved"] is None else \
        f"{_spec_figure(f['achieved'], f['unit'], f['quantity'])} ({f['signal']})"
    return (f"{f['quantity']} {what} misses the specified "
            f"{_spec_figure(f['spec'], f['unit'], f['quantity'])}")


@words("no-reference-gain")
def _(f):
    return ("the reference gain k_r could not be computed ((A + B K) or C (A + B K)⁻¹ B is "
            "singular)")


@words("no-steady-state")
def _(f):
    return ("the closed loop is not asymptotically stable: no steady state, so no overshoot, "
            "rise or settling time")


@words("rise-unresolved")
def _(f):
    return (f"a rise within one sample interval ({f['signal']}: {f['rise_time']:.3g} s < "
            f"dt = {f['dt']:g} s) is not resolved: lower run2.dt")


@words("not-settled")
def _(f):
    return f"not settled within the run (t = {f['t_end']:.4g} s): lengthen run2.steps or run2.dt"


@words("specs-need-step")
def _(f):
    return ("the specs are figures of a step response: not measured without a reference step "
            "(run2.reference, with C)")

@words("estimate-from-x0")
def _(f):
    return ("estimate settling from e(0) = RUN1's x0 (RUN2 starts at x = x̂ = 0, where the error "
            "stays 0)")


# --- FREQ ----------------------------------------------------------------------------------------

@words("ill-conditioned")
def _freq_ill_conditioned(f):
    where = f"jωI − ({f['loop']}) is ill-conditioned at ω = {f['omega']:.6g} rad/s " \
            f"(condition {f['cond']:.1e}): "
    if f["singular"]:
        return where + ("singular — a pole on the imaginary axis; G is not finite there (NaN, "
                        "null in the JSON)")
    return where + f"G there has about {f['digits']} correct digits"


@words("polynomial-error")
def _freq_polynomial_error(f):
    return (f"the coefficients of T_ij = N_ij/Δ reproduce G(jω) only to {f['error']:.1e} "
            f"(relative): polynomial forms of {f['states']} states lose digits; the frequency "
            f"response is from the state-space solve")


@words("grid-misses-peak")
def _freq_grid_misses_peak(f):
    return (f"the grid steps over the resonance of {f['channel']} at {f['omega']:.6g} rad/s: "
            f"the curve misses its peak by {f['db']:.1f} dB (the peak in PEAKS is refined; "
            f"give more points)")


@words("grid-without-zero-modes")
def _freq_grid_without_zero_modes(f):
    return (f"{f['count']} mode(s) at zero (|λ| ≤ {f['largest']:.1e}, round-off of 0) are left "
            f"out of the default grid, which starts at {f['start']:.4g} rad/s from the modes "
            f"that are not at zero (a pole at 0: |G| may grow without bound towards ω = 0)")


@words("coefficients-at-rounding-level")
def _freq_coefficients_at_rounding_level(f):
    powers = ", ".join("s" + (f"^{p}" if p > 1 else "") if p else "1" for p in f["powers"])
    return (f"Δ(s) of the {f['loop']} loop: the coefficient(s) of {powers} are shown as 0 — "
            f"no larger than what a rounding-level change of A's entries (relative ε) makes of "
            f"them; so are the N_ij coefficients below the rounding of their own products")


@words("unconfirmed-maxima")
def _freq_unconfirmed_maxima(f):
    return (f"{f['count']} local maxima of the {f['loop']} loop's |G| are not listed: a direct "
            f"solve at the peak and at its valleys did not confirm them (a bump of rounding, "
            f"not a resonance)")


@words("observer-separation")
def _freq_observer_separation(f):
    return ("with the observer the closed loop from v to y is the same C(sI − A − BK)⁻¹B: the "
            "estimation error is not excited by v (the separation of §2.1), so its poles do "
            "not appear here")


@words("open-loop-not-stable")
def _freq_open_loop_not_stable(f):
    return (f"the open loop is not asymptotically stable (largest Re λ = {f['real']:.3g}): its "
            f"G(jω) is not a steady-state response (the closed loop's is what the loop "
            f"delivers)")


@words("no-open-loop-orbit")
def _freq_no_open_loop_orbit(f):
    return ("the open loop is not asymptotically stable: it has no steady unbalance orbit "
            "(amplitude_open is G(jΩ)'s, not a response)")


@words("closed-loop-not-stable")
def _freq_closed_loop_not_stable(f):
    return (f"the closed loop is not asymptotically stable (largest Re λ = {f['real']:.3g}): "
            f"its G(jω) is not a steady-state response")


@words("unbalance-nondimensional")
def _freq_unbalance_nondimensional(f):
    return ("the unbalance response is given in the physical states (m, N): with states = "
            "\"nondimensional\" it is not computed; run the model with states = \"physical\" "
            "for it")


def _uncoupled(f) -> str:
    return f"T₃₂ = 1/(M s² + c_{f['direct']} s + k_s)"


@words("cross-terms-vanish")
def _freq_cross_terms_vanish(f):
    return (f"φ₀ = {f['angle_deg']:g}°: the cross damping terms vanish (c_xy = {f['cxy']:.3g}, "
            f"c_yx = {f['cyx']:.3g} N s/m), x and y are uncoupled: {_uncoupled(f)} "
            f"(eq. {f['equation']}); checked on the grid: T₃₂ agrees to "
            f"{f['reduced_error']:.1e} (relative)")


@words("cross-terms-do-not-vanish")
def _freq_cross_terms_do_not_vanish(f):
    film = "180°" if f["film"] == "pi" else "360°"
    return (f"φ₀ = {f['angle_deg']:g}° with the {film} film: the cross terms do NOT vanish "
            f"(c_xy = {f['cxy']:.6g}, c_yx = {f['cyx']:.6g} N s/m: eq. 3.12 gives c_xy = ±c_rs "
            f"there, and c_rs ≠ 0 for ε > 0); eq. {f['equation']}'s {_uncoupled(f)} is off by "
            f"up to {f['reduced_error']:.1e} (relative) on the grid — it holds for the 2π film "
            f"(film = \"2pi\") or ε = 0")


@words("not-in-double-precision")
def _freq_not_in_double_precision(f):
    return (f"the frequency response cannot be computed in double precision "
            f"({f['error']}: {f['reason']})")


@words("not-finite")
def _freq_not_finite(f):
    return "A or A + B K is not finite: no frequency response"


# --- MARGINS, LQR --------------------------------------------------------------------------------

def _loop_name(f) -> str:
    return "" if f.get("loop", "state feedback") == "state feedback" else " (with the estimator)"


@words("tiny-gain-margin")
def _(f):
    way = "an increase" if f["direction"] == "up" else "a decrease"
    return (f"input {f['input']} ({f['label']}){_loop_name(f)}: a gain change of "
            f"{f['change_percent']:.2g} % ({way} to a factor {f['factor']:.7g}) makes the loop "
            f"unstable; its disk margin is {f['disk_margin']:.2g}")


@words("closed-loop-unstable")
def _(f):
    return (f"the closed loop{_loop_name(f)} is not stable: it has no stability margins")


@words("lqr-guarantee-missed")
def _(f):
    def g(x):
        return "none" if x is None else f"{x:.6g}"

    return (f"input {f['input']}: LQR's guaranteed margins (gain 1/2 to ∞, phase ≥ 60°) are not "
            f"met (gain up {g(f['gain_margin'])}, down {g(f['gain_margin_low'])}, phase "
            f"{g(f['phase_margin'])}°): the gain is not the Riccati solution's")


# --- Stopped runs (StageError) -------------------------------------------------------------------

@words("linear-algebra")
def _(f):
    return f"{f['reason']}"


@words("closed-loop-check")
def _(f):
    """COE's check did not pass and COE said nothing itself (Run.warnings adds this)."""
    if f["status"] == "failed":
        return (f"closed-loop eigenvalues do NOT match the desired ones (largest relative "
                f"error {f['max_pole_error']:.1e})")
    return (f"closed-loop eigenvalues match the desired ones to only {f['digits']} digits "
            f"(largest relative error {f['max_pole_error']:.1e} > {POLE_WARNING:g})")


# --- MODEL: a comparison's variant that the models file's checks refuse (not run) ---------------

@words("method-not-applicable")
def _model_method_not_applicable(f):
    """The models file's own words for the method it refuses (the same line a file naming the
    method gets at load)."""
    from ..model.schema import method_not_applicable

    return method_not_applicable(f["method"], f["m"], f["poles"]) or \
        f"method {f['method']!r} does not apply"


@words("output-splits-a-pair")
def _(f):
    return (f"output: cannot choose p = rank C = {f['p']} of the poles without splitting a "
            f"conjugate pair")


@words("model-refused")
def _model_refused(f):
    """The models file's check's own line (bad input is worded where it is found)."""
    return str(f["reason"])
