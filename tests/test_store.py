"""thesis1.store: models written back into their TOML file with tomlkit, comments kept,
loading back to the same parameters."""

from __future__ import annotations

import shutil

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from thesis1.models import ModelError, load_models, parse_models
from thesis1.store import new_document, save_models, updated_text

from conftest import MODELS_TOML

TEXT = MODELS_TOML.read_text(encoding="utf-8")


def _by_name(models):
    return {m.name: m for m in models}


def _diff(old: str, new: str) -> list[tuple[str, str]]:
    a, b = old.splitlines(), new.splitlines()
    assert len(a) == len(b)
    return [(x, y) for x, y in zip(a, b) if x != y]


def test_unedited_models_leave_the_file_as_it_was(models):
    assert updated_text(TEXT, list(models.values())) == TEXT


def test_an_edit_changes_one_line_and_keeps_its_comment_column(models):
    m = models["I"].with_values(clearance=0.0004)
    out = updated_text(TEXT, [m])
    assert _diff(TEXT, out) == [("clearance = 0.000126         # 3, m",
                                 "clearance = 0.0004           # 3, m")]
    assert _by_name(parse_models(out))["I"] == m


def test_a_longer_value_pushes_the_comment_but_keeps_it(models):
    m = models["I"].with_values(clearance=0.000123456789012)
    (old, new), = _diff(TEXT, updated_text(TEXT, [m]))
    assert new == "clearance = 0.000123456789012 # 3, m"


def test_switches_and_poles_are_updated_in_place(models):
    sets = [["-2+1j", "-2-1j", -1.25, -1.5], [-2, -3, -4, -5]]
    m = models["I"].with_values(pole_sets=sets, numerical_output=False)
    out = updated_text(TEXT, [m])
    assert _diff(TEXT, out) == [
        ('pole_sets = [["-1+0.5j", "-1-0.5j", -1.25, -1.5], [-2, -3, -4, -5]]   # 9–12, §4.1.1',
         'pole_sets = [["-2+1j", "-2-1j", -1.25, -1.5], [-2, -3, -4, -5]]   # 9–12, §4.1.1'),
        ("numerical_output = true      # 13", "numerical_output = false     # 13"),
    ]
    assert _by_name(parse_models(out))["I"].pole_sets[0] == (complex(-2, 1), complex(-2, -1),
                                                             -1.25, -1.5)


def test_a_single_set_keeps_the_key_the_file_used(models):
    text = TEXT.replace('pole_sets = [["-1+0.5j", "-1-0.5j", -1.25, -1.5], [-2, -3, -4, -5]]\n'
                        'numerical_output = true\ngraphical_output = true\n'
                        'plotter_output = false\n\n[[model]]\nname = "IV"',
                        'pole_sets = [[-2, -3, -4, -5]]\nnumerical_output = true\n'
                        'graphical_output = true\nplotter_output = false\n\n[[model]]\n'
                        'name = "IV"', 1)
    assert text != TEXT
    m3 = _by_name(parse_models(text))["III"]
    edited = m3.with_values(pole_sets=[[-2, -3, -4, -6]])
    (old, new), = _diff(text, updated_text(text, [edited]))
    assert (old, new) == ("pole_sets = [[-2, -3, -4, -5]]", "pole_sets = [[-2, -3, -4, -6.0]]")


def test_a_general_system_keeps_its_inline_tables(models):
    m = models["double-integrator"].with_values(A=[[0, 1], [-1, 0]])
    out = updated_text(TEXT, [m])
    assert _diff(TEXT, out) == [("A = [[0, 1], [0, 0]]", "A = [[0, 1], [-1.0, 0]]")]
    assert "run2 = { dt = 0.05, steps = 140, reference = 1.0 }    # the lecture's tf = 7 s" in out
    assert _by_name(parse_models(out))["double-integrator"] == m


@settings(max_examples=25, deadline=None)
@given(clearance=st.floats(1e-6, 1e-2), mass=st.floats(0.1, 1e3),
       eccentricity=st.floats(0.0, 0.95), real=st.floats(-50.0, -0.01),
       imag=st.floats(0.01, 50.0))
def test_whatever_is_written_loads_back_to_the_same_parameters(models, clearance, mass,
                                                               eccentricity, real, imag):
    pair = [f"{real!r}{imag:+.17g}j", f"{real!r}{-imag:+.17g}j"]
    m = models["III"].with_values(clearance=clearance, mass=mass, eccentricity=eccentricity,
                                  pole_sets=[pair + [-1.25, -1.5], [-2, -3, -4, -5]])
    out = updated_text(TEXT, [m])
    back = _by_name(parse_models(out))
    assert back["III"] == m
    assert back["I"] == models["I"] and back["two-disk"] == models["two-disk"]
    # comments and the other models are untouched
    assert [ln for ln in out.splitlines() if ln.startswith("#")] == \
        [ln for ln in TEXT.splitlines() if ln.startswith("#")]


def test_save_writes_the_file_atomically(tmp_path, models):
    src = tmp_path / "models.toml"
    shutil.copy(MODELS_TOML, src)
    m = models["IV"].with_values(viscosity=0.2)
    assert save_models(src, [m]) == src
    assert _by_name(load_models(src))["IV"].rotor.viscosity == 0.2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["models.toml"]   # no temp files


def test_save_to_another_file_leaves_the_source(tmp_path, models):
    src = tmp_path / "models.toml"
    shutil.copy(MODELS_TOML, src)
    m = models["II"].with_values(radius=0.1)
    target = tmp_path / "copy.toml"
    save_models(src, [m], target)
    assert src.read_text() == TEXT
    assert _by_name(load_models(target))["II"] == m
    assert target.read_text().startswith("# thesis1 models: the four rotors of Table 4.1.1")


def test_a_model_not_in_the_file_is_appended(models, tmp_path):
    m = models["III"].with_values(clearance=0.0004)
    m = type(m)(**{**m.__dict__, "name": "III-b"})
    out = updated_text(TEXT, [m])
    assert out.startswith(TEXT.rstrip("\n"))
    assert _by_name(parse_models(out))["III-b"] == m


def test_a_fresh_document_round_trips(models):
    out = new_document(list(models.values()))
    assert _by_name(parse_models(out)) == models


def test_a_broken_source_is_an_error_naming_the_file_and_nothing_is_written(tmp_path, models):
    src = tmp_path / "broken.toml"
    src.write_text("[[model]\nname = 1\n")
    target = tmp_path / "out.toml"
    with pytest.raises(ModelError) as e:
        save_models(src, [models["III"]], target)
    assert str(e.value).startswith(f"{target}: TOML syntax error: ")
    assert not target.exists()


def test_a_directory_is_refused(tmp_path, models):
    src = tmp_path / "models.toml"
    shutil.copy(MODELS_TOML, src)
    with pytest.raises(ModelError) as e:
        save_models(src, [models["III"]], tmp_path)
    assert str(e.value) == f"{tmp_path}: is a directory, not a models file"
