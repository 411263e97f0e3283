"""LQR (method = "lqr"): K against scipy's Riccati solution and python-control's ``lqr``, the
margins it guarantees (gain 1/2 to ∞, phase ≥ 60°; ‖S‖∞ ≤ 1 by Kalman's inequality for R = I) met by
MARGINS, COE listing the chosen poles, the lqr row of ``compare``, and the bad inputs refused
in one line (exit 2)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import scipy.linalg

from thesis1.analysis.compare import compare
from thesis1.model import ModelError, parse_models
from thesis1.placement import PlacementError, place
from thesis1.placement.lqr import lqr_gain
from thesis1.stages import run
from thesis1.present.stage_sections import coe_verdict
from tests.thesis_data import MODEL_III_ROTOR_TOML, system_toml

control = pytest.importorskip("control")


def rotor_lqr(lqr: str = 'lqr = { Q = [1e10, 1e4, 1e10, 1e4], R = [1, 1] }'):
    return parse_models(f'[[model]]\nname = "III-lqr"\n{MODEL_III_ROTOR_TOML}'
                        f'poles = ["-1+0.5j", "-1-0.5j", -1.25, -1.5]\nmethod = "lqr"\n{lqr}\n',
                        "test.toml")[0]


def _random():
    rng = np.random.default_rng(11)
    A, B = rng.standard_normal((5, 5)), rng.standard_normal((5, 2))
    Q = rng.standard_normal((5, 5))
    return A, B, Q @ Q.T + np.eye(5), np.array([[2.0, 0.3], [0.3, 1.0]])


def _rel(a, b):
    return np.linalg.norm(a - b) / np.linalg.norm(b)


def test_the_gain_against_scipy_and_python_control():
    A, B, Q, R = _random()
    K = lqr_gain(A, B, Q, R)
    P = scipy.linalg.solve_continuous_are(A, B, Q, R)
    assert _rel(K, -np.linalg.solve(R, B.T @ P)) <= 1e-8
    K_ctrl, _, _ = control.lqr(A, B, Q, R)              # u = −K_ctrl x
    assert _rel(K, -np.asarray(K_ctrl)) <= 1e-8
    # the Riccati equation holds, and A + B K is stable
    res = A.T @ P + P @ A - P @ B @ np.linalg.solve(R, B.T @ P) + Q
    assert np.linalg.norm(res) <= 1e-8 * np.linalg.norm(Q)
    assert np.linalg.eigvals(A + B @ K).real.max() < 0


def test_the_rotor_through_the_stages():
    model = rotor_lqr()
    r = run(model)
    A, B = r.system.A, r.system.B
    Q, R = np.diag([1e10, 1e4, 1e10, 1e4]), np.eye(2)
    P = scipy.linalg.solve_continuous_are(A, B, Q, R)
    assert _rel(r["GAIN"].K, -B.T @ P) <= 1e-8
    c = r["COE"]
    assert c.chosen and c.status == "ok" and c.max_pole_error == 0.0
    np.testing.assert_allclose(np.sort_complex(c.eigenvalues),
                               np.sort_complex(np.linalg.eigvals(A - B @ B.T @ P)), rtol=1e-8)
    assert "LQR chose the closed-loop poles" in coe_verdict(c) and "NOT" not in coe_verdict(c)
    from thesis1.present.json import run_to_json
    coe = run_to_json(r)["stages"]["COE"]
    assert coe["chosen"] is True and coe["status"] == "ok" and coe["max_pole_error"] == 0.0


@pytest.mark.parametrize("which", ["rotor", "double-integrator", "random"])
def test_lqr_margins_meet_the_guarantee(models, which):
    if which == "rotor":
        model = rotor_lqr()
    elif which == "double-integrator":
        model = models["double-integrator"].with_values(method="lqr")
    else:
        A, B, Q, _ = _random()
        model = parse_models(system_toml(A, B, [-1, -2, -3, -4, -5], method="lqr")
                             + f"lqr = {{ Q = {Q.tolist()}, R = [2.0, 1.0] }}\n", "t.toml")[0]
    res = run(model)["MARGINS"]
    assert res.lqr_guarantee and not [f for f in res.findings
                                      if f.code == "lqr-guarantee-missed"]
    s = res.state_feedback
    assert s.stable
    for lm in s.loop_at_a_time:
        assert lm.gain_margin is None                       # up to ∞
        assert lm.gain_margin_low is None or lm.gain_margin_low <= 0.5
        assert lm.phase_margin is None or abs(lm.phase_margin) >= 60.0
    if which != "random":                                    # R = I: Kalman's inequality
        assert s.sensitivity_peak_db <= 1e-9                 # σ̄(I + L) ≥ 1: σ̄(S) ≤ 1


def test_compare_has_the_lqr_row(models):
    c = compare(models["III"], methods=("luenberger", "lqr"), desired_forms=("companion",))
    rows = {r.label: r for r in c.rows}
    lqr, placed = rows["lqr"], rows["luenberger"]
    assert np.isnan(lqr.max_pole_error)                  # chosen, not placed: no pole error
    assert lqr.gain_change == float("inf") and lqr.disk_margin >= 1.0
    assert placed.gain_change == pytest.approx(100 * (1.0000135871411298 - 1), rel=1e-6)
    assert c.best["disk_margin"] == "lqr" and c.best["gain_change"] == "lqr"


def test_place_refuses_weights_for_another_method():
    with pytest.raises(PlacementError, match="Q and R are for method 'lqr', not 'robust'"):
        place("robust", [[0, 1], [0, 0]], [[0], [1]], [-1, -2], Q=np.eye(2))


DI = 'A = [[0, 1], [0, 0]]\nB = [[0], [1]]\npoles = [-1, -2]\nmethod = "lqr"\n'


@pytest.mark.parametrize("body, message", [
    (DI + "lqr = { Q = [[1, 2], [0, 1]] }", "lqr.Q: must be symmetric"),
    (DI + "lqr = { Q = [1, -1] }",
     "lqr.Q: must be positive semi-definite (smallest eigenvalue -1)"),
    (DI + "lqr = { R = [0] }", "lqr.R: must be positive definite (smallest eigenvalue 0)"),
    (DI + "lqr = { Q = [0, 1] }",
     "lqr.Q: (Q, A) is not detectable: Q does not see the eigenvalue(s) 0 (Re ≥ 0)"),
    ('A = [[1, 0], [0, -1]]\nB = [[0], [1]]\npoles = [-1, -2]\nmethod = "lqr"\n',
     "method: lqr: (A, B) is not stabilisable: the eigenvalue(s) 1 (Re ≥ 0) cannot be "
     "moved"),
    (DI + "lqr = { Q = [1, 2, 3] }", "lqr.Q: expected 2 numbers, got 3"),
])
def test_bad_weights_one_line(body, message):
    with pytest.raises(ModelError) as e:
        parse_models(f'[[model]]\nname = "m"\n{body}\n', "t.toml")
    assert str(e.value) == f"t.toml: model 'm': {message}"


def test_bad_weights_exit_2_nothing_run(tmp_path):
    f = tmp_path / "m.toml"
    f.write_text(f'[[model]]\nname = "m"\n{DI}lqr = {{ R = [-1] }}\n')
    p = subprocess.run([sys.executable, "-m", "thesis1.cli", "run", str(f)], capture_output=True,
                       text=True)
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr.strip() == (f"thesis1: {f}: model 'm': lqr.R: must be positive definite "
                                f"(smallest eigenvalue -1)")
