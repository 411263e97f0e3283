"""The comparison of the methods: every number recomputed independently.

‖K‖ from the entries, κ(V) from numpy's eigenvectors and singular values, the control effort and
the settling time from a trajectory computed here sample by sample as expm(A_cl t_k) x0 from
THESIS1's RUN2 start (x0 = (c cos φ, 0, c sin φ, 0), dt = 0.1 s, 5000 steps — Appendix III).
"""

from __future__ import annotations

import json
import math
from itertools import permutations

import numpy as np
import pytest
from scipy.linalg import expm

from tests.thesis_data import MODELS_TOML, SECOND_SET, SPRING
from thesis1.bearing import state_matrices
from thesis1.cli import main
from thesis1.placement import place
from thesis1.analysis.compare import compare
from thesis1.present.findings import finding_line, finding_text
from thesis1.step_info import state_settling_times
from thesis1.present.compare import compare_document, comparison_json, comparison_text


@pytest.fixture(scope="module")
def comparison_III(models):
    return compare(models["III"], pole_set=2)


def rotor_run2_start(model):
    c, phi = model.rotor.clearance, model.rotor.attitude_angle   # radians, as THESIS1
    return np.array([c * math.cos(phi), 0.0, c * math.sin(phi), 0.0])


def independent_response(A_closed, x0, dt=0.1, steps=5000, horizon=600):
    """x(t_k) = expm(A_cl t_k) x0 for the first ``horizon`` samples (each from t = 0, no
    stepping), and the rest by stepping from the last one (tiny by then)."""
    t = np.arange(steps + 1) * dt
    x = np.empty((steps + 1, len(x0)))
    for k in range(horizon):
        x[k] = expm(A_closed * t[k]) @ x0
    Phi = expm(A_closed * dt)
    for k in range(horizon, steps + 1):
        x[k] = Phi @ x[k - 1]
    return t, x


LABELS = ["luenberger", "luenberger (blocks)", "direct", "modal", "robust", "lqr"]


def test_one_row_per_method_that_applies(comparison_III):
    """THESIS1's method in both desired forms, then every other method that applies."""
    assert [r.label for r in comparison_III.rows] == LABELS
    assert [r.desired_form for r in comparison_III.rows][:2] == ["companion", "blocks"]
    skipped = comparison_III.skipped
    assert set(skipped) == {"ackermann", "output"}
    a, o = skipped["ackermann"], skipped["output"]     # the models file's own refusals, as data
    assert (a.stage, a.code, a["method"], a["m"]) == ("MODEL", "method-not-applicable",
                                                      "ackermann", 2)
    assert a["poles"] == comparison_III.poles
    assert (o.stage, o.code, o["field"]) == ("MODEL", "model-refused", "method")


def test_norm_and_condition_number_recomputed(comparison_III, models):
    A, B = state_matrices(models["III"].rotor)
    for row in comparison_III.rows:
        assert row.norm_K == pytest.approx(math.sqrt(sum(v * v for v in row.K.ravel())),
                                           rel=1e-12)
        _, V = np.linalg.eig(A + B @ row.K)
        V = V / np.sqrt((np.abs(V) ** 2).sum(axis=0))
        s = np.linalg.svd(V, compute_uv=False)
        assert row.kappa_V == pytest.approx(s[0] / s[-1], rel=1e-2 if row.kappa_V > 1e6
                                            else 1e-8)
        if row.method == "lqr":      # LQR chooses its poles: no pole error (the lqr tests)
            assert math.isnan(row.max_pole_error)
            continue
        # each desired pole to a distinct eigenvalue, least total distance (ties: any)
        eig = np.linalg.eigvals(A + B @ row.K)
        d = np.array(SECOND_SET, dtype=complex)
        perms = [list(p) for p in permutations(range(4))]
        total = [np.abs(eig[p] - d).sum() for p in perms]
        optimal = [p for p, tot in zip(perms, total) if tot <= min(total) * (1 + 1e-9)]
        worst = [float(np.max(np.abs(eig[p] - d) / np.abs(d))) for p in optimal]
        if min(worst) > 1e-9:        # COE judges these by A + B K's exact eigenvalues
            import mpmath
            with mpmath.workdps(60):
                M = mpmath.matrix(A.tolist()) + mpmath.matrix(B.tolist()) * \
                    mpmath.matrix(row.K.tolist())
                ex = np.array([complex(z) for z in mpmath.eig(M, left=False, right=False)])
            total = [np.abs(ex[p] - d).sum() for p in perms]
            optimal = [p for p, tot in zip(perms, total) if tot <= min(total) * (1 + 1e-9)]
            worst += [float(np.max(np.abs(ex[p] - d) / np.abs(d))) for p in optimal]
        # COE's figure is the worse of the exact miss and what a unit roundoff of A, B, K does
        # (issue 25 §1): at least the miss
        assert any(row.max_pole_error >= w * (1 - 1e-3) - 1e-12 for w in worst)


def test_effort_and_settling_recomputed_from_the_run2_start(comparison_III, models):
    model = models["III"]
    A, B = state_matrices(model.rotor)
    x0 = rotor_run2_start(model)
    for row in comparison_III.rows:
        if row.method == "direct":
            continue         # κ(V) ≈ 4e9: expm(A_cl t) itself is inaccurate; checked below
        t, x = independent_response(A + B @ row.K, x0)
        u = x @ row.K.T
        assert row.u_peak == pytest.approx(np.abs(u).max(), rel=1e-6)
        # each state against its own peak (metres and m/s never mixed), the latest wins
        per_state = [_last_exit(t, np.abs(x[:, i])) for i in range(x.shape[1])]
        assert row.settling_per_state == pytest.approx(per_state, abs=1e-9)
        assert row.settling_time == pytest.approx(max(per_state), abs=1e-9)


def test_direct_effort_is_of_the_order_its_gain_implies(comparison_III, models):
    """‖u‖ ≤ ‖K‖ ‖x‖: the rank-one K = q p pays for its size in effort."""
    row = {r.method: r for r in comparison_III.rows}
    x0 = rotor_run2_start(models["III"])
    assert row["direct"].u_peak > 100 * row["luenberger"].u_peak
    for r in row.values():                  # the peak is at least the effort at t = 0
        assert r.u_peak >= np.abs(r.K @ x0).max() * (1 - 1e-12)


def test_the_thesis_gain_cancels_the_retainer_spring(comparison_III):
    row = {r.label: r for r in comparison_III.rows}
    K = row["luenberger"].K
    assert K[0, 0] == pytest.approx(SPRING, rel=1e-12)
    assert np.allclose(K, [[500000, 5.8675, 25, 3.1297], [-3000, -3846.87, 498225, -320.513]],
                       rtol=2e-5)
    # every method that places slow poles must cancel most of k_s in both directions
    for name in ("luenberger", "robust"):
        assert row[name].K[0, 0] == pytest.approx(SPRING, rel=1e-3)
        assert row[name].K[1, 2] == pytest.approx(SPRING, rel=1e-2)
        assert row[name].norm_K == pytest.approx(math.sqrt(2) * SPRING, rel=1e-2)


def test_best_is_the_smallest_among_methods_that_place_the_poles(comparison_III):
    placing = [r for r in comparison_III.rows if r.max_pole_error <= 0.1]
    assert {r.label for r in placing} == {"luenberger", "luenberger (blocks)", "direct",
                                          "robust"}
    for col in ("norm_K", "max_pole_error", "kappa_V", "u_peak", "settling_time"):
        assert comparison_III.best[col] == min(placing, key=lambda r: getattr(r, col)).label
    row = {r.label: r for r in comparison_III.rows}
    # the block form decouples x and y: exact poles and Tits–Yang's conditioning
    # (a unit roundoff of K's 5e5 entries moves them 1.7e-12: COE's figure, issue 25 §1)
    assert row["luenberger (blocks)"].max_pole_error < 1e-11
    assert row["luenberger (blocks)"].kappa_V == pytest.approx(row["robust"].kappa_V, rel=1e-2)
    assert row["luenberger"].kappa_V > 100 * row["robust"].kappa_V


def test_text_marks_the_best_of_each_column(comparison_III):
    text = comparison_text(comparison_III)
    lines = text.splitlines()
    assert lines[0] == "Model III, pole set 2: desired poles -2, -3, -4, -5"
    header = lines[1].split()
    assert header[0] == "method" and "‖K‖" in lines[1] and "κ(V)" in lines[1]
    rows = {label: next(ln for ln in lines[3:9] if ln.startswith("  " + label + "  "))
            for label in LABELS}
    marks = {m: ln.count("*") for m, ln in rows.items()}
    best = comparison_III.best
    by_label = {r.label: r for r in comparison_III.rows}
    for method in rows:
        # a row that ties the best of a column (to 1e-9) is marked too
        assert marks[method] == sum(comparison_III.is_best(by_label[method], col)
                                    for col in best)
        assert marks[method] >= sum(1 for v in best.values() if v == method)
    assert "modal" not in best.values()            # misses by 97 %: never best
    assert "ackermann: single input only (B has m = 2 columns); use method 'direct'" in text


def test_json_is_plain_data(comparison_III):
    doc = json.loads(json.dumps(comparison_json(comparison_III)))
    assert doc["model"] == "III" and doc["pole_set"] == 2
    assert doc["poles"] == [[-2, 0], [-3, 0], [-4, 0], [-5, 0]]
    assert [r["method"] for r in doc["rows"]] == ["luenberger", "luenberger", "direct", "modal",
                                                  "robust", "lqr"]
    assert [r["desired_form"] for r in doc["rows"]][:2] == ["companion", "blocks"]
    for r, row in zip(doc["rows"], comparison_III.rows):
        assert r["K"] == row.K.tolist() and r["norm_K"] == row.norm_K
        assert r["max_pole_error"] == (None if row.method == "lqr" else row.max_pole_error)
        assert r["kappa_V"] == row.kappa_V
    assert doc["rows"][0]["K"][0][0] == pytest.approx(500000.0)
    assert doc["best"] == comparison_III.best
    assert doc["skipped"] == {k: {"stage": v.stage, "code": v.code, "message": finding_text(v)}
                              for k, v in comparison_III.skipped.items()}


def test_json_writes_non_finite_numbers_as_null(comparison_III):
    import dataclasses

    row = dataclasses.replace(comparison_III.rows[0], u_peak=math.inf,
                              settling_time=math.nan)
    c = dataclasses.replace(comparison_III, rows=(row,))
    doc = comparison_json(c)
    assert doc["rows"][0]["u_peak"] is None and doc["rows"][0]["settling_time"] is None
    lines = comparison_text(c).splitlines()
    cells = lines[3].split()
    assert cells[0] == "luenberger" and "inf" in cells and "-" in cells
    full = compare_document([c], "f.toml")
    assert full["source"] == "f.toml" and set(full["methods"]) >= {"luenberger", "robust"}


def test_single_input_rows_agree(models):
    c = compare(models["double-integrator"])
    rows = {r.method: r for r in c.rows}
    assert set(rows) == {"luenberger", "ackermann", "direct", "robust", "output", "lqr"}
    rows.pop("lqr")                       # its poles are its own (tests/placement/test_lqr.py)
    # output feedback with y = z places p = 1 pole, the slower one (−1): u = k₀ z, so
    # z'' = k₀ z has eigenvalues ±√k₀; −1 among them means k₀ = 1 and the other is +1
    out = rows.pop("output")
    assert out.placed_poles == (-1,)
    assert out.K == pytest.approx(np.array([[1.0, 0.0]]), abs=1e-12)
    assert not out.stable and not out.competes
    for r in rows.values():                       # the lecture: K = [2, 3] in u = −K z
        assert np.allclose(r.K, [[-2, -3]], atol=1e-12)
    assert c.skipped["modal"].stage == "GAIN"             # the run stopped in GAIN
    assert finding_line(c.skipped["modal"]).startswith("GAIN: modal: A is not diagonalizable")
    # reference step y_r = 1: x∞ = (1, 0); settling of ‖x − x∞‖, recomputed
    A = np.array([[0.0, 1.0], [-2.0, -3.0]])
    t = np.arange(141) * 0.05
    x_inf = np.array([1.0, 0.0])
    x = np.array([x_inf - expm(A * tk) @ x_inf for tk in t])   # x(0) = 0
    settle = [_last_exit(t, np.abs(x[:, i] - x_inf[i])) for i in range(2)]
    assert rows["luenberger"].settling_time == pytest.approx(max(settle))
    assert rows["luenberger"].u_peak == pytest.approx(2.0)       # u(0) = k_r r = 2


def _last_exit(t, a, band=0.02):
    """When a ≥ 0 leaves band × its peak for the last time, by hand: the last sample k outside,
    then the straight line from (t_k, a_k) to (t_k+1, a_k+1) meets the band."""
    level = band * a.max()
    k = max(j for j in range(len(t)) if a[j] > level)
    return t[k] + (a[k] - level) / (a[k] - a[k + 1]) * (t[k + 1] - t[k])


def test_settling_time_definition():
    """The comparison's settling is step_info's: the last exit from 2 % of the peak,
    interpolated between samples (RUN2's), per state."""
    t = np.arange(6.0)
    x = np.array([[1.0], [0.5], [0.03], [0.01], [0.019], [0.0]])
    # last outside 2 % (0.02): t = 2 at 0.03, then 0.01 at t = 3: 2 + 0.01/0.02 = 2.5
    assert state_settling_times(t, x)[0] == pytest.approx(2.5, abs=1e-15)
    assert state_settling_times(t, np.array([[1.0], [0.5], [0.3], [0.2], [0.1], [0.05]])
                                )[0] == math.inf
    assert state_settling_times(t, np.zeros((6, 1)))[0] == 0.0


def test_the_comparison_and_run2_agree_on_when_a_state_settles(models):
    """One definition: the comparison's settling of each state is RUN2's decay "settled 2%"
    of that state, to the last bit (Model III, from x0, no reference step)."""
    from thesis1 import run

    row = {r.method: r for r in compare(models["III"], methods=("luenberger",),
                                        desired_forms=("companion",)).rows}["luenberger"]
    measures = run(models["III"])["RUN2"].measures
    assert measures.from_x0
    assert list(row.settling_per_state) == [s.decay.settling_time for s in measures.signals]


def test_direct_row_uses_the_models_q(models):
    m = models["III"].with_values(direct={"q": [1.0, 0.0]})
    row = {r.method: r for r in compare(m, 2).rows}["direct"]
    A, B = state_matrices(m.rotor)
    assert np.allclose(row.K[1], 0) and np.allclose(row.K, place("direct", A, B, SECOND_SET,
                                                                 q=[1, 0]).K)


def test_compare_command_text_and_json(capsys):
    assert main(["compare", str(MODELS_TOML), "--model", "III", "--pole-set", "2"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("Model III, pole set 2: desired poles -2, -3, -4, -5\n")
    assert main(["compare", str(MODELS_TOML), "--model", "IV", "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [c["model"] for c in doc["comparisons"]] == ["IV"]


@pytest.mark.parametrize("argv, message", [
    (["--model", "two-disk", "--pole-set", "2"],
     "thesis1: {f}: model 'two-disk': --pole-set: expected 1 to 1, got 2\n"),
    (["--model", "III", "--pole-set", "0"],
     "thesis1: {f}: model 'III': --pole-set: expected 1 to 2, got 0\n"),
    (["--model", "V"],
     "thesis1: {f}: --model: no model named 'V' (models: {names}) (did you mean 'IV'?)\n"),
])
def test_compare_command_bad_input(capsys, models, argv, message):
    assert main(["compare", str(MODELS_TOML)] + argv) == 2
    captured = capsys.readouterr()
    names = ", ".join(models)                   # every model of the bundled file, in its order
    assert captured.err == message.format(f=MODELS_TOML, names=names) and captured.out == ""
