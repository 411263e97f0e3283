"""The words of the findings, asserted once per code (present/findings.py); every code the
engine can emit has its words; a finding's JSON object."""

from __future__ import annotations

import ast
import math
from pathlib import Path

import orjson
import pytest

from thesis1.findings import Finding, Severity, Stopped
from thesis1.present.findings import (finding_json, finding_line, finding_text,
                                      registered_codes, stopped_json, stopped_text, words)

PACKAGE = Path(__file__).resolve().parents[2] / "thesis1"


def W(stage, code, **values):
    return Finding(stage, code, Severity.WARNING, values)


def N(stage, code, **values):
    return Finding(stage, code, Severity.NOTE, values)


#: (finding, its words) — one per code, figures chosen by hand.
WORDS = [
    (W("COM", "ill-conditioned-P", cond=3.2e9, digits=9, hint="blocks"),
     "cond(P) = 3.2e+09: the selected controllability vectors are nearly dependent and the "
     "companion form may lose up to 9 digits; try desired_form = \"blocks\", then method = "
     "\"robust\""),
    (W("TMAT", "ill-conditioned-T", cond=1.04e12, digits=12, hint="robust"),
     "cond(T) = 1.0e+12: the companion form is ill-conditioned and may lose up to 12 digits; "
     "try method = \"robust\""),
    (W("DEIG", "unreachable-poles", poles=(-3 + 0j, -1 + 2j)),
     "cannot be reached by any feedback (no uncontrollable eigenvalue is there): -3, -1+2j"),
    (N("DEIG", "met-by-uncontrollable", poles=(-0.7 + 0j,)),
     "met by the uncontrollable eigenvalues: -0.7"),
    (N("DEIG", "blocks-merged", indices=(1, 3), sizes=(4,)),
     "blocks merged from (1, 3) (the controllability indices) to (4,) so that every complex "
     "pair stays in one block"),
    (Stopped("MODEL", "method-not-applicable",
             {"method": "ackermann", "m": 2, "poles": (-2 + 0j, -3 + 0j)}),
     "single input only (B has m = 2 columns); use method 'direct' (K = q p, §2.3.4) for m > 1"),
    (Stopped("MODEL", "output-splits-a-pair", {"p": 1, "poles": (-1 + 1j, -1 - 1j)}),
     "output: cannot choose p = rank C = 1 of the poles without splitting a conjugate pair"),
    (Stopped("MODEL", "model-refused",
             {"field": "method", "reason": "output: needs the output matrix C"}),
     "output: needs the output matrix C"),
    (Stopped("DEIG", "pole-count", {"n_bar": 2, "n": 3, "given": 5}),
     "expected 2 poles (the controllable part: 2 of 3 states) or 3, got 5"),
    (Stopped("DEIG", "pair-split", {"n_bar": 1, "n": 2, "given": 2, "pair": (-1 + 1j, -1 - 1j),
                                    "uncontrollable": (-4 + 0j,)}),
     "1 of the 2 poles go to the controllable part (1 of 2 states) and the rest cannot be "
     "reached, but that splits the pair -1+1j, -1-1j; give the 1 poles of the controllable "
     "part, or the uncontrollable eigenvalues -4 among the 2"),
    (N("GAIN", "placement-method", method="robust", output=False),
     "K by robust, not THESIS1's companion form"),
    (N("GAIN", "placement-method", method="output", output=True),
     "K by output, not THESIS1's companion form (K = K0 C)"),
    (N("GAIN", "unused-inputs", inputs=(2, 3)),
     "input(s) 2, 3 not selected by the crate search: zero gain"),
    (Stopped("GAIN", "singular-B-m"), "B̂_m, the rows k_i of B̂, is singular: cannot solve eq. 2.74"),
    (W("COE", "unmovable-unstable", kind="uncontrollable", eigenvalues=(0.5 + 0j,)),
     "not stabilisable: the uncontrollable eigenvalue 0.5 (Re ≥ 0) cannot be moved by any "
     "feedback"),
    (W("OBS", "unmovable-unstable", kind="unobservable", eigenvalues=(0j, 1 + 0j)),
     "not detectable: the unobservable eigenvalues 0, 1 (Re ≥ 0) cannot be moved by any L: the "
     "estimation error does not decay"),
    (W("RUN1", "overflow", at=53.25, unstable=(20 + 0j,)),
     "the response overflows at t = 53.25 s and stops there; unstable poles: 20"),
    (W("RUN2", "overflow", at=7.0, unstable=(1.885 + 3.945j,)),
     "the response overflows at t = 7 s and stops there; unstable poles: 1.885±3.945j"),
    (W("RUN2", "overflow", at=7.0, unstable=()),
     "the response overflows at t = 7 s and stops there; no pole is unstable: the growth is "
     "rounding error amplified by an ill-conditioned matrix (see κ(V) in `thesis1 compare`)"),
    (W("RUN1", "coarse-sampling", dt=0.01, mode=-0.5 + 141.42j, turn=1.4142, nyquist=314.159,
       samples=4.443, aliased=False, fine=0.002),
     "dt = 0.01 s is too coarse for the mode -0.5±141.42j (dt·|Im λ| = 1.41 > π/4; 4.4 samples "
     "per period, fewer than 8: the plot cannot show the oscillation); dt ≤ 0.002 s resolves it"),
    (W("RUN2", "coarse-sampling", dt=0.1, mode=-1 + 150j, turn=15.0, nyquist=31.4159,
       samples=0.419, aliased=True, fine=0.002),
     "dt = 0.1 s is too coarse for the mode -1±150j (dt·|Im λ| = 15 > π/4; beyond the Nyquist "
     "limit π/dt = 31.4 rad/s: the samples alias to a slower oscillation); dt ≤ 0.002 s "
     "resolves it"),
    (W("RUN2", "ill-conditioned-expm", condition=1.7e9, accuracy=6.2e-5),
     "e^(A dt) is ill-conditioned (condition number 1.7e+09): the response is computed in the "
     "Schur basis, accurate to about 7e-05 of its peak (twice its largest change under "
     "rounding-level perturbations of A); a better-conditioned K helps (κ(V) in thesis1 "
     "compare)"),
    (W("RUN2", "ill-conditioned-expm", condition=2e8, accuracy=math.inf),
     "e^(A dt) is ill-conditioned (condition number 2.0e+08): the response is computed in the "
     "Schur basis, but its accuracy cannot be estimated (its perturbed propagations overflow); "
     "a better-conditioned K helps (κ(V) in thesis1 compare)"),
    (W("RUN1", "ill-conditioned-expm", condition=3e7, accuracy=None),
     "e^(A dt) is ill-conditioned (condition number 3.0e+07): the response is approximate; a "
     "better-conditioned K helps (κ(V) in thesis1 compare)"),
    (W("RUN2", "spec-missed", quantity="overshoot", unit="", achieved=0.4321, signal="y1",
       spec=0.1),
     "overshoot 43.2 % (y1) misses the specified 10 %"),
    (W("RUN2", "spec-missed", quantity="settling time", unit="s", achieved=None, signal="y1",
       spec=4.0),
     "settling time is not reached within the run misses the specified 4 s"),
    (Stopped("RUN2", "no-reference-gain"),
     "the reference gain k_r could not be computed ((A + B K) or C (A + B K)⁻¹ B is singular)"),
    (N("RUN2", "no-steady-state"),
     "the closed loop is not asymptotically stable: no steady state, so no overshoot, rise or "
     "settling time"),
    (N("RUN2", "rise-unresolved", signal="y1", rise_time=0.0042, dt=0.01),
     "a rise within one sample interval (y1: 0.0042 s < dt = 0.01 s) is not resolved: lower "
     "run2.dt"),
    (N("RUN2", "not-settled", t_end=150.0),
     "not settled within the run (t = 150 s): lengthen run2.steps or run2.dt"),
    (N("RUN2", "specs-need-step"),
     "the specs are figures of a step response: not measured without a reference step "
     "(run2.reference, with C)"),
    (N("OBS", "estimate-from-x0"),
     "estimate settling from e(0) = RUN1's x0 (RUN2 starts at x = x̂ = 0, where the error stays "
     "0)"),
    (Stopped("ATRA", "linear-algebra", {"reason": "Singular matrix"}), "Singular matrix"),
    (Finding("COE", "closed-loop-check", Severity.FAILED,
             {"status": "failed", "max_pole_error": 0.56, "digits": 0}),
     "closed-loop eigenvalues do NOT match the desired ones (largest relative error 5.6e-01)"),
    (W("COE", "closed-loop-check", status="warning", max_pole_error=2.3e-7, digits=6),
     "closed-loop eigenvalues match the desired ones to only 6 digits (largest relative error "
     "2.3e-07 > 1e-09)"),
    (W("COE", "output-loop-not-stable", placed=2, stability="unstable",
       others=(-3 + 0j, 4 + 0j)),
     "output feedback placed the 2 poles asked, but the loop is unstable: the other "
     "eigenvalues -3, 4 are not all in the left half-plane"),
    (W("COE", "partially-controllable", poles=(-5 + 0j,), rank=2, n=3,
       uncontrollable=(-1 + 0j,)),
     "-5 cannot be reached: (A, B) is only partially controllable (2 of 3 states); give the 2 "
     "poles of the controllable part, or the uncontrollable eigenvalues -1 among the 3"),
    (W("COE", "pole-error", error=3.2e-5, limit=1e-9, digits=4, residual=1.5e-14,
       exact=1.1e-6, rounding=3.2e-5, output=False, fragile=True,
       better=(('method = "robust"', 9.0e-12),), tried=(('method = "robust"', 9.0e-12),)),
     "largest relative pole error 3.2e-05 > 1e-09 (4 correct digits; largest residual "
     "1.5e-14): the exact closed loop of the stored A, B and K misses by 1.1e-06, "
     "rounding-level changes of them move its eigenvalues by 3.2e-05; the gain is "
     "numerically fragile (rounding decides its poles); method = \"robust\" places them to "
     "9.0e-12 here"),
    (W("COE", "pole-error", error=2e-8, limit=1e-9, digits=7, residual=None, exact=2e-8,
       rounding=1e-9, output=True, fragile=False, better=(),
       tried=(('desired_form = "blocks"', 3e-8),)),
     "largest relative pole error 2.0e-08 > 1e-09 (7 correct digits): the exact closed loop of "
     "the stored A, B, K₀ and C misses by 2.0e-08, rounding-level changes of them move its "
     "eigenvalues by 1.0e-09; no alternative tried does better here (desired_form = "
     "\"blocks\": 3.0e-08)"),
    (W("COE", "pole-error", error=2e-8, limit=1e-9, digits=7, residual=None, exact=2e-8,
       rounding=1e-9, output=False, fragile=False, better=(), tried=()),
     "largest relative pole error 2.0e-08 > 1e-09 (7 correct digits): the exact closed loop of "
     "the stored A, B and K misses by 2.0e-08, rounding-level changes of them move its "
     "eigenvalues by 1.0e-09; no alternative applies here"),
    (N("GAIN", "lqr-chose-poles", poles=(-1.5 + 0.5j, -1.5 - 0.5j, -3 + 0j)),
     "LQR chose the poles -1.5+0.5j, -1.5-0.5j, -3 (not requested)"),
    (N("GAIN", "placed-on-controllable-part", rank=3, n=5, uncontrollable=(-1.3 + 0j, -0.7 + 0j)),
     "partially controllable (3 of 5 states): placed on the controllable part; the "
     "uncontrollable eigenvalues -1.3, -0.7 stay"),
    (N("GAIN", "unreachable-by-feedback", poles=(-4 + 0j,)),
     "cannot be reached by any feedback: -4"),
    (N("GAIN", "output-places-p", p=2, n=4, others=(-0.5 + 0j, 3 + 0j)),
     "output feedback places p = 2 of the 4 poles (eq. 2.7); the other 2 landed at -0.5, 3"),
    (N("GAIN", "q-given", q=(0.0, 1.0)), "q = (0, 1) given"),
    (N("GAIN", "q-chosen", q=(0.6, 0.8), objective="norm", value=14.44321, m=2,
       default_value=15.35, gain=1.0628),
     "q = (0.6, 0.8) chosen to minimise ‖K‖: 14.4432, 1.063× smaller than with "
     "q = (1, …, 1)/√2 (15.35)"),
    (N("GAIN", "q-chosen", q=(0.6, 0.8), objective="condition", value=3.5, m=2,
       default_value=math.inf, gain=math.inf),
     "q = (0.6, 0.8) chosen to minimise κ(V): 3.5, q = (1, …, 1)/√2 loses controllability"),
    (N("GAIN", "modal-realified"),
     "the desired poles are not in the same form as the open-loop eigenvalues (complex pairs "
     "for complex pairs): K is the real part of eq. 2.31"),
    (N("GAIN", "modal-approximate", misses=((-1 + 2j, -0.5 + 1.25j, 0.15), (-4 + 0j, -2 + 0j, 0.5))),
     "approximate (B_n is not invertible, m < n): -1+2j lands at -0.5+1.25j (error 0.15); -4 "
     "lands at -2 (error 0.5)"),
    (N("GAIN", "modal-places-every-pole"),
     "places every pole (B_n (Λ' − Λ) lies in the range of B_n)"),
    (N("GAIN", "robust-iterations-capped", method="YT", count=5, maxiter=30, work=8640, n=12),
     "YT given 5 of 30 iterations (the budget ⌊8,640 / n³⌋ at n = 12); det V (eigenvector "
     "conditioning) is less optimised"),
    (N("GAIN", "scipy-warning", message="Convergence was not reached after maxiter iterations."),
     "scipy: Convergence was not reached after maxiter iterations."),
    (N("GAIN", "robust-converged", method="YT", iterations=3), "YT converged after 3 iteration(s)"),
    (N("GAIN", "robust-converged", method="YT", iterations=None),
     "YT: B has full rank, so K is solved directly (no iteration)"),
    (Stopped("GAIN", "placement-failed", {"reason": "robust: a pole repeated more times"}),
     "robust: a pole repeated more times"),
    (Stopped("GAIN", "placement-poles", {"method": "direct", "split": "pole-count", "n_bar": 2,
                                         "n": 3, "given": 4}),
     "direct: expected 2 poles (the controllable part: 2 of 3 states) or 3, got 4"),
    (Stopped("GAIN", "riccati-no-solution", {"reason": "failed to find a finite solution"}),
     "lqr: the Riccati equation has no stabilising solution: failed to find a finite solution"),
    (Stopped("GAIN", "ackermann-singular-Q"),
     "ackermann: Q = (b, A b, …) is singular: (A, b) is not controllable"),
    (Stopped("GAIN", "modal-not-diagonalizable", {"cond": 9.98e291, "limit": 1e7}),
     "modal: A is not diagonalizable (its modal matrix M has condition number 9.98e+291 > "
     "1e+07); eq. 2.24 needs n independent eigenvectors"),
    (Stopped("GAIN", "direct-not-controllable"),
     "direct: (A, B q) is not controllable: the coefficient matrix of eq. 2.34 is singular"),
    (Stopped("GAIN", "direct-no-q"),
     "direct: no q on the unit sphere keeps (A, B q) controllable (the system is not cyclic); "
     "K = q p cannot place these poles"),
    (Stopped("GAIN", "robust-scipy-failed", {"reason": "maxiter must be at least equal to 1"}),
     "robust: scipy.signal.place_poles: maxiter must be at least equal to 1"),
    (Stopped("GAIN", "output-full-rank", {"pole": -2 + 0j}),
     "output: [A − λI, B] has full rank at λ = -2+0j: (A, B) cannot take that pole"),
    (Stopped("GAIN", "output-CV-singular", {"cond": 3.2e15}),
     "output: C V is singular (cond 3.2e+15) for every choice of eigenvectors: these poles "
     "cannot be placed by u = K₀ y"),
    (Stopped("FREQ", "not-in-double-precision", {"error": "OverflowError",
                                                 "reason": "math range error"}),
     "the frequency response cannot be computed in double precision (OverflowError: math "
     "range error)"),
    (Stopped("FREQ", "not-finite"), "A or A + B K is not finite: no frequency response"),
    (N("OBS", "met-by-unobservable", poles=(-3 + 0j,)),
     "met by the unobservable eigenvalues: -3"),
    (W("OBS", "partially-observable", poles=(-5 + 0j,), rank=2, n=3, unobservable=(-3 + 0j,)),
     "-5 cannot be reached: (A, C) is only partially observable (2 of 3 states); give the "
     "unobservable eigenvalues -3 among the observer's 3 poles"),
    (W("OBS", "observer-poles-unstable", poles=(0.5 + 0j,)),
     "observer pole(s) 0.5 not in the left half-plane: the estimation error does not decay"),
    (W("OBS", "observer-pole-error", error=4.2e-7, limit=1e-9, digits=6, exact=4.2e-7,
       rounding=3e-8, fragile=False),
     "largest relative observer pole error 4.2e-07 > 1e-09 (6 correct digits): the exact "
     "A − L C of the stored A, L and C misses by 4.2e-07, rounding-level changes of them move "
     "its eigenvalues by 3.0e-08"),
    (W("OBS", "observer-pole-error", error=4.2e-7, limit=1e-9, digits=6, exact=3e-8,
       rounding=4.2e-7, fragile=True),
     "largest relative observer pole error 4.2e-07 > 1e-09 (6 correct digits): the exact "
     "A − L C of the stored A, L and C misses by 3.0e-08, rounding-level changes of them move "
     "its eigenvalues by 4.2e-07; the observer gain is numerically fragile (rounding decides "
     "its poles)"),
    (W("OBS", "combined-pole-error", error=2.5e-8),
     "the 2n eigenvalues of the loop with the observer miss those of A + B K and A − L C by up "
     "to 2.5e-08 (relative)"),
    (W("OBS", "combined-ill-conditioned", direct=1.3e-6, residual=2.2e-17, digits=10),
     "the eigenvalues of the loop in (x, x̂) are ill-conditioned: computed from that matrix "
     "they agree with those of A + B K and A − L C to only 1.3e-06 (relative) — a "
     "rounding-level change of its entries moves them that far; in (x, e) the matrix is block "
     "triangular (zero block 2.2e-17 ‖M‖) and they keep 10 digits"),
    (W("OBS", "observer-ill-conditioned-T", cond=3e9, digits=9),
     "cond(T) = 3.0e+09 on (A', C'): the companion form may lose up to 9 digits"),
    (N("OBS", "observer-slower", observer=-1.5, controller=-2.25),
     "the observer's slowest pole (Re -1.5) is slower than the controller's (Re -2.25): the "
     "estimate lags the response (§2.1: the estimator should converge fast compared with the "
     "system)"),
    (Stopped("OBS", "observer-needs-C"),
     "an observer needs an output matrix C (it estimates x from y = C x)"),
    (Stopped("OBS", "observer-poles", {"split": "pole-count", "n_bar": 2, "n": 3, "given": 4}),
     "observer poles: expected 2 poles (the controllable part: 2 of 3 states) or 3, got 4"),
    (Stopped("OBS", "singular-C-rows"),
     "the rows k_i of the transformed C' are singular: cannot solve eq. 2.74 for the observer"),
    (Stopped("OBS", "observer-design", {"reason": "selection must be 'rows' or 'columns'"}),
     "observer: selection must be 'rows' or 'columns'"),
    (Finding("OBS", "unmovable-unstable", Severity.FAILED,
             {"kind": "unobservable", "eigenvalues": (0.5 + 0j, 1 + 0j)}),
     "not detectable: the unobservable eigenvalues 0.5, 1 (Re ≥ 0) cannot be moved by any L: "
     "the estimation error does not decay"),
    (Finding("COE", "unmovable-unstable", Severity.FAILED,
             {"kind": "uncontrollable", "eigenvalues": (1 + 0j,)}),
     "not stabilisable: the uncontrollable eigenvalue 1 (Re ≥ 0) cannot be moved by any "
     "feedback"),
]

#: The codes whose words are asserted in their own stage's tests (MARGINS:
#: tests/stages/test_margins.py; FREQ: tests/present/test_freq_present.py).
OTHERS = frozenset({
    "tiny-gain-margin", "closed-loop-unstable", "lqr-guarantee-missed",
    "ill-conditioned", "polynomial-error", "grid-misses-peak", "grid-without-zero-modes",
    "coefficients-at-rounding-level", "unconfirmed-maxima", "observer-separation",
    "open-loop-not-stable", "no-open-loop-orbit", "closed-loop-not-stable",
    "unbalance-nondimensional", "cross-terms-vanish", "cross-terms-do-not-vanish"})


@pytest.mark.parametrize("finding, text", WORDS, ids=[f"{f.stage}-{f.code}" for f, _ in WORDS])
def test_the_words_of_each_code(finding, text):
    assert finding_text(finding) == text
    assert finding_text(finding, with_stage=True) == f"{finding.stage}: {text}"


def test_every_registered_code_of_these_blocks_is_worded_above():
    assert registered_codes() - OTHERS == {f.code for f, _ in WORDS}


def _emitted_codes() -> set[str]:
    """Every code written as a literal where a Finding, a Stopped, a StageError or a
    PoleSplitError is made anywhere in thesis1 (the words are the only other place)."""
    makers = {"Finding": 1, "Stopped": 1, "StageError": 1, "PoleSplitError": 1}
    constants: dict[str, str] = {}
    out = set()
    for f in PACKAGE.rglob("*.py"):
        if f.parent.name == "present":
            continue
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                    and node.func.id in makers):
                continue
            args = node.args
            k = makers[node.func.id]
            if len(args) > k:
                a = args[k]
                if isinstance(a, ast.Constant) and isinstance(a.value, str):
                    out.add(a.value)
                elif isinstance(a, ast.Name) and a.id in constants:
                    out.add(constants[a.id])
    return out


def test_every_code_the_engine_can_emit_has_its_words():
    emitted = _emitted_codes()
    assert {"ill-conditioned-P", "overflow", "spec-missed", "pole-count", "linear-algebra",
            "no-reference-gain", "unmovable-unstable", "closed-loop-check"} <= emitted
    assert emitted - registered_codes() == set()


def test_the_emitted_codes_of_a_run_are_worded():
    """The bundled models run: each warning and note has its words, none is empty."""
    from thesis1 import load_models, run
    from thesis1.model import bundled_models_path

    for model in load_models(bundled_models_path()):
        r = run(model)
        for f in r.warnings + r.notes:
            assert finding_text(f).strip(), (model.name, f)


def test_a_code_cannot_be_worded_twice_and_an_unworded_code_is_named():
    with pytest.raises(ValueError, match="'overflow' already has its words"):
        words("overflow")(lambda f: "")
    with pytest.raises(KeyError, match="'no-such-code' \\(stage RUN1\\) has no words"):
        finding_text(Finding("RUN1", "no-such-code"))


def test_a_finding_as_json_keeps_its_figures_as_data():
    f = W("RUN2", "coarse-sampling", dt=0.1, mode=-1 + 150j, turn=15.0, nyquist=31.4159,
          samples=0.419, aliased=True, fine=0.002)
    d = finding_json(f)
    assert list(d) == ["stage", "code", "severity", "message", "values"]
    assert (d["stage"], d["code"], d["severity"]) == ("RUN2", "coarse-sampling", "warning")
    assert d["message"] == finding_text(f)
    assert d["values"]["mode"] == [-1.0, 150.0]                # complex as [re, im]
    assert d["values"]["aliased"] is True and d["values"]["dt"] == 0.1
    poles = finding_json(W("DEIG", "unreachable-poles", poles=(-3 + 0j, -1 + 2j)))["values"]
    assert poles == {"poles": [[-3.0, 0.0], [-1.0, 2.0]]}
    assert orjson.loads(orjson.dumps(d)) == d                  # plain JSON through and through
    s = Stopped("RUN2", "no-reference-gain")
    assert stopped_json(s) == {"stage": "RUN2", "code": "no-reference-gain",
                               "message": finding_text(s)}
    assert stopped_json(None) is None
    assert stopped_text(s) == f"RUN2: {finding_text(s)}"


def test_a_finding_line_is_a_notes_words_or_a_warnings_after_its_stage():
    w = W("OBS", "observer-ill-conditioned-T", cond=3e9, digits=9)
    assert finding_line(w) == ("OBS: cond(T) = 3.0e+09 on (A', C'): the companion form may lose "
                               "up to 9 digits")
    assert finding_line(N("GAIN", "unused-inputs", inputs=(2,))) == \
        "input(s) 2 not selected by the crate search: zero gain"
    # a comparison's skipped method: a Stopped (no bare string is a finding); the models
    # file's refusal in its own words (no stage ran), a stopped run after its stage
    skip = Stopped("MODEL", "model-refused", {"field": "method", "reason": "needs C"})
    assert finding_line(skip) == "needs C"
    assert finding_line(Stopped("RUN2", "no-reference-gain")) == \
        f"RUN2: {finding_text(Stopped('RUN2', 'no-reference-gain'))}"
