"""``thesis1 sweep … --closed-loop`` (issue 19, item 3): the K designed at the model's own
values held while a parameter drifts; checked against eig(A(p) + B K) built independently
through Model.with_values, and the bisected stability boundary checked on both sides."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from thesis1.analysis.sweep import closed_loop_sweep, sweep_values
from thesis1.stages import run
from tests.thesis_data import MODELS_TOML


def worst_miss(a, b) -> float:
    a, b = np.asarray(a, complex), np.asarray(b, complex)
    cost = np.abs(a[:, None] - b[None, :]) / np.maximum(np.abs(b[None, :]), 1.0)
    r, c = linear_sum_assignment(cost)
    return float(cost[r, c].max())


def test_viscosity_drift_matches_eig_of_a_plus_b_k(models):
    m = models["III"]
    K = run(m)["GAIN"].K
    values = sweep_values(0.03, 0.3, 12)
    r = closed_loop_sweep(m, "viscosity", values)
    np.testing.assert_array_equal(r.gain, K)
    for v, lam in zip(values, r.eigenvalues):
        s = m.with_values(viscosity=float(v)).system
        assert worst_miss(lam, np.linalg.eigvals(s.A + s.B @ K)) < 1e-9
    assert r.stable.all() and r.stable_range == (0.03, 0.3) and r.first_unstable == (None, None)
    # the open loop beside it is sweep()'s
    for v, lam in zip(values, r.open_loop.eigenvalues):
        assert worst_miss(lam, np.linalg.eigvals(m.with_values(viscosity=float(v)).system.A)) \
            < 1e-9


def test_the_stability_boundary_is_bisected(models):
    # K[0] = [k_s, c_xx, M, c_xy] cancels the retainer spring: a weaker spring destabilises
    m = models["III"]
    K = run(m)["GAIN"].K
    r = closed_loop_sweep(m, "spring_stiffness", sweep_values(1e5, 1e6, 8))
    below, above = r.first_unstable
    assert above is None and below is not None
    lo, hi = r.stable_range
    assert hi == 1e6 and 3e5 < lo < 6.2e5 and below <= lo

    def max_re(ks):
        s = m.with_values(spring_stiffness=float(ks)).system
        return np.linalg.eigvals(s.A + s.B @ K).real.max()

    assert max_re(below) >= 0 > max_re(lo)
    assert (lo - below) <= 1e-9 * lo
    assert not r.stable[0] and r.stable[-1]


def test_nondimensional_model_holds_the_physical_gain(models):
    m = models["III"].with_values(states="nondimensional")
    K = run(m)["GAIN"].K_physical
    r = closed_loop_sweep(m, "viscosity", sweep_values(0.03, 0.3, 4))
    np.testing.assert_array_equal(r.gain, K)
    s = models["III"].with_values(viscosity=0.3).system
    assert worst_miss(r.eigenvalues[-1], np.linalg.eigvals(s.A + s.B @ K)) < 1e-9


def test_cli_json_and_text():
    cmd = [str(Path(sys.executable).parent / "thesis1"), "sweep", str(MODELS_TOML), "--model", "III",
           "--param", "viscosity", "--from", "0.03", "--to", "0.3", "--steps", "6",
           "--closed-loop"]
    p = subprocess.run(cmd + ["--format", "json"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)["sweep"]
    assert np.array(d["gain"]).shape == (2, 4)
    lam = np.array(d["closed_loop_eigenvalues"])
    assert lam.shape == (6, 4, 2)
    assert d["stable_range"] == [0.03, 0.3] and d["first_unstable"] == [None, None]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "stable range of viscosity: 0.03 to 0.3 N s/m²" in p.stdout
    assert "Re λ, closed loop A + B K" in p.stdout and "Re λ, open loop A" in p.stdout
    bad = subprocess.run(cmd + ["--pole-set", "3"], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2
    assert bad.stderr.strip().endswith("--pole-set: the model has 2 pole set(s), not 3")
