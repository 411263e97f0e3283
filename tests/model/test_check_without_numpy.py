"""A models file's fields are read and checked without numpy (``systems=False``: what the app's
start does while the full check runs elsewhere), and :func:`with_system` then gives each model
the System the full check builds; the RUN defaults the app's menu shows before numpy is loaded
(:mod:`thesis1.run_defaults`) are the System's own."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from thesis1.model import (
    ModelError,
    bundled_models_path,
    complete_models,
    load_models,
    parse_models,
    with_system,
)
from thesis1.run_defaults import run_defaults, state_names
from thesis1.system import System

MODELS = bundled_models_path()

#: Besides the bundled file: a rotor in the non-dimensional states of eq. 3.14 (its x0 is
#: D x₀), one in degrees, and a general system whose RUN2 tracks a reference (from rest).
EXTRA = """
[[model]]
name = "nondim"
land_length = 0.024
radius = 0.0016
clearance = 0.0009
attitude_angle = 45
eccentricity = 0.6
spring_stiffness = 5.0e5
mass = 25
viscosity = 0.103
states = "nondimensional"
poles = [-1, -1.25, "-1+0.5j", "-1-0.5j"]

[[model]]
name = "nondim-omega"
land_length = 0.024
radius = 0.0016
clearance = 0.0009
attitude_angle = 30
angle_unit = "deg"
eccentricity = 0.6
spring_stiffness = 0
mass = 25
viscosity = 0.103
states = "nondimensional"
reference_frequency = 7.5
poles = [-1, -1.25, "-1+0.5j", "-1-0.5j"]

[[model]]
name = "tracking"
A = [[0, 1, 0], [0, 0, 1], [-1, -3, -3]]
B = [[0], [0], [1]]
C = [[1, 0, 0]]
run2 = { reference = 1.0 }
poles = [-2, -3, -4]
"""


def test_reading_and_checking_a_models_file_imports_no_numpy():
    code = ("import sys\n"
            "from thesis1.cli.common import load\n"
            f"models = load({str(MODELS)!r}, systems=False)\n"
            "assert models and all(m.system is None for m in models)\n"
            "assert 'numpy' not in sys.modules, 'numpy'\n"
            "assert not [m for m in sys.modules if m.startswith('thesis1.system')]\n"
            "from thesis1.model import with_system\n"
            "with_system(models[0])\n"
            "assert 'numpy' in sys.modules and models[0].system is not None\n")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def _all_models(**kw):
    return load_models(MODELS, **kw) + parse_models(EXTRA, "extra.toml", **kw)


def test_with_system_gives_the_system_the_full_check_builds():
    full = _all_models()
    fields = _all_models(systems=False)
    assert fields == full                          # the same fields (system is not compared)
    for m, f in zip(fields, full):
        assert m.system is None
        assert with_system(m) is m
        s, t = m.system, f.system
        for key in ("A", "B", "C"):
            a, b = getattr(s, key), getattr(t, key)
            assert (a is None and b is None) or (np.array_equal(a, b) and a.dtype == b.dtype)
        for run in ("run1", "run2"):
            p, q = getattr(s, run), getattr(t, run)
            assert (p.dt, p.steps) == (q.dt, q.steps)
            assert p.x0.tobytes() == q.x0.tobytes()
        assert (s.state_labels, s.state_units) == (t.state_labels, t.state_units)
        assert s.crate(m.selection).indices == t.crate(f.selection).indices
        assert with_system(m).system is s           # built once


def test_the_run_defaults_are_the_systems():
    """What the menu shows before numpy is loaded is, bit for bit, what the System holds;
    and the values themselves: THESIS1's starts (c sin φ, 0, c cos φ, 0) and its swap for RUN2,
    D x₀ in the states of eq. 3.14, e₁ or rest for a general system."""
    models = {m.name: m for m in _all_models()}
    for m in models.values():
        (dt1, steps1, x01), (dt2, steps2, x02) = run_defaults(m)
        s = System.from_model(m)
        assert (dt1, steps1, dt2, steps2) == (s.run1.dt, s.run1.steps, s.run2.dt, s.run2.steps)
        assert np.array(x01).tobytes() == s.run1.x0.tobytes()
        assert np.array(x02).tobytes() == s.run2.x0.tobytes()
        assert state_names(m) == (s.state_labels, s.state_units)
    c, phi = 0.0009, 45.0                          # Model III: φ = 45 (rad, INTER 4)
    assert run_defaults(models["III"]) == (
        (0.01, 30, (c * math.sin(phi), 0.0, c * math.cos(phi), 0.0)),
        (0.1, 5000, (c * math.cos(phi), 0.0, c * math.sin(phi), 0.0)))
    x0 = run_defaults(models["nondim"])[0][2]      # x/c, x'/(cω); φ = 45° (the default unit)
    assert x0 == pytest.approx((math.sqrt(0.5), 0.0, math.sqrt(0.5), 0.0), rel=1e-15)
    assert run_defaults(models["nondim-omega"])[1][2] == pytest.approx(
        (math.cos(math.radians(30)), 0.0, math.sin(math.radians(30)), 0.0), rel=1e-15)
    assert run_defaults(models["tracking"]) == ((0.05, 200, (1.0, 0.0, 0.0)),
                                                (0.05, 200, (0.0, 0.0, 0.0)))
    assert state_names(models["tracking"]) == (("x1", "x2", "x3"), ("", "", ""))


@pytest.mark.parametrize("text,message", [
    ('[[model]]\nname = "a"\nA = [[0, 1], [0, 0]]\nB = [[0], [0]]\npoles = [-1, -2]\n',
     ("extra.toml: model 'a': B: must have full column rank 1, has rank 0 (drop the dependent "
      "inputs)")),
    ('[[model]]\nname = "a"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\npoles = [-1, -2, -3]\n',
     "extra.toml: model 'a': poles: expected 2 poles (one per state), got 3"),
])
def test_what_needs_the_numbers_is_left_to_with_system(text, message):
    """A check that needs numpy (the System's: B's rank, the pole count against n) is not made
    by ``systems=False``; :func:`with_system` makes it, with the full check's message."""
    with pytest.raises(ModelError) as full:
        parse_models(text, "extra.toml")
    assert str(full.value) == message
    (model,) = parse_models(text, "extra.toml", systems=False)
    with pytest.raises(ModelError) as later:
        with_system(model)
    assert str(later.value.located("extra.toml")) == message
    assert model.system is None


_GOOD = ('[[model]]\nname = "good"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n'
         'poles = [-1, -2]\n')
_RANK = _GOOD.replace('"good"', '"rank"').replace("[[0], [1]]", "[[0], [0]]")
_COUNT = _GOOD.replace('"good"', '"count"').replace("[-1, -2]", "[-1, -2, -3]")
_FIELD = _GOOD.replace('"good"', '"field"').replace("[-1, -2]", '[-1, "x"]')


@pytest.mark.parametrize("text", [
    _GOOD + _RANK + _COUNT, _GOOD + _COUNT + _RANK, _RANK + _GOOD, _GOOD + _GOOD.replace(
        '"good"', '"two"')])
def test_the_check_completed_raises_what_the_full_check_raises(tmp_path, text):
    """``complete_models`` on the models read without numpy raises the first problem the full
    check raises for the file (file order), or none."""
    f = tmp_path / "m.toml"
    f.write_text(text)
    try:
        full = load_models(f)
    except ModelError as e:
        full = str(e)
    models = load_models(f, systems=False)
    try:
        completed = complete_models(models, str(f))
    except ModelError as e:
        assert str(e) == full and str(e).startswith(f"{f}: model ")
    else:
        assert completed == full and all(m.system is not None for m in models)


def test_a_field_problem_is_found_without_numpy_but_not_always_first():
    """A field's problem stops ``systems=False`` at that model; the full check may stop at an
    earlier model's check that needs the numbers — the app's start asks the full check which
    comes first (the field problems alone cannot tell)."""
    with pytest.raises(ModelError, match="model 'field': poles\\[1\\]"):
        parse_models(_RANK + _FIELD, "m.toml", systems=False)
    with pytest.raises(ModelError, match="model 'rank': B: must have full column rank"):
        parse_models(_RANK + _FIELD, "m.toml")
