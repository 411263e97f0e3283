"""models.py: the TOML format, its validation and edits."""

from __future__ import annotations

import math

import pytest

from conftest import MODELS_TOML, TABLE_4_1_1
from thesis1.models import ModelError, load_models, parse_models, parse_pole

ROTOR = """
[[model]]
name = "R"
land_length = 0.024
radius = 0.0016
clearance = 0.0009
attitude_angle = 45.0
eccentricity = 0.6
spring_stiffness = 5.0e5
mass = 25.0
viscosity = 0.103
poles = [-2, -3, -4, -5]
"""


def test_bundled_models_hold_table_4_1_1_and_the_lecture(models):
    assert list(models) == ["I", "II", "III", "IV", "double-integrator", "two-disk"]
    for name, (l, R, c, eta) in TABLE_4_1_1.items():
        r = models[name].rotor
        assert (r.land_length, r.radius, r.clearance, r.viscosity) == (l, R, c, eta)
        assert (r.attitude_angle, r.angle_unit, r.eccentricity) == (45.0, "rad", 0.6)
        assert (r.spring_stiffness, r.mass) == (5e5, 25.0)
        assert models[name].pole_sets == ((complex(-1, 0.5), complex(-1, -0.5), -1.25, -1.5),
                                          (-2, -3, -4, -5))


def test_angle_unit_defaults_to_degrees():
    m = parse_models(ROTOR)[0]
    assert m.rotor.angle_unit == "deg"
    assert m.rotor.attitude_angle_rad == pytest.approx(math.pi / 4)


@pytest.mark.parametrize("text,value", [("-1+0.5j", complex(-1, 0.5)), ("-1 - 0.5j",
                                        complex(-1, -0.5)), (-2, -2), (-2.5, -2.5),
                                        ("-3", -3), ("2j", 2j), ("-1-2i", complex(-1, -2))])
def test_poles_are_numbers_or_complex_strings(text, value):
    assert parse_pole(text) == value


@pytest.mark.parametrize("change,message", [
    ({"clearance": -1.0}, "model 'R': clearance: must be positive, got -1.0"),
    ({"eccentricity": 1.0}, "model 'R': eccentricity: must be in [0, 1), got 1.0"),
    ({"mass": 0}, "model 'R': mass: must be positive, got 0"),
    ({"viscosity": math.nan}, "model 'R': viscosity: must be finite, got nan"),
    ({"radius": "big"}, "model 'R': radius: expected a number, got the string 'big'"),
    ({"angle_unit": "degree"}, "model 'R': angle_unit: expected one of 'deg', 'rad', got "
                               "'degree' (did you mean 'deg'?)"),
    ({"poles": ["-1+1j", -2, -3, -4]}, "model 'R': poles: not closed under conjugation: "
                                       "-1+1j has no partner -1-1j"),
    ({"poles": [-1, -2, -3]}, "model 'R': poles: expected 4 poles (one per state), got 3"),
    ({"poles": [-1, "x", -3, -4]}, "model 'R': poles[1]: 'x' is not a complex number (write "
                                   "it like \"-1+0.5j\")"),
])
def test_edits_are_validated_like_files(change, message):
    m = parse_models(ROTOR)[0]
    with pytest.raises(ModelError) as e:
        m.with_values(**change)
    assert str(e.value) == message
    assert m.rotor.clearance == 0.0009          # the model is untouched


def test_with_values_accepts_a_good_edit_and_round_trips():
    m = parse_models(ROTOR)[0]
    m2 = m.with_values(clearance=0.0004)
    assert m2.rotor.clearance == 0.0004 and m.rotor.clearance == 0.0009
    again = parse_models("[[model]]\n" + "\n".join(
        f"{k} = {_toml(v)}" for k, v in m2.to_dict().items()))[0]
    assert again == m2


def _toml(v):
    import json

    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml(x)}" for k, x in v.items()) + " }"
    return json.dumps(v)


def test_unknown_key_suggests_the_near_name():
    with pytest.raises(ModelError) as e:
        parse_models(ROTOR.replace("clearance", "clearence"), "f.toml")
    assert str(e.value) == "f.toml: model 'R': clearence: unknown key (did you mean 'clearance'?)"


def test_syntax_error_names_the_line():
    with pytest.raises(ModelError) as e:
        parse_models(ROTOR.replace("mass = 25.0", "mass = = 25.0"), "f.toml")
    assert str(e.value).startswith("f.toml:10: TOML syntax error: ")


def test_missing_name_and_missing_file():
    with pytest.raises(ModelError) as e:
        parse_models(ROTOR.replace('name = "R"\n', ""), "f.toml")
    assert str(e.value) == "f.toml: model #1: name: missing (every model needs a name)"
    with pytest.raises(ModelError) as e:
        load_models("/nonexistent/models.toml")
    assert str(e.value) == "/nonexistent/models.toml: no such file"


def test_general_system_checks():
    base = '[[model]]\nname = "S"\nA = [[0, 1], [0, 0]]\nB = [[0, 0], [1, 1]]\npoles = [-1, -2]\n'
    with pytest.raises(ModelError) as e:
        parse_models(base, "s.toml")
    assert str(e.value) == ("s.toml: model 'S': B: must have full column rank 2, has rank 1 "
                            "(drop the dependent inputs)")
    with pytest.raises(ModelError) as e:
        parse_models(base.replace("[[0, 1], [0, 0]]", "[[0, 1, 2], [0, 0]]"), "s.toml")
    assert str(e.value) == "s.toml: model 'S': A: rows must have equal, non-zero length, " \
                           "got lengths [3, 2]"


def test_bundled_file_loads_from_the_package():
    from thesis1.models import bundled_models_path

    assert load_models(bundled_models_path()) == load_models(MODELS_TOML)
