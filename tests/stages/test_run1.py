"""RUN1: the free response against scipy's solve_ivp, THESIS1's defaults (and RUN2's swapped start),
overridden settings."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.reference import reference_solution
from thesis1.stages import run


def test_run1_agrees_with_solve_ivp(models):
    r = run(models["I"], until="RUN1")
    resp = r["RUN1"]
    expected = reference_solution(r["ABMAT"].A, resp.x0, resp.t)
    scale = np.abs(expected).max(axis=0)
    assert np.max(np.abs(resp.x - expected) / scale) < 1e-9


def test_thesis_defaults_and_the_swapped_start(models):
    """RUN1: dt 0.01 s, 30 steps, x0 = (c sin φ, 0, c cos φ, 0); RUN2: dt 0.1 s, 5000 steps,
    x0 = (c cos φ, 0, c sin φ, 0) — THESIS1 swaps sin and cos between the two."""
    r = run(models["III"])
    c, phi = 0.0009, 45.0                       # φ as THESIS1 used it: 45 rad
    r1, r2 = r["RUN1"], r["RUN2"]
    assert (r1.dt, r1.steps, len(r1.t)) == (0.01, 30, 31)
    assert (r2.dt, r2.steps, len(r2.t)) == (0.1, 5000, 5001)
    np.testing.assert_allclose(r1.x0, [c * math.sin(phi), 0, c * math.cos(phi), 0])
    np.testing.assert_allclose(r2.x0, [c * math.cos(phi), 0, c * math.sin(phi), 0])
    assert r2.t[-1] == pytest.approx(500.0)


def test_overriding_run_settings(models):
    m = models["III"].with_values(run1={"dt": 0.002, "steps": 7, "x0": [1e-4, 0, 0, 0]})
    r1 = run(m, until="RUN1")["RUN1"]
    assert len(r1.t) == 8 and r1.t[-1] == pytest.approx(0.014)
    np.testing.assert_array_equal(r1.x0, [1e-4, 0, 0, 0])
