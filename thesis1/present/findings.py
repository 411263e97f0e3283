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

from typing import Callable

from ..findings import Finding, Severity, Stopped

__all__ = ["words", "finding_text", "finding_json", "registered_codes", "Finding", "Severity", "Stopped"]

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


def finding_json(f: Finding) -> dict:
    """``{stage, code, severity, message, values}``: a finding in the JSON (issue 24 §1)."""
    return {"stage": f.stage, "code": f.code, "severity": f.severity.value,
            "message": finding_text(f), "values": dict(f.values)}


def registered_codes() -> frozenset[str]:
    """Every code that has its words."""
    return frozenset(_WORDS)


# --- The codes, grouped by the stage that emits them.  Keep each group in its own block ----------
# (several people add codes at once: a block per stage keeps their edits apart).

# --- ABMAT, EIGEN, RUN1 --------------------------------------------------------------------------

# --- COM, TMAT, ATRA, SEIG, DEIG, GAIN, placement methods ---------------------------------------

# --- COE (and output feedback) ------------------------------------------------------------------

# --- OBS -----------------------------------------------------------------------------------------

# --- RUN2 and the step measures -------------------------------------------------------------------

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


# --- MARGINS, LQR --------------------------------------------------------------------------------

# --- Stopped runs (StageError) -------------------------------------------------------------------
