"""MARGINS: every figure against python-control's ``stability_margins`` on the same loops, the
closed loop's eigenvalues at the gain margins (just inside: stable; just outside: not), and a
dense grid of its own (disk margins, ‖S‖∞) — for Model III (both pole sets), the estimator loop
of III-sensors and three general systems."""

from __future__ import annotations

import math

import numpy as np
import pytest

control = pytest.importorskip("control")

from thesis1.stages import run
from thesis1.stages.margins import (iso14839_zone, loop_set, observer_loop,
                                    state_feedback_loop)
from tests.thesis_data import system_model

CASES = [("III", 1), ("III", 2), ("double-integrator", 1), ("two-disk", 1)]


def _general():
    """A third general system: 4 states, 2 inputs, open-loop unstable, placed by robust."""
    rng = np.random.default_rng(7)
    A = rng.standard_normal((4, 4))
    B = rng.standard_normal((4, 2))
    return system_model(A, B, [-1.0, -2.0, "-1.5+2j", "-1.5-2j"], name="general",
                        method="robust")


@pytest.fixture(scope="module")
def runs(models):
    out = {(name, ps): run(models[name], ps) for name, ps in CASES}
    out[("general", 1)] = run(_general())
    return out


def _siso(AL, BL, CL, i):
    """The loop of input i with the others closed, as python-control sees it."""
    m = BL.shape[1]
    others = [j for j in range(m) if j != i]
    Ai = AL - BL[:, others] @ CL[others] if others else AL
    return Ai, BL[:, [i]], CL[[i]]


def _loops(r, observer=False):
    s = r.system
    if observer:
        return observer_loop(s.A, s.B, s.C, r["GAIN"].K, r["OBS"].L)
    return state_feedback_loop(s.A, s.B, r["GAIN"].K)


def _check_against_control(realization, result):
    AL, BL, CL = realization
    for i, lm in enumerate(result.loop_at_a_time):
        Ai, b, c = _siso(AL, BL, CL, i)
        sys_i = control.ss(Ai, b, c, 0)
        GM, PM, _, W180, WC, _ = control.stability_margins(sys_i, returnall=True)
        GM, W180 = np.asarray(GM, float), np.asarray(W180, float)
        up, low = GM[GM > 1], GM[(GM < 1) & (GM >= 0)]
        if len(up):
            assert lm.gain_margin is not None
            assert lm.gain_margin - 1 == pytest.approx(up.min() - 1, rel=1e-6)
        else:
            assert lm.gain_margin is None
        if len(low):
            assert lm.gain_margin_low == pytest.approx(low.max(), rel=1e-6)
        else:
            assert lm.gain_margin_low is None
        PM, WC = np.asarray(PM, float), np.asarray(WC, float)
        if len(PM):
            j = int(np.argmin(np.abs(PM)))
            assert lm.phase_margin == pytest.approx(PM[j], rel=1e-6, abs=1e-9)
            assert lm.crossover == pytest.approx(WC[j], rel=1e-6)
            # the smallest delay: a delay lags, the phase has to turn mod(PM, 360°)
            assert lm.delay_margin == pytest.approx(
                float(np.min(np.radians(np.remainder(PM, 360.0)) / WC)), rel=1e-6)
        else:
            assert lm.phase_margin is None and lm.crossover is None
        # the gain margins are exact: just inside stable, just outside not
        for k in (lm.gain_margin, lm.gain_margin_low):
            if k is None:
                continue
            d = abs(k - 1) * 1e-4
            inside = k - d if k > 1 else k + d
            outside = k + d if k > 1 else k - d
            assert np.linalg.eigvals(Ai - inside * b @ c).real.max() < 0
            assert np.linalg.eigvals(Ai - outside * b @ c).real.max() > 0


def _response(A, B, C, w):
    """C (jωI − A)⁻¹ B, (N, p, m), numpy's solve on the stack (nan where singular)."""
    n = A.shape[0]
    M = 1j * w[:, None, None] * np.eye(n) - A
    ok = np.abs(np.linalg.det(M)) > 0
    X = np.full((len(w), n, B.shape[1]), np.nan + 0j)
    X[ok] = np.linalg.solve(M[ok], np.broadcast_to(B + 0j, (ok.sum(),) + B.shape))
    return C @ X


def _dense(realization, lo=1e-4, hi=1e5, points=100_001):
    """σ̄(S), σ̄(S − T) and each loop's |S_i − T_i| on a dense grid of its own (ω = 0 too),
    the closed loop's resonances packed (±5 damping widths around each, 2001 points)."""
    AL, BL, CL = realization
    m = BL.shape[1]
    extra = [abs(z.imag) + abs(z.real) * np.linspace(-5, 5, 2001)
             for z in np.linalg.eigvals(AL - BL @ CL) if z.imag > 0]
    w = np.unique(np.concatenate([[0.0], np.geomspace(lo, hi, points), *extra]))
    w = w[w >= 0]
    with np.errstate(all="ignore"):
        S = np.linalg.inv(np.eye(m) + _response(AL, BL, CL, w))
        good = np.all(np.isfinite(S), axis=(1, 2))
        sS = np.linalg.svd(S[good], compute_uv=False)[:, 0]
        sST = np.linalg.svd(2 * S[good] - np.eye(m), compute_uv=False)[:, 0]
        disks = []
        for i in range(m):
            Ai, b, c = _siso(AL, BL, CL, i)
            Li = _response(Ai, b, c, w)[:, 0, 0]
            disks.append(np.nanmax(np.abs((1 - Li) / (1 + Li))))
    return sS.max(), sST.max(), disks


def _check_dense(realization, result):
    sS, sST, disks = _dense(realization)
    sS, sST, disks = max(sS, 1.0), max(sST, 1.0), [max(d, 1.0) for d in disks]   # ω = ∞
    # a refined maximum is at least the dense grid's, and close to it — "at least" within the
    # two evaluations' rounding (an LU solve here, a Schur reduction there), which III's
    # loops amplify: |1 + L(0)| ≈ 1e-5 with κ(A) ≈ 2e4 leaves each ~1e-11 of the exact value
    # (50-digit arithmetic: 1.5e-11 for the LU solve, 2e-12 for the reduction, on III-1)
    rounding = 1e-9
    assert 20 * math.log10(sS) <= result.sensitivity_peak_db + 1e-9
    assert result.sensitivity_peak_db == pytest.approx(20 * math.log10(sS), abs=1e-3)
    assert 2 / sST >= result.multiloop_disk_margin * (1 - rounding)
    assert result.multiloop_disk_margin == pytest.approx(2 / sST, rel=1e-4)
    for lm, d in zip(result.loop_at_a_time, disks):
        assert 2 / d >= lm.disk_margin * (1 - rounding)
        assert lm.disk_margin == pytest.approx(2 / d, rel=1e-4)


@pytest.mark.parametrize("case", CASES + [("general", 1)])
def test_margins_against_python_control(runs, case):
    r = runs[case]
    res = r["MARGINS"]
    assert res.state_feedback.stable
    _check_against_control(_loops(r), res.state_feedback)


@pytest.mark.parametrize("case", CASES + [("general", 1)])
def test_disk_margins_and_sensitivity_on_a_dense_grid(runs, case):
    r = runs[case]
    _check_dense(_loops(r), r["MARGINS"].state_feedback)


def test_the_estimator_loop_against_python_control_and_a_dense_grid(models):
    r = run(models["III-sensors"])
    res = r["MARGINS"].observer
    assert res is not None and res.stable
    # closing the loop with the estimator is OBS's 2n loop
    AL, BL, CL = _loops(r, observer=True)
    np.testing.assert_allclose(AL - BL @ CL, r["OBS"].combined, rtol=0, atol=1e-9 * np.abs(
        r["OBS"].combined).max())
    _check_against_control((AL, BL, CL), res)
    _check_dense((AL, BL, CL), res)


def test_model_iii_set_1_the_issue_s_figures(runs):
    """Issue 26: input 1 gain margin 1.000014, disk margin 1.4e-5; input 2 1.0003; 97.7 dB."""
    res = runs[("III", 1)]["MARGINS"]
    sf = res.state_feedback
    one, two = sf.loop_at_a_time
    assert round(one.gain_margin, 6) == 1.000014
    assert f"{one.disk_margin:.1e}" == "1.4e-05"
    assert round(two.gain_margin, 4) == 1.0003
    assert round(sf.sensitivity_peak_db, 1) == 97.7
    assert sf.iso14839_zone == "D"
    tiny = [f for f in res.warnings if f.code == "tiny-gain-margin"]
    assert [f["input"] for f in tiny] == [1, 2] and res.notes == ()
    # they reach the run's warnings like every stage's (the listing's and the app's banner)
    assert [f for f in runs[("III", 1)].warnings if f.stage == "MARGINS"] == tiny
    assert f"{tiny[0]['change_percent']:.2g}" == "0.0014"
    assert tiny[0]["direction"] == "up"
    # the DC gain: k = −1/L₁(0), L₁ = c (−A₁)⁻¹ b, the crossing at ω = 0
    r = runs[("III", 1)]
    Ai, b, c = _siso(*_loops(r), 0)
    assert one.gain_margin_omega == 0.0
    assert one.gain_margin == pytest.approx(-1 / (c @ np.linalg.solve(-Ai, b))[0, 0], rel=1e-10)


def test_double_integrator_by_hand(runs):
    """L(s) = (3 s + 2)/s² (u = −2 z − 3 ż): |L| = 1 at ω⁴ = 9 ω² + 4, PM = 180° + ∠L."""
    lm = runs[("double-integrator", 1)]["MARGINS"].state_feedback.loop_at_a_time[0]
    w2 = (9 + math.sqrt(81 + 16)) / 2
    w = math.sqrt(w2)
    assert lm.crossover == pytest.approx(w, rel=1e-12)
    pm = math.degrees(math.atan2(3 * w, 2))          # ∠L = ∠(2 + 3jω) − 180°
    assert lm.phase_margin == pytest.approx(pm, rel=1e-10)
    assert lm.gain_margin is None and lm.gain_margin_low is None   # root locus stays left


def test_iso_zones():
    assert [iso14839_zone(x) for x in (9.49, 9.5, 11.99, 12.0, 13.9, 14.0, 97.7)] == \
        ["A", "B", "B", "C", "C", "D", "D"]
    assert iso14839_zone(None) is None


def test_an_unstable_closed_loop_has_no_margins():
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    s = loop_set(*state_feedback_loop(A, B, np.array([[2.0, 3.0]])))   # u = +2z + 3ż
    assert not s.stable and s.loop_at_a_time == () and s.sensitivity_peak_db is None


def test_the_listing_the_summary_and_the_json(runs):
    """The presenters: the sentence of the tiny margin (worded once, here), the JSON keys."""
    from thesis1.present.json import run_to_json
    from thesis1.present.results import sections, summary

    r = runs[("III", 1)]
    res = r["MARGINS"]
    text = "\n".join(str(s.value) for s in sections(res))
    assert ("input 1 (U_x): a gain change of 0.0014 % (an increase to a factor 1.000014) "
            "makes the loop unstable; its disk margin is 1.4e-05") in text
    assert summary(res) == ("MARGINS: a gain change of 0.0014 % destabilises; disk margin "
                            "1.30e-05; ‖S‖∞ 97.7 dB (ISO 14839-3 zone D)")
    d = run_to_json(r)["stages"]["MARGINS"]
    one = d["loop_at_a_time"][0]
    assert set(one) >= {"gain_margin", "gain_margin_low", "phase_margin", "crossover",
                        "delay_margin", "disk_margin"}
    assert one["gain_margin"] == res.state_feedback.loop_at_a_time[0].gain_margin
    assert d["loop_at_a_time"][1]["gain_margin_low"] is None
    assert d["sensitivity_peak_db"] == res.state_feedback.sensitivity_peak_db
    assert d["sensitivity_peak_omega"] == res.state_feedback.sensitivity_peak_omega
    assert d["multiloop_disk_margin"] == res.state_feedback.multiloop_disk_margin
    assert d["iso14839_zone"] == "D" and d["observer"] is None
    assert [f["code"] for f in d["findings"]] == ["tiny-gain-margin"] * 2


def test_the_words_of_the_other_codes():
    from thesis1.findings import Finding
    from thesis1.present.findings import finding_text, registered_codes

    assert {"tiny-gain-margin", "closed-loop-unstable", "lqr-guarantee-missed"} <= \
        registered_codes()
    assert finding_text(Finding("MARGINS", "closed-loop-unstable", values={
        "loop": "observer"}), with_stage=True) == (
        "MARGINS: the closed loop (with the estimator) is not stable: it has no stability "
        "margins")
    assert finding_text(Finding("MARGINS", "lqr-guarantee-missed", values={
        "input": 2, "gain_margin": 3.5, "gain_margin_low": None, "phase_margin": 41.0})) == (
        "input 2: LQR's guaranteed margins (gain 1/2 to ∞, phase ≥ 60°) are not met (gain up "
        "3.5, down none, phase 41°): the gain is not the Riccati solution's")


def test_the_grid_of_wildly_scaled_eigenvalues_stays_finite():
    """Eigenvalues 1e153 and 1e-156 apart (a fuzzed model under one OpenBLAS kernel): the
    grid's decades were log10(hi / lo) = log10(inf), an OverflowError out of the run; now the
    ends are finite doubles and the grid spans them, within MAX_POINTS."""
    from thesis1.stages.margins import MAX_POINTS, _grid

    grid = _grid(np.diag([1e153, -1e-156]))
    assert np.all(np.isfinite(grid)) and np.all(np.diff(grid) > 0)
    assert grid[0] == pytest.approx(1e-159) and grid[-1] == pytest.approx(1e156)
    assert len(grid) <= MAX_POINTS


def test_the_stacked_loops_match_a_solve_per_loop_and_point():
    """Loops of one size evaluated together, each row of frequencies on its own loop's
    triangle, against numpy's solve of (jωI − A_i) x = b_i: the same to rounding."""
    from thesis1.frequency import reduce
    from thesis1.stages.margins import _stacked

    rng = np.random.default_rng(3)
    n = 5
    loops = [(rng.standard_normal((n, n)), rng.standard_normal((n, 1)),
              rng.standard_normal((1, n))) for _ in range(3)]
    L = _stacked([reduce(A, b, c) for A, b, c in loops])
    w = rng.uniform(0.1, 10.0, (7, 4))
    which = np.array([2, 0, 1, 1, 0, 2, 2])
    with np.errstate(all="ignore"):
        got = L(w, which)
        flat = L(w[:, 0], which)                      # one point a row, a 1-D call
    for r, i in enumerate(which):
        A, b, c = loops[i]
        want = [(c @ np.linalg.solve(1j * x * np.eye(n) - A, b))[0, 0] for x in w[r]]
        np.testing.assert_allclose(got[r], want, rtol=1e-12)
        assert flat[r] == pytest.approx(want[0], rel=1e-12)


def test_a_bracket_closes_on_the_root_to_the_double_s_precision():
    """Regula falsi on brackets of very different widths: every root within a few ulps of
    the exact one, in far fewer steps than bisection's 50 (the step that rounds onto an end
    closes the bracket there)."""
    from thesis1.stages.margins import _roots

    roots = np.array([math.sqrt(2.0), math.pi, 1e3 / 7.0])
    a = roots * np.array([0.9, 1 - 1e-5, 0.5])
    b = roots * np.array([1.3, 1 + 2e-5, 1.01])
    calls = []

    def f(w, k):
        calls.append(len(k))
        return np.log(w / roots[k])                    # one simple root a bracket

    got = _roots(f, a, b, f(a, np.arange(3)), f(b, np.arange(3)))
    calls = calls[2:]
    assert np.all(np.abs(got - roots) <= 4 * np.spacing(roots))
    assert len(calls) <= 15


def test_sigma_max_of_two_by_two_stacks_against_the_svd():
    """σ̄ of 2 × 2 matrices, plain and at 1e±200 (where the squares would overflow or
    underflow unscaled), NaN where an entry is not: numpy's SVD to a few ε; the adjugate
    inverse against numpy's."""
    from thesis1.stages.margins import _inverse, _sigma_max

    rng = np.random.default_rng(5)
    M = rng.standard_normal((40, 2, 2)) + 1j * rng.standard_normal((40, 2, 2))
    M[10:20] *= 1e200
    M[20:30] *= 1e-200
    want = np.linalg.svd(M, compute_uv=False)[:, 0]
    bad = M.copy()
    bad[3, 1, 0] = np.nan
    with np.errstate(all="ignore"):                     # as in the stage
        got = _sigma_max(bad)
    assert math.isnan(got[3])
    keep = np.arange(40) != 3
    np.testing.assert_allclose(got[keep], want[keep], rtol=1e-14)
    X = M[:10]
    np.testing.assert_allclose(_inverse(X), np.linalg.inv(X), rtol=1e-12, atol=0)
