"""EIGEN: the thesis's Table 4.1.3 and §4.1.1's modes; EIGEN and COE say stability precisely: asymptotically stable, marginally stable (simple
eigenvalues on the imaginary axis) or unstable (Re > 0, or a repeated eigenvalue on the axis
with too few eigenvectors — the lecture's rigid-body double zero)."""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.model import bundled_models_path, load_models, parse_models
from thesis1.poles import stability
from thesis1.stages import run
from thesis1.present.results import sections, summary, to_json
from thesis1.present.stage_sections import stability_text
import math
from tests.thesis_data import TABLE_4_1_3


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
    assert stability_text(e.open_loop_stability) == \
        "marginally stable (on the imaginary axis: 0+2j, 0-2j)"


@pytest.mark.parametrize("A,verdict", [
    (np.zeros((3, 3)), "marginally stable"),                         # semisimple triple zero
    (np.array([[0.0, 1.0], [0.0, 0.0]]), "unstable"),                 # Jordan block
    (np.diag([-1.0, 1e-3]), "unstable"),
    (np.diag([-1.0, -1e-3]), "asymptotically stable"),
    (1e6 * np.array([[0.0, 1.0], [-1.0, 0.0]]), "marginally stable"),  # tolerance scales with ‖A‖
])
def test_classification_relative_to_the_norm(A, verdict):
    assert stability(A).verdict == verdict


@pytest.mark.parametrize("name", ["I", "II", "III", "IV"])
def test_table_4_1_3_eigenvalues(models, name):
    ev = run(models[name], until="EIGEN")["EIGEN"].eigenvalues
    remaining = list(ev)
    for printed in TABLE_4_1_3[name]:
        k = min(range(len(remaining)), key=lambda i: abs(remaining[i] - printed))
        z = remaining.pop(k)
        assert abs(z.real - complex(printed).real) <= 0.002, (name, printed, z)
        assert abs(z.imag - complex(printed).imag) <= 0.002, (name, printed, z)

def test_section_4_1_1_model_I_directions_and_settling_times(models):
    """§4.1.1: the complex pair belongs to x, the two real poles to y; 2 % settling times
    0.102 s (x) and 0.076 s (y)."""
    eig = run(models["I"], until="EIGEN")["EIGEN"]
    for mode in eig.modes:
        assert mode.direction == ("x" if mode.eigenvalue.imag != 0 else "y")
    ts = eig.settling_times
    # y: the slowest y pole is −52.13, 4/52.13 = 0.0767 s, which the thesis truncates to 0.076.
    assert ts["y"] == pytest.approx(4 / 52.1305, rel=1e-4)
    assert math.floor(ts["y"] * 1000) / 1000 == 0.076
    # x: exactly 4/39.795 = 0.1005 s; the thesis read σ ≈ −39 off Fig. 4.1.2 ("−39 ± i135"),
    # and 4/39 = 0.1026 truncates to its 0.102.
    assert ts["x"] == pytest.approx(4 / 39.7947, rel=1e-4)
    sigma_read = math.trunc(-max(m.eigenvalue.real for m in eig.modes if m.direction == "x"))
    assert sigma_read == 39
    assert math.floor(4 / sigma_read * 1000) / 1000 == 0.102
    # "the multiplication of these poles is 19746 and the addition is 78": the thesis's
    # −39 ± i135 is our x pair with both parts truncated to whole numbers.
    pair = next(m.eigenvalue for m in eig.modes if m.direction == "x" and m.eigenvalue.imag > 0)
    re_read, im_read = math.trunc(-pair.real), math.trunc(pair.imag)
    assert (re_read ** 2 + im_read ** 2, 2 * re_read) == (19746, 78)

def test_modes_are_consistent_with_their_eigenvalue(models):
    for mode in run(models["II"], until="EIGEN")["EIGEN"].modes:
        z = mode.eigenvalue
        assert mode.natural_frequency == pytest.approx(abs(z))
        assert mode.damping_ratio == pytest.approx(-z.real / abs(z))
        assert mode.settling_time == pytest.approx(4 / -z.real)
