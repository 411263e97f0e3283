"""Output feedback u = K₀ y (§2.2, eq. 2.6–2.7; issue 19, item 4): p = rank C poles placed,
checked on eig(A + B K₀ C) formed here from the model's own A, B, C."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from thesis1.present.results import to_json
from thesis1.model import ModelError, parse_models
from thesis1.placement import PlacementError, place
from thesis1.stages import run
from thesis1.present.stage_sections import coe_verdict
from tests.thesis_data import MODEL_III_ROTOR_TOML

SENSORS = 'C = [[1, 0, 0, 0], [0, 0, 1, 0]]\n'


def sensors_model(poles='["-30+20j", "-30-20j"]', extra=""):
    return parse_models(f'[[model]]\nname = "III-sensors"\n{MODEL_III_ROTOR_TOML}{SENSORS}'
                        f'method = "output"\npoles = {poles}\n{extra}')[0]


def misses(eigenvalues, poles):
    """Each pole's relative miss, paired by scipy's assignment (independent of match_poles)."""
    e, p = np.asarray(eigenvalues, complex), np.asarray(poles, complex)
    cost = np.abs(e[None, :] - p[:, None]) / np.abs(p[:, None])
    r, c = linear_sum_assignment(cost)
    return cost[r, c], np.delete(e, c)


def test_iii_sensors_places_both_poles():
    m = sensors_model()
    r = run(m)
    assert r.error is None
    g = r["GAIN"]
    K0 = g.K0
    assert K0.shape == (2, 2) and np.isrealobj(K0)
    A, B, C = m.system.A, m.system.B, m.system.C
    err, others = misses(np.linalg.eigvals(A + B @ K0 @ C), [-30 + 20j, -30 - 20j])
    assert err.max() < 1e-9
    np.testing.assert_allclose(g.K, K0 @ C, rtol=0, atol=0)
    # the other two: with displacement sensors K₀ C has no velocity columns, so
    # trace(A + B K₀ C) = trace(A): they must sum to trace(A) + 60 — in the right half-plane
    assert others.sum().real == pytest.approx(np.trace(A) + 60.0, rel=1e-9)
    coe = r["COE"]
    assert coe.status == "ok" and len(coe.other_eigenvalues) == 2
    assert "the loop is unstable" in coe_verdict(coe)
    (w,) = [w for w in coe.warnings if w.code == "output-loop-not-stable"]
    assert w["placed"] == 2 and w["stability"] == "unstable"
    np.testing.assert_allclose(sorted(w["others"], key=lambda z: z.imag),
                               sorted(coe.other_eigenvalues, key=lambda z: z.imag))
    d = to_json(g)
    assert np.array(d["K0"]).shape == (2, 2)
    assert len(to_json(coe)["other_eigenvalues"]) == 2


def test_compare_lists_output_beside_state_feedback_with_an_observer(models):
    from thesis1.analysis.compare import compare

    c = compare(models["III-sensors"])
    rows = {r.label: r for r in c.rows}
    assert "luenberger" in rows and "output" in rows
    out = rows["output"]
    # the two slowest of the set: −1 ± 0.5j, checked on A + B K (K = K₀ C)
    assert sorted(out.placed_poles, key=lambda z: z.imag) == [-1 - 0.5j, -1 + 0.5j]
    s = models["III-sensors"].system
    err, _ = misses(np.linalg.eigvals(s.A + s.B @ out.K), [-1 + 0.5j, -1 - 0.5j])
    assert err.max() < 1e-9
    assert np.allclose(out.K[:, [1, 3]], 0)             # only the measured displacements


def test_full_state_output_places_all_n():
    # C = I: p = n, output feedback is state feedback (K₀ = K)
    A = np.array([[0, 1.0, 0], [0, 0, 1.0], [-1.0, -2.0, -3.0]])
    B = np.array([[0.0, 0], [1.0, 0], [0, 1.0]])
    pl = place("output", A, B, [-1, -2 + 1j, -2 - 1j], C=np.eye(3))
    err, _ = misses(np.linalg.eigvals(A + B @ pl.K), [-1, -2 + 1j, -2 - 1j])
    assert err.max() < 1e-9


def test_bad_input():
    with pytest.raises(ModelError, match=r"poles: output: expected p = rank C = 2 poles"):
        sensors_model(poles="[-1, -2, -3, -4]")
    with pytest.raises(ModelError, match=r"method: output: needs the output matrix C"):
        parse_models(f'[[model]]\nname = "R"\n{MODEL_III_ROTOR_TOML}method = "output"\n'
                     f'poles = [-1, -2]\n')
    with pytest.raises(ModelError, match=r"observer_poles: output feedback \(u = K₀ y\) uses no "
                                         r"estimator"):
        sensors_model(extra='observer_poles = [-20, -21, -22, -23]\n')
    with pytest.raises(PlacementError, match="needs the output matrix C"):
        place("output", np.eye(2), np.ones((2, 1)), [-1])
