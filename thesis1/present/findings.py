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

__all__ = ["words", "finding_text", "registered_codes", "Finding", "Severity", "Stopped"]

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


# --- The codes, grouped by the stage that emits them.  Keep each group in its own block ----------
# (several people add codes at once: a block per stage keeps their edits apart).

# --- ABMAT, EIGEN, RUN1 --------------------------------------------------------------------------

# --- COM, TMAT, ATRA, SEIG, DEIG, GAIN, placement methods ---------------------------------------

# --- COE (and output feedback) ------------------------------------------------------------------

# --- OBS -----------------------------------------------------------------------------------------

# --- RUN2 and the step measures -------------------------------------------------------------------

# --- FREQ ----------------------------------------------------------------------------------------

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
