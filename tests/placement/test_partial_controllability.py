"""Partially controllable systems (§2.4.6) in every method: hand-built Kalman decompositions with
known uncontrollable eigenvalues, hidden by a random orthogonal change of coordinates."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from thesis1.model import parse_models
from thesis1.placement import place
from thesis1.stages import run
from thesis1.present.results import to_json
from thesis1.present.stage_sections import coe_verdict
from tests.thesis_data import system_toml

METHODS_M1 = ("luenberger", "ackermann", "direct", "robust")
METHODS_M2 = ("luenberger", "direct", "modal", "robust")


def kalman_system(uncontrollable, n_bar=3, m=1, seed=0):
    """(A, B) = V [[A11, A12], [0, A22]] Vᵀ, V [B1; 0], with (A11, B1) controllable and
    eig(A22) = ``uncontrollable`` (a real diagonal A22: the oracle's eigenvalues exactly)."""
    rng = np.random.default_rng(seed)
    k = len(uncontrollable)
    n = n_bar + k
    A11 = rng.standard_normal((n_bar, n_bar))
    B1 = rng.standard_normal((n_bar, m))
    A_bar = np.zeros((n, n))
    A_bar[:n_bar, :n_bar] = A11
    A_bar[:n_bar, n_bar:] = rng.standard_normal((n_bar, k))
    A_bar[n_bar:, n_bar:] = np.diag(uncontrollable)
    B_bar = np.vstack([B1, np.zeros((k, m))])
    V, _ = np.linalg.qr(rng.standard_normal((n, n)))
    return V @ A_bar @ V.T, V @ B_bar


def sorted_c(values):
    values = np.asarray(values, dtype=complex)
    return values[np.lexsort((values.imag, values.real))]


def toml_model(name, A, B, poles, method="luenberger"):
    return system_toml(A, B, poles, name, method=method)


@pytest.mark.parametrize("method", METHODS_M1)
def test_every_method_places_the_controllable_part_given_n_bar_poles(method):
    A, B = kalman_system([-0.7, -1.3], n_bar=3, m=1, seed=1)
    p = place(method, A, B, [-2.0, -3.0, -4.0])
    eig = sorted_c(np.linalg.eigvals(A + B @ p.K))
    assert np.allclose(eig, sorted_c([-4, -3, -2, -1.3, -0.7]), atol=1e-7)
    assert p.max_pole_error < 1e-7
    (part,) = [n for n in p.notes if n.code == "placed-on-controllable-part"]
    assert (part["rank"], part["n"]) == (3, 5)
    np.testing.assert_allclose(sorted(z.real for z in part["uncontrollable"]), [-1.3, -0.7])


@pytest.mark.parametrize("method", METHODS_M2)
def test_every_multi_input_method_on_a_partially_controllable_system(method):
    A, B = kalman_system([-0.5, -2.5], n_bar=4, m=2, seed=2)
    p = place(method, A, B, [-1.0, -2.0, -3.0, -4.0])
    eig = sorted_c(np.linalg.eigvals(A + B @ p.K))
    if method != "modal":                  # modal only approximates (m < n̄): its notes say so
        assert np.allclose(eig, sorted_c([-4, -3, -2.5, -2, -1, -0.5]), atol=1e-6)
        assert p.max_pole_error < 1e-6
    # the uncontrollable eigenvalues stay, whatever the method
    for z in (-0.5, -2.5):
        assert np.min(np.abs(eig - z)) < 1e-8


@pytest.mark.parametrize("method", METHODS_M1)
def test_given_n_poles_the_ones_equal_to_uncontrollable_eigenvalues_are_met(method):
    A, B = kalman_system([-0.7, -1.3], n_bar=3, m=1, seed=3)
    model = parse_models(toml_model("met", A, B, [-2, -3, -0.7, -4, -1.3], method))[0]
    r = run(model)
    assert r.ok and r["COE"].status == "ok", coe_verdict(r["COE"])
    assert r["COE"].max_pole_error < 1e-7
    assert sorted_c(r["DEIG"].poles).tolist() == sorted_c([-4, -3, -2]).tolist()


@pytest.mark.parametrize("method", METHODS_M1)
def test_a_pole_no_feedback_can_reach_is_named_and_fails_the_run(method):
    """The issue's example: all three poles of a system whose third state is uncontrollable;
    −5 cannot be reached (the uncontrollable −0.7 stays): never 'RESULT: ok'."""
    A = np.array([[0, 1, 0], [-2, -0.5, 0], [0, 0, -0.7]])
    B = np.array([[0.0], [1.0], [0.0]])
    model = parse_models(toml_model("drop", A, B, [-3, -4, -5], method))[0]
    r = run(model)
    coe = r["COE"]
    assert not r.ok and coe.status == "failed"
    eig = sorted_c(coe.eigenvalues)
    assert np.min(np.abs(eig + 0.7)) < 1e-12                   # −0.7 stays
    # the unreached request is judged with its true error: the nearest eigenvalue left to it
    # −4 and −5 placed, −3 asked where only −0.7 is left: |−0.7 + 3| / 3
    assert coe.max_pole_error == pytest.approx(2.3 / 3, rel=1e-9)
    assert "cannot be reached" in coe_verdict(coe)
    deig = [f for f in r.warnings if f.stage == "DEIG"]
    assert [(f.code, f["poles"]) for f in deig] == [("unreachable-poles", (-3 + 0j,))]


def test_modal_keeps_the_uncontrollable_eigenvalues_and_says_what_it_misses():
    """modal (eq. 2.31) can only approximate with m < n̄; on the controllable part it still
    leaves the uncontrollable eigenvalues where they are and reports its misses."""
    A, B = kalman_system([-0.7, -1.3], n_bar=3, m=1, seed=1)
    p = place("modal", A, B, [-2.0, -3.0, -4.0])
    eig = np.linalg.eigvals(A + B @ p.K)
    for z in (-0.7, -1.3):
        assert np.min(np.abs(eig - z)) < 1e-8
    (part,) = [n for n in p.notes if n.code == "placed-on-controllable-part"]
    assert (part["rank"], part["n"]) == (3, 5)
    np.testing.assert_allclose(sorted(z.real for z in part["uncontrollable"]), [-1.3, -0.7])
    if p.max_pole_error > 1e-9:
        assert any(note.code == "modal-approximate" for note in p.notes)


def test_not_stabilisable_is_said_and_fails():
    A, B = kalman_system([0.5], n_bar=2, m=1, seed=4)
    model = parse_models(toml_model("unstab", A, B, [-1, -2]))[0]
    r = run(model)
    assert not r.ok
    assert coe_verdict(r["COE"]).startswith("the system cannot be stabilised: the uncontrollable "
                                       "eigenvalue 0.5 (Re ≥ 0)")
    assert to_json(r["COE"])["unstabilisable"] == [[pytest.approx(0.5), pytest.approx(0.0)]]


def _cli(tmp_path: Path, text: str) -> subprocess.CompletedProcess:
    f = tmp_path / "m.toml"
    f.write_text(text)
    script = Path(sys.executable).parent / "thesis1"
    return subprocess.run([str(script), "run", str(f), "--no-plots"],
                          capture_output=True, text=True, cwd=tmp_path)


def test_cli_exit_1_for_an_unreachable_pole(tmp_path):
    A = [[0, 1, 0], [-2, -0.5, 0], [0, 0, -0.7]]
    out = _cli(tmp_path, toml_model("drop", A, [[0], [1], [0]], [-3, -4, -5]))
    assert out.returncode == 1, out.stderr
    assert "RESULT: FAILED" in out.stdout and "RESULT: ok" not in out.stdout
    assert "cannot be reached" in out.stdout


def test_cli_exit_2_for_a_pole_count_that_is_neither_n_nor_n_bar(tmp_path):
    A = [[0, 1, 0], [-2, -0.5, 0], [0, 0, -0.7]]
    out = _cli(tmp_path, toml_model("count", A, [[0], [1], [0]], [-3, -4, -5, -6]))
    assert out.returncode == 2
    assert out.stderr.strip().endswith("model 'count': poles: expected 2 poles (the "
                                       "controllable part: 2 of 3 states) or 3, got 4")
    assert out.stdout == ""
