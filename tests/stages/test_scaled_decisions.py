"""Decisions that do not depend on units (issue 19, item 2): the rotor is controllable for any
parameters (one force per axis: b₁ = e₂/M, A b₁ has the structural 1 in row 1), so the crate
search must find indices (2, 2) at the extremes, and the printed A must show its 1s."""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.canonical import crate_search, decision_scaling
from thesis1.model import parse_models
from thesis1.present.text import text_report
from thesis1.stages import run
from thesis1.present.stage_sections import coe_verdict
from tests.thesis_data import MODEL_III_ROTOR_TOML

EXTREMES = {"eccentricity 0.99999": ("eccentricity = 0.6", "eccentricity = 0.99999"),
            "eccentricity 0.9999999": ("eccentricity = 0.6", "eccentricity = 0.9999999"),
            "mass 1e-9": ("mass = 25.0", "mass = 1e-9")}


def extreme(name: str):
    old, new = EXTREMES[name]
    rotor = MODEL_III_ROTOR_TOML.replace(old, new)
    assert new in rotor
    return parse_models(f'[[model]]\nname = "x"\n{rotor}'
                        f'pole_sets = [["-1+0.5j", "-1-0.5j", -1.25, -1.5], '
                        f'[-2, -3, -4, -5]]\n')[0]


@pytest.mark.parametrize("name", list(EXTREMES))
def test_the_extremes_are_controllable(name):
    m = extreme(name)
    A, B = m.system.A, m.system.B
    # independent: the controllability matrix [B, AB] of the rotor is, by its structure,
    # [[0, 0, b, 0], [b, 0, ·, ·], [0, 0, 0, b], [0, b, ·, ·]] with b = 1/M: its determinant is
    # b⁴ ≠ 0 whatever the damping (A's first and third rows are e₂ᵀ and e₄ᵀ exactly)
    assert A[0].tolist() == [0.0, 1.0, 0.0, 0.0] and A[2].tolist() == [0.0, 0.0, 0.0, 1.0]
    assert crate_search(A, B).indices == (2, 2)
    assert sum(crate_search(A, B, "columns").indices) == 4     # Scheme II: b₁ goes further
    for pole_set in (1, 2):
        r = run(m, pole_set)
        assert r.error is None
        assert r["COM"].controllable
        assert len(r["COE"].uncontrollable) == 0
        text = text_report([r], plots=False)
        assert "uncontrollable" not in text.lower() and "partially" not in text.lower()
        # placed, or failed with the digits lost said: never silent
        coe = r["COE"]
        if coe.status != "ok":
            assert any(w.code == "pole-error" and w["digits"] == coe.digits
                       for w in coe.warnings) or \
                "do NOT match" in coe_verdict(coe)


@pytest.mark.parametrize("name", list(EXTREMES))
def test_the_structural_ones_of_a_are_printed(name):
    r = run(extreme(name), until="ABMAT")
    text = text_report([r], plots=False)
    block = text.split("DYNAMIC MATRIX")[1].split("INPUT MATRIX")[0]
    rows = [line.split() for line in block.splitlines()
            if line.strip() and not line.strip().startswith(("--", "*"))]
    assert len(rows) == 4
    assert float(rows[0][1]) == 1.0 and float(rows[2][3]) == 1.0


def test_the_scaling_is_exact_and_the_indices_are_invariant():
    rng = np.random.default_rng(3)
    A, B = rng.standard_normal((6, 6)), rng.standard_normal((6, 2))
    G = np.diag(10.0 ** rng.uniform(-8, 8, 6))            # units: a wild diagonal change
    As, Bs = np.linalg.solve(G, A @ G), np.linalg.solve(G, B)
    assert crate_search(A, B).indices == crate_search(As, Bs).indices == (3, 3)
    d = decision_scaling(As)
    assert np.all(np.log2(d) == np.round(np.log2(d)))     # powers of 2: D⁻¹ A D exact
    # an uncontrollable mode stays uncontrollable: a decoupled state no input reaches
    A2 = np.zeros((3, 3)); A2[0, 1] = 1.0; A2[2, 2] = -1.0
    B2 = np.array([[0.0], [1.0], [0.0]])
    assert crate_search(A2, B2).indices == (2,)


def _balance(A, e):
    """Σ log₂(r_i/ρ)² of D⁻¹ A D, D = 2**e, recomputed here (r_i: row i's off-diagonal norm,
    ρ: the largest row norm with the diagonal)."""
    A = np.abs(np.asarray(A, dtype=float))
    diag = np.diag(A)
    off = A - np.diag(diag)
    S = off * np.exp2(e[None, :] - e[:, None])
    r = np.linalg.norm(S, axis=1)
    rho = max(r.max(), diag.max())
    live = r > 0
    return float(np.sum(np.log2(r[live] / rho) ** 2)), r, rho, live


def _bundled_matrices(models):
    for name, m in models.items():
        for k in range(1, len(m.pole_sets) + 1):
            r = run(m, k)
            if r.error is None and "COE" in r:
                yield f"{name}/{k}", m, r["COE"].A_closed


def test_decision_scaling_stops_when_a_sweep_no_longer_improves(models):
    """Issue 25 §4: on every bundled closed loop (and open loop) the scaling stops well before
    its cap, at a D that one more sweep (computed here) would not improve."""
    seen = 0
    for label, m, Acl in _bundled_matrices(models):
        for M in (m.system.A, Acl):
            d, sweeps = decision_scaling(M, with_sweeps=True)
            assert sweeps < 20, label
            e = np.log2(d)
            assert np.all(e == np.round(e)) and e.max() == 0
            now, r, rho, live = _balance(M, e)
            step = np.zeros_like(e)
            step[live] = np.round(0.5 * np.log2(r[live] / rho))
            if np.any(step):
                after, *_ = _balance(M, e + step)
                assert after >= now * (1 - 1e-9), label
            if sweeps:                                     # and it did improve on D = I
                assert now < _balance(M, np.zeros_like(e))[0], label
            seen += 1
    assert seen == 24


def _pbh_rank(A, B):
    """n minus the largest drop of [A − λI, B]'s rank over A's eigenvalues (PBH)."""
    n = A.shape[0]
    drops = [n - np.linalg.matrix_rank(np.hstack([A - lam * np.eye(n), B]))
             for lam in np.linalg.eigvals(A)]
    return n - max(drops)


@pytest.mark.parametrize("seed", range(6))
def test_the_decisions_are_those_of_the_pbh_test(seed, models):
    """The same decisions as with the 60-sweep scaling: the rank of the crate equals PBH's on
    wild units (a diagonal change over 16 decades) and on the bundled models."""
    rng = np.random.default_rng(seed)
    A, B = rng.standard_normal((6, 6)), rng.standard_normal((6, 2))
    A[:, 5] = 0.0; A[5, :] = 0.0; A[5, 5] = -1.0; B[5] = 0.0       # one mode no input reaches
    G = np.diag(10.0 ** rng.uniform(-8, 8, 6))
    As, Bs = np.linalg.solve(G, A @ G), np.linalg.solve(G, B)
    assert crate_search(As, Bs).rank == _pbh_rank(A, B) == 5
    if seed == 0:
        for m in models.values():
            A, B = m.system.A, m.system.B
            assert crate_search(A, B).rank == _pbh_rank(A, B), m.name
