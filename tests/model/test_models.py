"""models.py: the TOML format, its validation and edits."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.thesis_data import MODELS_TOML, TABLE_4_1_1
from thesis1.model import ModelError, load_models, parse_models, parse_pole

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
    assert list(models) == ["I", "II", "III", "IV", "double-integrator", "two-disk",
                            "III-sensors", "double-integrator-specs"]
    for name, (l, R, c, eta) in TABLE_4_1_1.items():
        r = models[name].rotor
        assert (r.land_length, r.radius, r.clearance, r.viscosity) == (l, R, c, eta)
        assert (r.attitude_angle, r.angle_unit, r.eccentricity) == (45.0, "rad", 0.6)
        assert (r.spring_stiffness, r.mass) == (5e5, 25.0)
        assert models[name].pole_sets == ((complex(-1, 0.5), complex(-1, -0.5), -1.25, -1.5),
                                          (-2, -3, -4, -5))


def test_bundled_models_use_the_observer_and_specs_keys(models):
    sensors, specs = models["III-sensors"], models["double-integrator-specs"]
    assert sensors.rotor == models["III"].rotor
    assert sensors.C == ((1, 0, 0, 0), (0, 0, 1, 0)) and sensors.observer_speed is None
    assert sensors.observer_poles == (complex(-20, 141), complex(-20, -141), complex(-25, 141),
                                      complex(-25, -141))
    assert specs.specs.overshoot == 0.1 and specs.specs.settling_time == 4.0
    assert specs.pole_sets[0][0] == pytest.approx(complex(-1, 1.364), abs=1e-3)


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
    from thesis1.model import bundled_models_path

    assert load_models(bundled_models_path()) == load_models(MODELS_TOML)


# --- one schema ----------------------------------------------------------------------------

def test_the_schema_declares_inter_1_to_8_with_the_fortrans_labels_and_units():
    from thesis1.model import INTER_PARAMETERS

    assert INTER_PARAMETERS == (
        (1, "land_length", "LAND LENGTH OF BEARING", "m"),
        (2, "radius", "RADIUS OF JOURNAL BEARING", "m"),
        (3, "clearance", "CLEARANCE BETWEEN HOUSING AND JOURNAL BEARING", "m"),
        (4, "attitude_angle", "ATTITUDE ANGLE IN COORDINATE SYSTEM", "deg|rad"),
        (5, "eccentricity", "STATIC ECCENTRICITY RATIO", "-"),
        (6, "spring_stiffness", "RETAINER SPRING STIFFNESS COEFFICIENT", "N/m"),
        (7, "mass", "MASS PER LAND OF THE BEARING", "kg"),
        (8, "viscosity", "VISCOSITY OF OIL", "N s/m²"),
    )


def test_defaults_methods_and_key_lists_come_from_the_schema():
    import dataclasses

    from thesis1 import placement
    from thesis1.model import schema, toml_edit
    from thesis1.model import DEFAULTS, FIELDS, METHODS, Model

    # the method list is one object, used by the loader and by the placement methods
    assert placement.METHODS is METHODS is schema.FIELD["method"].choices
    assert METHODS == ("luenberger", "ackermann", "direct", "modal", "robust", "output", "lqr")
    # the Model's defaults are the schema's
    fields = {f.name: f.default for f in dataclasses.fields(Model)}
    for key in ("description", "selection", "method", "desired_form", "convention",
                "numerical_output", "graphical_output", "plotter_output"):
        assert fields[key] == DEFAULTS[key]
    assert DEFAULTS == {"description": "", "angle_unit": "deg", "film": "pi",
                        "states": "physical", "selection": "rows", "method": "luenberger",
                        "desired_form": "companion", "convention": "thesis",
                        "numerical_output": True,
                        "graphical_output": True, "plotter_output": False}
    # the store leaves out of a table exactly what the schema's defaults say
    assert all(toml_edit.is_default(k, v) for k, v in DEFAULTS.items())
    assert not any(toml_edit.is_default(k, v) for k, v in (
        ("method", "robust"), ("plotter_output", True), ("film", "2pi"), ("name", "")))
    # every key is allowed exactly where its group says
    keys = {f.key for f in FIELDS}
    assert set(schema.COMMON_KEYS + schema.ROTOR_KEYS + schema.SYSTEM_KEYS) == keys
    assert schema.SYSTEM_KEYS == ("A", "B")
    assert schema.ROTOR_KEYS[-4:] == ("angle_unit", "film", "states", "reference_frequency")
    assert schema.SPECS_KEYS == ("overshoot", "settling_time", "zeta", "wn", "rise_time", "far")


def test_to_dict_writes_each_key_the_model_sets_and_leaves_defaults_out():
    m = parse_models(ROTOR)[0]
    assert m.to_dict() == {
        "name": "R", "land_length": 0.024, "radius": 0.0016, "clearance": 0.0009,
        "attitude_angle": 45.0, "eccentricity": 0.6, "spring_stiffness": 5.0e5, "mass": 25.0,
        "viscosity": 0.103, "angle_unit": "deg", "poles": [-2.0, -3.0, -4.0, -5.0],
        "numerical_output": True, "graphical_output": True, "plotter_output": False}
    full = parse_models(ROTOR + 'description = "d"\nfilm = "2pi"\nselection = "columns"\n'
                        'method = "robust"\ndesired_form = "blocks"\n'
                        'C = [[1, 0, 0, 0], [0, 0, 1, 0]]\nobserver = { speed = 5 }\n'
                        'run1 = { dt = 0.02 }\nrun2 = { steps = 10, reference = [1, 2] }\n'
                        'direct = { objective = "condition" }\n')[0]
    d = full.to_dict()
    assert {k: d[k] for k in ("description", "film", "selection", "method", "desired_form",
                              "observer", "run1", "run2", "direct")} == {
        "description": "d", "film": "2pi", "selection": "columns", "method": "robust",
        "desired_form": "blocks", "observer": {"speed": 5.0}, "run1": {"dt": 0.02},
        "run2": {"steps": 10, "reference": [1.0, 2.0]}, "direct": {"objective": "condition"}}
    assert parse_models("[[model]]\n" + "\n".join(f"{k} = {_toml(v)}" for k, v in d.items())
                        )[0] == full


# --- the System, built once ----------------------------------------------------------------

def test_validation_builds_the_system_once_and_the_model_carries_it(monkeypatch, models):
    import numpy as np

    from tests.thesis_data import TABLE_4_1_2
    from thesis1 import system as system_module

    m = models["III"]
    assert isinstance(m.system, system_module.System)
    assert m.system.A == pytest.approx(np.array(TABLE_4_1_2["III"]), abs=1e-3)   # Table 4.1.2
    calls = []
    real = system_module.System.from_model.__func__

    def counting(cls, model):
        calls.append(model.name)
        return real(cls, model)

    monkeypatch.setattr(system_module.System, "from_model", classmethod(counting))
    edited = m.with_values(clearance=0.000063)
    assert calls == ["III"]                                  # once per validation
    # rebuilt: Model IV's A
    assert edited.system.A == pytest.approx(np.array(TABLE_4_1_2["IV"]), abs=1e-3)
    assert m.system.A == pytest.approx(np.array(TABLE_4_1_2["III"]), abs=1e-3)   # the old kept


def test_the_system_takes_no_part_in_equality():
    from thesis1.model import Model

    a, b = parse_models(ROTOR)[0], parse_models(ROTOR)[0]
    assert a.system is not b.system and a == b and hash(a) == hash(b)
    hand = Model(name="h", pole_sets=((-1,),), A=((0.0,),), B=((1.0,),))
    assert hand.system is None


def test_a_general_systems_matrices_are_the_ones_written():
    m = parse_models('[[model]]\nname = "S"\nA = [[0, 1], [-2, -3]]\nB = [[0], [1]]\n'
                     'C = [[1, 0]]\npoles = [-1, -2]\n')[0]
    assert m.system.A.tolist() == [[0.0, 1.0], [-2.0, -3.0]]
    assert m.system.B.tolist() == [[0.0], [1.0]] and m.system.C.tolist() == [[1.0, 0.0]]


# --- desired form, observer, specs ---------------------------------------------------------

SYSTEM = '[[model]]\nname = "S"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n'


def test_desired_form_is_companion_unless_blocks():
    assert parse_models(SYSTEM + "poles = [-1, -2]\n")[0].desired_form == "companion"
    assert parse_models(SYSTEM + 'poles = [-1, -2]\ndesired_form = "blocks"\n'
                        )[0].desired_form == "blocks"
    with pytest.raises(ModelError) as e:
        parse_models(SYSTEM + 'poles = [-1, -2]\ndesired_form = "block"\n', "s.toml")
    assert str(e.value) == ("s.toml: model 'S': desired_form: expected one of 'companion', "
                            "'blocks', got 'block' (did you mean 'blocks'?)")


def test_observer_poles_or_an_observer_speed():
    m = parse_models(SYSTEM + 'C = [[1, 0]]\npoles = ["-1+1j", "-1-1j"]\n'
                              'observer_poles = [-5, -6]\n')[0]
    assert (m.observer_poles, m.observer_speed) == ((-5, -6), None)
    assert m.observer_pole_sets() == ((-5, -6),)
    m = parse_models(SYSTEM + 'C = [[1, 0]]\npoles = ["-1+1j", "-1-1j"]\n'
                              'observer = { speed = 5 }\n')[0]
    assert (m.observer_poles, m.observer_speed) == (None, 5.0)
    assert m.observer_pole_sets() == ((complex(-5, 5), complex(-5, -5)),)
    assert parse_models(SYSTEM + "poles = [-1, -2]\n")[0].observer_pole_sets() is None


@pytest.mark.parametrize("lines,message", [
    ('C = [[1, 0]]\nobserver_poles = [-5, -6]\nobserver = { speed = 5 }',
     "observer: give either observer_poles or observer, not both"),
    ("observer_poles = [-5, -6]",
     "observer_poles: needs an output matrix C in the model (the observer estimates x from "
     "y = C x)"),
    ("observer = { speed = 5 }",
     "observer: needs an output matrix C in the model (the observer estimates x from y = C x)"),
    ('C = [[1, 0]]\nobserver_poles = [-5, -6, -7]',
     "observer_poles: expected 2 poles (one per state), got 3"),
    ('C = [[1, 0]]\nobserver_poles = ["-5+1j", -6]',
     "observer_poles: not closed under conjugation: -5+1j has no partner -5-1j"),
    ('C = [[1, 0]]\nobserver_poles = "fast"',
     "observer_poles: expected a non-empty list of poles, got the string 'fast'"),
    ('C = [[1, 0]]\nobserver = 5', "observer: expected a table, got 5"),
    ('C = [[1, 0]]\nobserver = { sped = 5 }',
     "observer.sped: unknown key (did you mean 'speed'?)"),
    ('C = [[1, 0]]\nobserver = {}',
     "observer.speed: missing (the observer's poles are the controller's times speed)"),
    ('C = [[1, 0]]\nobserver = { speed = 0 }', "observer.speed: must be positive, got 0"),
    ('C = [[1, 0]]\nobserver = { speed = "x" }',
     "observer.speed: expected a number, got the string 'x'"),
])
def test_observer_bad_input(lines, message):
    with pytest.raises(ModelError) as e:
        parse_models(SYSTEM + "poles = [-1, -2]\n" + lines + "\n", "s.toml")
    assert str(e.value) == f"s.toml: model 'S': {message}"


def test_specs_give_the_double_integrator_minus_one_plus_minus_1_364j():
    from thesis1.model import Specs, poles_from_specs

    m = parse_models(SYSTEM + "specs = { overshoot = 0.10, settling_time = 4.0 }\n")[0]
    assert m.specs == Specs(overshoot=0.1, settling_time=4.0)
    (p1, p2), = m.pole_sets
    assert p1 == pytest.approx(complex(-1, 1.364), abs=1e-3) and p2 == p1.conjugate()
    # independently: a pair −σ ± jω_d has ζ = σ/|p| and overshoot exp(−πζ/√(1−ζ²)) = e^{−πσ/ω_d}
    assert math.exp(-math.pi * -p1.real / p1.imag) == pytest.approx(0.10, rel=1e-12)
    assert 4 / -p1.real == pytest.approx(4.0, rel=1e-12)        # 2 % settling: 4/(ζ ωn)
    assert poles_from_specs(m.specs, 2) == m.pole_sets[0]


def test_the_other_poles_go_far_times_farther_left_real_and_distinct():
    from thesis1.model import Specs, poles_from_specs

    poles = poles_from_specs(Specs(zeta=0.5, wn=2.0), 5)
    assert poles[0] == pytest.approx(complex(-1, math.sqrt(3)), abs=1e-12)
    assert poles[2:] == pytest.approx([-5.0, -5.5, -6.0], abs=1e-12)
    assert poles_from_specs(Specs(zeta=0.5, wn=2.0, far=3.0), 4)[2:] == pytest.approx(
        [-3.0, -3.3], abs=1e-12)
    m = parse_models(ROTOR.replace("poles = [-2, -3, -4, -5]",
                                   "specs = { zeta = 0.5, wn = 2.0, far = 10 }"))[0]
    assert m.pole_sets[0][2:] == pytest.approx([-10.0, -11.0], abs=1e-12)


def test_a_rise_time_gives_the_natural_frequency_of_that_10_to_90_percent_rise():
    import numpy as np
    from scipy import signal

    from thesis1.model import Specs

    for zeta, tr in ((0.3, 0.5), (0.5917, 2.0), (0.8, 1.0)):
        s = Specs(zeta=zeta, rise_time=tr)
        wn = s.natural_frequency
        t = np.linspace(0, np.pi / (wn * np.sqrt(1 - zeta ** 2)), 20_001)   # up to the peak
        _, y = signal.step(([wn * wn], [1, 2 * zeta * wn, wn * wn]), T=t)
        rise = np.interp(0.9, y, t) - np.interp(0.1, y, t)                  # y rises there
        assert rise == pytest.approx(tr, rel=1e-6)
        # Nise's fit of ωn t_r agrees to a few per cent
        assert wn * tr == pytest.approx(1 + 1.039 * zeta - 0.417 * zeta ** 2 + 1.76 * zeta ** 3,
                                        rel=0.02)


@pytest.mark.parametrize("specs,message", [
    ("{ overshoot = 10, settling_time = 4 }",
     "specs.overshoot: must be in (0, 1), got 10 (a fraction: 0.1 is 10 %)"),
    ("{ overshoot = 0.1 }", "specs: missing the speed: give settling_time, wn or rise_time"),
    ("{ settling_time = 4 }", "specs: missing the damping: give overshoot or zeta"),
    ("{ overshoot = 0.1, zeta = 0.5, wn = 1 }",
     "specs.zeta: give either overshoot or zeta, not both"),
    ("{ zeta = 0.5, wn = 1, rise_time = 2 }", "specs.rise_time: give either wn or rise_time, "
                                              "not both"),
    ("{ zeta = 1.0, wn = 1 }", "specs.zeta: must be in (0, 1), got 1.0"),
    ("{ zeta = 0.5, wn = -1 }", "specs.wn: must be positive, got -1"),
    ("{ zeta = 0.5, settling_time = 0 }", "specs.settling_time: must be positive, got 0"),
    ("{ zeta = 0.5, rise_time = -2.0 }", "specs.rise_time: must be positive, got -2.0"),
    ("{ zeta = 0.5, wn = 1, far = 1 }", "specs.far: must be greater than 1, got 1"),
    ("{ zeta = 0.5, wn = 1, fra = 3 }", "specs.fra: unknown key (did you mean 'far'?)"),
    ("{ zeta = nan, wn = 1 }", "specs.zeta: must be finite, got nan"),
    ("[0.1, 4]", "specs: expected a table, got a list"),
])
def test_specs_bad_input(specs, message):
    with pytest.raises(ModelError) as e:
        parse_models(SYSTEM + f"specs = {specs}\n", "s.toml")
    assert str(e.value) == f"s.toml: model 'S': {message}"


def test_specs_replace_poles_and_need_two_states():
    for key in ("poles = [-1, -2]", "pole_sets = [[-1, -2]]"):
        with pytest.raises(ModelError) as e:
            parse_models(SYSTEM + key + "\nspecs = { zeta = 0.5, wn = 1 }\n", "s.toml")
        assert str(e.value) == (f"s.toml: model 'S': specs: give either {key.split()[0]} or "
                                f"specs, not both")
    with pytest.raises(ModelError) as e:
        parse_models('[[model]]\nname = "S"\nA = [[0]]\nB = [[1]]\n'
                     'specs = { zeta = 0.5, wn = 1 }\n', "s.toml")
    assert str(e.value) == ("s.toml: model 'S': specs: specs give a dominant pair of poles and "
                            "need at least 2 states, the system has 1 (give poles)")


def test_with_values_swaps_poles_and_specs():
    m = parse_models(SYSTEM + "poles = [-1, -2]\n")[0]
    s = m.with_values(specs={"overshoot": 0.1, "settling_time": 4.0})
    assert s.specs is not None and "poles" not in s.to_dict()
    assert s.to_dict()["specs"] == {"overshoot": 0.1, "settling_time": 4.0}
    back = s.with_values(poles=[-3, -4])
    assert back.specs is None and back.pole_sets == ((-3, -4),)
    o = parse_models(SYSTEM + 'C = [[1, 0]]\npoles = [-1, -2]\nobserver = { speed = 3 }\n')[0]
    o2 = o.with_values(observer_poles=[-7, -8])
    assert (o2.observer_poles, o2.observer_speed) == ((-7, -8), None)


# --- the shortest form of a pole -----------------------------------------------------------

@pytest.mark.parametrize("pole,text", [(complex(-1.1, 0.5), "-1.1+0.5j"),
                                       (complex(-1, -0.5), "-1-0.5j"),
                                       (complex(0.1 + 0.2, 1e-20), "0.30000000000000004+1e-20j"),
                                       (complex(-2.5e-7, 3), "-2.5e-07+3j"), (-1.1, -1.1)])
def test_format_pole_is_the_shortest_form_that_reads_back(pole, text):
    from thesis1.model import format_pole

    assert format_pole(pole) == text
    assert parse_pole(format_pole(pole)) == pole


@settings(max_examples=200, deadline=None)
@given(st.floats(allow_nan=False, allow_infinity=False),
       st.floats(allow_nan=False, allow_infinity=False))
def test_format_pole_round_trips_every_double(re_, im):
    from thesis1.model import format_pole

    z = complex(re_, im)
    text = format_pole(z)
    assert parse_pole(text) == z
    if isinstance(text, str):
        assert len(text) <= len(f"{re_!r}{im:+}j")


# --- reading the file: encodings, special files, size, nesting ----------------------------

GOOD = SYSTEM + "poles = [-1, -2]\n"


def test_a_utf8_bom_is_accepted(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + GOOD.encode())
    assert load_models(path) == parse_models(GOOD)
    assert parse_models("\ufeff" + GOOD) == parse_models(GOOD)


@pytest.mark.parametrize("encoding", ["utf-16", "utf-16-le", "utf-16-be"])
def test_utf16_is_named(tmp_path, encoding):
    path = tmp_path / "u16.toml"
    data = GOOD.encode(encoding)
    if encoding != "utf-16":                       # with its byte-order mark
        data = ("\ufeff" + GOOD).encode(encoding)
    assert data[:2] in (b"\xff\xfe", b"\xfe\xff")
    path.write_bytes(data)
    with pytest.raises(ModelError) as e:
        load_models(path)
    assert str(e.value) == f"{path}: UTF-16 is not supported; save the file as UTF-8"


@pytest.mark.parametrize("encoding", ["utf-16-le", "utf-16-be"])
def test_utf16_without_a_bom_is_named_too(tmp_path, encoding):
    path = tmp_path / "u16.toml"
    path.write_bytes(GOOD.encode(encoding))
    with pytest.raises(ModelError) as e:
        load_models(path)
    assert str(e.value) == f"{path}: UTF-16 is not supported; save the file as UTF-8"


def test_a_bom_before_utf8_text_is_not_taken_for_utf16(tmp_path):
    path = tmp_path / "binary.toml"
    path.write_bytes(b"\xff\xfe[[model]]\n")      # the catalog's "not text" case
    with pytest.raises(ModelError) as e:
        load_models(path)
    assert str(e.value) == f"{path}:1: byte 0xff at column 1 is not UTF-8; save the file as UTF-8"


def test_windows_line_endings_load(tmp_path):
    path = tmp_path / "crlf.toml"
    path.write_bytes(GOOD.replace("\n", "\r\n").encode())
    assert load_models(path) == parse_models(GOOD)


@pytest.mark.parametrize("value", ["[" * 600 + "]" * 600, "{ a = " * 600 + "1" + " }" * 600])
def test_deep_nesting_is_one_line_not_a_recursion_error(tmp_path, value):
    path = tmp_path / "deep.toml"
    path.write_text(SYSTEM.replace("A = [[0, 1], [0, 0]]", f"A = {value}"))
    with pytest.raises(ModelError) as e:
        load_models(path)
    assert str(e.value) == (f"{path}: TOML syntax error: arrays or inline tables nested too "
                            f"deeply to read (hundreds of levels)")


def _thesis1(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "thesis1.cli", *args], capture_output=True,
                          text=True, timeout=60)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_is_refused_without_waiting_for_a_writer(tmp_path):
    fifo = tmp_path / "models.toml"
    os.mkfifo(fifo)
    proc = _thesis1("models", str(fifo))        # would hang for ever if it were opened to read
    assert (proc.returncode, proc.stdout) == (2, "")
    assert proc.stderr == (f"thesis1: {fifo}: is not a regular file: it is a named pipe (FIFO); "
                           f"nothing was read\n")


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
def test_a_device_is_refused_without_reading_it():
    proc = _thesis1("run", "/dev/zero")          # would read until MemoryError
    assert (proc.returncode, proc.stdout) == (2, "")
    assert proc.stderr == ("thesis1: /dev/zero: is not a regular file: it is a character "
                           "device; nothing was read\n")


def test_a_file_beyond_the_cap_is_refused_with_the_figure(tmp_path):
    from thesis1.model import MAX_FILE_BYTES

    assert MAX_FILE_BYTES == 64 * 2 ** 20
    path = tmp_path / "big.toml"
    with open(path, "wb") as f:                 # sparse: nothing of it is read
        f.truncate(MAX_FILE_BYTES + 5 * 2 ** 20)
    with pytest.raises(ModelError) as e:
        load_models(path)
    assert str(e.value) == (f"{path}: is 69.0 MB, larger than the 64 MB a models file may "
                            f"have; nothing was read")



def test_the_cap_is_the_largest_file_read(tmp_path, monkeypatch):
    from thesis1.model import read

    text = GOOD + "# " + "x" * 200 + "\n"
    monkeypatch.setattr(read, "MAX_FILE_BYTES", len(text))
    path = tmp_path / "m.toml"
    path.write_text(text)
    assert load_models(path) == parse_models(GOOD)              # at the cap: read
    path.write_text(text + "\n")
    with pytest.raises(ModelError) as e:
        load_models(path)
    assert str(e.value).startswith(f"{path}: is 0.0 MB, larger than the 0 MB")


def test_an_unreadable_file_says_so(tmp_path):
    if os.geteuid() != 0:
        path = tmp_path / "secret.toml"
        path.write_text(GOOD)
        path.chmod(0)
        with pytest.raises(ModelError) as e:
            load_models(path)
        assert str(e.value) == f"{path}: cannot read: Permission denied"
        return
    # root reads everything: the same load in a process of user nobody (setpriv), on a file
    # in a folder nobody may enter but not list (pytest's own tmp folders are root's alone)
    import tempfile

    from tests.other_user import AS_NOBODY, why_nobody_cannot

    if why_nobody_cannot():
        pytest.skip(f"root reads everything, and {why_nobody_cannot()}")
    code = ("import sys\nfrom thesis1.model import ModelError, load_models\n"
            "try:\n    load_models(sys.argv[1])\nexcept ModelError as e:\n    print(e)\n")
    with tempfile.TemporaryDirectory(prefix="thesis1-test-") as folder:
        os.chmod(folder, 0o711)
        path = os.path.join(folder, "secret.toml")
        with open(path, "w", encoding="utf-8") as f:
            f.write(GOOD)
        os.chmod(path, 0)
        res = subprocess.run(AS_NOBODY + [sys.executable, "-c", code, path], capture_output=True,
                             text=True, cwd=folder, timeout=120)
    if res.returncode != 0 and "setpriv" in res.stderr:
        pytest.skip(f"cannot drop privileges: {res.stderr.strip()}")
    assert res.returncode == 0, res.stderr
    assert res.stdout == f"{path}: cannot read: Permission denied\n"
