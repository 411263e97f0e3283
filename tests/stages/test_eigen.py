"""EIGEN and COE say stability precisely: asymptotically stable, marginally stable (simple
eigenvalues on the imaginary axis) or unstable (Re > 0, or a repeated eigenvalue on the axis
with too few eigenvectors — the lecture's rigid-body double zero)."""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.models import bundled_models_path, load_models, parse_models
from thesis1.poles import stability
from thesis1.stages import run
from thesis1.present.results import summary, to_json


@pytest.fixture(scope="module")
def bundled():
    return {m.name: m for m in load_models(bundled_models_path())}


def test_two_disk_rigid_body_mode_is_not_stable(bundled):
    """two-disk: A has a double zero (the free rigid-body motion) with one eigenvector, which
    rounding shows as ±3.8e-9j; thesis1 called it "stable" before."""
    r = run(bundled["two-disk"])
    e = r["EIGEN"]
    A = r.system.A
    # the oracle: rank(A) = 3 (one eigenvector for 0) while 0 is a double root of det(sI − A)
    assert np.linalg.matrix_rank(A) == 3
    assert abs(np.poly(A)[-1]) < 1e-12 and abs(np.poly(A)[-2]) < 1e-12
    assert e.stability == "unstable" and e.stable is False
    assert to_json(e)["stability"] == "unstable" and to_json(e)["stable"] is False
    assert "0 is a double eigenvalue on the imaginary axis with 1 eigenvector" in summary(e)
    assert r["COE"].stability == "asymptotically stable"
    assert to_json(r["COE"])["stability"] == "asymptotically stable"


def test_double_integrator_is_unstable_and_thesis_rotors_asymptotically_stable(bundled):
    name = next(n for n in bundled if "integrator" in n)
    assert run(bundled[name])["EIGEN"].stability == "unstable"
    for model in ("I", "II", "III", "IV"):
        assert run(bundled[model])["EIGEN"].stability == "asymptotically stable"


def test_simple_axis_eigenvalues_are_marginally_stable():
    model = parse_models('[[model]]\nname = "osc"\nA = [[0, 1], [-4, 0]]\nB = [[0], [1]]\n'
                         'poles = [-1, -2]\n')[0]
    e = run(model)["EIGEN"]
    assert e.stability == "marginally stable"
    assert e.open_loop_stability.text() == "marginally stable (on the imaginary axis: 0+2j, 0-2j)"


@pytest.mark.parametrize("A,verdict", [
    (np.zeros((3, 3)), "marginally stable"),                         # semisimple triple zero
    (np.array([[0.0, 1.0], [0.0, 0.0]]), "unstable"),                 # Jordan block
    (np.diag([-1.0, 1e-3]), "unstable"),
    (np.diag([-1.0, -1e-3]), "asymptotically stable"),
    (1e6 * np.array([[0.0, 1.0], [-1.0, 0.0]]), "marginally stable"),  # tolerance scales with ‖A‖
])
def test_classification_relative_to_the_norm(A, verdict):
    assert stability(A).verdict == verdict
