"""thesis1.model.store: models written back into their TOML file with tomlkit, comments kept,
loading back to the same parameters."""

from __future__ import annotations

import shutil

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from thesis1.model import ModelError, load_models, parse_models
from thesis1.model.store import new_document, save_models, updated_text

from tests.thesis_data import MODELS_TOML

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
    # the file named is the one with the syntax error: the source (the target is not written)
    assert str(e.value) == (f"{src}: TOML syntax error: Unexpected character: '\\n' at "
                            f"line 1 col 8; nothing was written")
    assert not target.exists()


def test_a_directory_is_refused(tmp_path, models):
    src = tmp_path / "models.toml"
    shutil.copy(MODELS_TOML, src)
    with pytest.raises(ModelError) as e:
        save_models(src, [models["III"]], tmp_path)
    assert str(e.value) == f"{tmp_path}: is a directory, not a models file"


# --- saving keeps what was written: mode, numbers, order, spelling, layout -----------------

USER_FILE = """\
# my models
[[model]]
name = "s"          # the system
A = [[0, 1], [0, 0]]
B = [[0], [1]]
C = [[1, 0]]
poles = [-3, "-1 - 2i", "-1+2i", -2]   # my order
numerical_output = 6
method = "robust"   # try it
run2 = { dt = 1e-3, steps = 100 }   # short
direct = { objective = "norm", q = [1] }
"""
USER_FILE = USER_FILE.replace("A = [[0, 1], [0, 0]]", "A = [[0, 1, 0, 0], [0, 0, 1, 0], "
                              "[0, 0, 0, 1], [0, 0, 0, 0]]").replace(
    "B = [[0], [1]]", "B = [[0], [0], [0], [1]]").replace("C = [[1, 0]]", "C = [[1, 0, 0, 0]]")


@pytest.mark.parametrize("mode", [0o644, 0o600, 0o640])
def test_a_saved_file_keeps_its_own_mode(tmp_path, models, mode):
    import os
    import stat

    src = tmp_path / "models.toml"
    shutil.copy(MODELS_TOML, src)
    src.chmod(mode)
    save_models(src, [models["IV"].with_values(viscosity=0.2)])
    assert stat.S_IMODE(os.stat(src).st_mode) == mode
    assert _by_name(load_models(src))["IV"].rotor.viscosity == 0.2


@pytest.mark.parametrize("umask,mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_a_new_file_gets_what_open_would_give_under_the_umask(tmp_path, models, umask, mode):
    import os
    import stat

    old = os.umask(umask)
    try:
        fresh = save_models(None, [models["III"]], tmp_path / "fresh.toml")
        copy = save_models(MODELS_TOML, [models["III"]], tmp_path / "copy.toml")
        with open(tmp_path / "by-open.txt", "w"):
            pass
    finally:
        os.umask(old)
    by_open = stat.S_IMODE(os.stat(tmp_path / "by-open.txt").st_mode)
    assert by_open == mode
    assert stat.S_IMODE(os.stat(fresh).st_mode) == mode
    assert stat.S_IMODE(os.stat(copy).st_mode) == mode


def test_a_symbolic_link_stays_a_link_and_its_target_is_saved(tmp_path, models):
    real = tmp_path / "real.toml"
    shutil.copy(MODELS_TOML, real)
    link = tmp_path / "link.toml"
    link.symlink_to(real)
    save_models(link, [models["IV"].with_values(mass=30.0)])
    assert link.is_symlink()
    assert _by_name(load_models(real))["IV"].rotor.mass == 30.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.toml", "real.toml"]


def test_new_numbers_are_written_in_their_shortest_form(models):
    m = models["III"].with_values(pole_sets=[["-1.1+0.5j", "-1.1-0.5j", -1.1, -1.5],
                                             [-2, -3, -4, -5]], clearance=0.1 + 0.2)
    out = updated_text(TEXT, [m])
    assert 'pole_sets = [["-1.1+0.5j", "-1.1-0.5j", -1.1, -1.5], [-2, -3, -4, -5]]' in out
    assert "clearance = 0.30000000000000004\n" in out       # repr: the shortest that reads back
    assert "1.1000000000000001" not in out
    assert _by_name(parse_models(out))["III"] == m


def test_unchanged_values_keep_their_spelling_order_and_comments():
    m = parse_models(USER_FILE)[0]
    assert m.pole_sets == ((-3, complex(-1, -2), complex(-1, 2), -2),)
    assert (m.numerical_output, m.run2.dt) == (True, 1e-3)
    out = updated_text(USER_FILE, [m.with_values(plotter_output=True)])
    assert out == USER_FILE + "plotter_output = true\n"
    # one pole changed: the others keep their text and their place
    edited = m.with_values(poles=[-3, "-1-2j", "-1+2j", -2.5])
    out = updated_text(USER_FILE, [edited])
    assert _diff(USER_FILE, out) == [('poles = [-3, "-1 - 2i", "-1+2i", -2]   # my order',
                                      'poles = [-3, "-1 - 2i", "-1+2i", -2.5]   # my order')]
    assert parse_models(out)[0].pole_sets == ((-3, complex(-1, -2), complex(-1, 2), -2.5),)


def test_a_key_set_back_to_its_default_is_written_as_the_default():
    m = parse_models(USER_FILE)[0]
    out = updated_text(USER_FILE, [m.with_values(method="luenberger")])
    assert _diff(USER_FILE, out) == [('method = "robust"   # try it',
                                      'method = "luenberger" # try it')]
    assert parse_models(out)[0].method == "luenberger"


def test_inline_tables_lose_or_gain_a_key_tidily():
    m = parse_models(USER_FILE)[0]
    out = updated_text(USER_FILE, [m.with_values(run2={"dt": 1e-3})])
    assert _diff(USER_FILE, out) == [("run2 = { dt = 1e-3, steps = 100 }   # short",
                                      "run2 = { dt = 1e-3 }                # short")]
    out = updated_text(USER_FILE, [m.with_values(run2={"dt": 1e-3, "steps": 100,
                                                       "x0": [1, 0, 0, 0]})])
    assert _diff(USER_FILE, out) == [
        ("run2 = { dt = 1e-3, steps = 100 }   # short",
         "run2 = { dt = 1e-3, steps = 100, x0 = [1.0, 0.0, 0.0, 0.0] } # short")]


def test_specs_are_saved_as_specs_in_the_place_of_the_poles(tmp_path):
    m = parse_models(USER_FILE)[0]
    s = m.with_values(specs={"overshoot": 0.1, "settling_time": 4.0})
    out = updated_text(USER_FILE, [s])
    assert _diff(USER_FILE, out) == [
        ('poles = [-3, "-1 - 2i", "-1+2i", -2]   # my order',
         "specs = { overshoot = 0.1, settling_time = 4.0 } # my order")]
    back = parse_models(out)[0]
    assert back == s and back.specs == s.specs
    assert back.pole_sets[0][:2] == pytest.approx([complex(-1, 1.3643763538418412),
                                                   complex(-1, -1.3643763538418412)])
    # and a fresh file holds the specs, not the poles they give
    fresh = save_models(None, [s], tmp_path / "fresh.toml").read_text()
    assert "specs = { overshoot = 0.1, settling_time = 4.0 }" in fresh and "poles" not in fresh
    assert parse_models(fresh)[0] == s


def test_the_observer_is_saved_and_swapped_in_place():
    m = parse_models(USER_FILE)[0].with_values(observer={"speed": 5})
    out = updated_text(USER_FILE, [m])
    assert out == USER_FILE + "observer = { speed = 5.0 }\n"
    swapped = parse_models(out)[0].with_values(observer_poles=[-5, -6, -7, -8])
    out2 = updated_text(out, [swapped])
    assert _diff(out, out2) == [("observer = { speed = 5.0 }",
                                 "observer_poles = [-5.0, -6.0, -7.0, -8.0]")]
    assert parse_models(out2)[0] == swapped


def test_windows_line_endings_and_a_bom_are_kept(tmp_path):
    src = tmp_path / "win.toml"
    src.write_bytes(b"\xef\xbb\xbf" + USER_FILE.replace("\n", "\r\n").encode())
    m = load_models(src)[0]
    save_models(src, [m.with_values(method="modal")])
    data = src.read_bytes()
    assert data.startswith(b"\xef\xbb\xbf") and data.count(b"\r\n") == USER_FILE.count("\n")
    assert b"\n" not in data.replace(b"\r\n", b"")
    assert load_models(src)[0].method == "modal"


def test_a_source_that_is_not_a_regular_file_is_refused(tmp_path, models):
    import os

    if not hasattr(os, "mkfifo"):
        pytest.skip("no FIFOs here")
    fifo = tmp_path / "models.toml"
    os.mkfifo(fifo)
    with pytest.raises(ModelError) as e:
        save_models(fifo, [models["III"]])
    assert str(e.value) == (f"{fifo}: is not a regular file: it is a named pipe (FIFO); "
                            f"nothing was read")


@settings(max_examples=25, deadline=None)
@given(zeta=st.floats(0.05, 0.95), wn=st.floats(0.1, 50.0), speed=st.floats(1.5, 20.0),
       form=st.sampled_from(["companion", "blocks"]), far=st.floats(1.5, 20.0))
def test_new_keys_round_trip_through_the_file(zeta, wn, speed, form, far):
    m = parse_models(USER_FILE)[0].with_values(
        specs={"zeta": zeta, "wn": wn, "far": far}, observer={"speed": speed},
        desired_form=form)
    out = updated_text(USER_FILE, [m])
    back = parse_models(out)[0]
    assert back == m
    assert back.pole_sets == m.pole_sets and back.observer_speed == speed
    assert [ln for ln in out.splitlines() if "#" in ln][:2] == ["# my models",
                                                                 'name = "s"          # the system']
