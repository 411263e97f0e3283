"""The FREQ keys of a models file: ``freq = { from, to, points }`` and a rotor's
``unbalance = { mass_eccentricity, speeds = { from, to, points } }`` — read, written back by
``Model.to_dict`` / ``with_values``, and bad values refused with one line naming the file, the
model and the field (exit 2, nothing run)."""

from __future__ import annotations

import subprocess
import sys

import pytest

from thesis1.model import ModelError, parse_models

from tests.thesis_data import MODEL_III_ROTOR_TOML, system_toml

POLES = 'poles = [-2, -3, -4, -5]\n'


def rotor_text(extra: str) -> str:
    return f'[[model]]\nname = "III"\n{MODEL_III_ROTOR_TOML}{POLES}{extra}\n'


def test_keys_are_read_and_written_back():
    m = parse_models(rotor_text('freq = { from = 1, to = 1e4, points = 300 }\n'
                                'unbalance = { mass_eccentricity = 1e-5, speeds = '
                                '{ from = 10, to = 1000, points = 50 } }'), "m.toml")[0]
    assert (m.freq.start, m.freq.stop, m.freq.points) == (1.0, 1e4, 300)
    assert m.unbalance.mass_eccentricity == 1e-5
    assert (m.unbalance.speeds.start, m.unbalance.speeds.stop, m.unbalance.speeds.points) == \
        (10.0, 1000.0, 50)
    d = m.to_dict()
    assert d["freq"] == {"from": 1.0, "to": 1e4, "points": 300}
    assert d["unbalance"] == {"mass_eccentricity": 1e-5,
                              "speeds": {"from": 10.0, "to": 1000.0, "points": 50}}
    again = m.with_values(unbalance={"mass_eccentricity": 2e-5})
    assert again.unbalance.mass_eccentricity == 2e-5 and again.unbalance.speeds is None
    assert again.freq == m.freq
    assert m.with_values(freq=None).freq is None


@pytest.mark.parametrize("extra, message", [
    ('freq = { from = 10, to = 1, points = 100 }',
     "t.toml: model 'III': freq.to: must be greater than from = 10, got 1"),
    ('freq = { from = 0, to = 10, points = 100 }',
     "t.toml: model 'III': freq.from: must be positive, got 0"),
    ('freq = { from = 1, to = 10, points = 1 }',
     "t.toml: model 'III': freq.points: expected a whole number from 2 to 100000, got 1"),
    ('freq = { from = 1, to = 10, points = 2.5 }',
     "t.toml: model 'III': freq.points: expected a whole number from 2 to 100000, got 2.5"),
    ('freq = { from = 1, to = 10 }',
     "t.toml: model 'III': freq.points: missing (a grid needs from, to and points)"),
    ('freq = { from = 1, to = 10, point = 5 }',
     "t.toml: model 'III': freq.point: unknown key (did you mean 'points'?)"),
    ('freq = [1, 10, 100]', "t.toml: model 'III': freq: expected a table, got a list"),
    ('unbalance = { mass_eccentricity = -1e-5 }',
     "t.toml: model 'III': unbalance.mass_eccentricity: must be positive, got -1e-05"),
    ('unbalance = { mass_eccentricity = "1e-5" }',
     "t.toml: model 'III': unbalance.mass_eccentricity: expected a number, got the string "
     "'1e-5'"),
    ('unbalance = { speeds = { from = 1, to = 10, points = 5 } }',
     "t.toml: model 'III': unbalance.mass_eccentricity: missing (the unbalance m·e in kg·m)"),
    ('unbalance = { mass_eccentricity = 1e-5, speed = { from = 1, to = 10, points = 5 } }',
     "t.toml: model 'III': unbalance.speed: unknown key (did you mean 'speeds'?)"),
    ('unbalance = { mass_eccentricity = 1e-5, speeds = { from = 1, to = 10, points = 0 } }',
     "t.toml: model 'III': unbalance.speeds.points: expected a whole number from 2 to "
     "100000, got 0"),
])
def test_bad_values_name_file_model_and_field(extra, message):
    with pytest.raises(ModelError) as e:
        parse_models(rotor_text(extra), "t.toml")
    assert str(e.value) == message


def test_unbalance_needs_a_rotor():
    text = system_toml([[0, 1], [-1, -1]], [[0], [1]], [-1, -2]) + \
        "unbalance = { mass_eccentricity = 1e-5 }\n"
    with pytest.raises(ModelError) as e:
        parse_models(text, "t.toml")
    assert str(e.value) == ("t.toml: model 's': unbalance: a mass unbalance needs a rotor "
                            "(land_length …): a general system has no rotating mass")


def test_batch_refuses_with_exit_2_and_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(rotor_text('freq = { from = 10, to = 1, points = 100 }'), encoding="utf-8")
    out = tmp_path / "out"
    p = subprocess.run([sys.executable, "-m", "thesis1.cli", "run", str(bad), "--out",
                        str(out)], capture_output=True, text=True)
    assert p.returncode == 2
    assert p.stdout == ""
    assert p.stderr == (f"thesis1: {bad}: model 'III': freq.to: must be greater than "
                        f"from = 10, got 1\n")
    assert not out.exists()
