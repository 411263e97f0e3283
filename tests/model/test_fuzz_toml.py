"""Property-based bad input: random TOML documents and random parameter values.

Whatever the file holds, thesis1 either runs it (every stage result, the text listing and the
JSON document are produced; a run may fail COE's check or stop at a stage, with a message) or
refuses it with its own :class:`ModelError` — one line naming the file — and exit status 2.
Nothing else may escape: no other exception, no traceback, no multi-line error.
"""

from __future__ import annotations

import json
import tomllib

import pytest
import tomlkit
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from tests.thesis_data import MODEL_III_ROTOR_TOML

from thesis1.cli import main
from thesis1.model import ModelError, parse_models
from thesis1.present.findings import stopped_text
from thesis1.present.json import dumps, json_document
from thesis1.present.text import text_report
from thesis1.stages import run_all

SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])

MODEL_III = ('[[model]]\nname = "III"\n' + MODEL_III_ROTOR_TOML
             + 'pole_sets = [["-1+0.5j", "-1-0.5j", -1.25, -1.5], [-2, -3, -4, -5]]\n'
               'graphical_output = false\nrun2 = { steps = 200 }\n')

#: INTER parameters 1–8 of Model III (the angle unit is drawn separately).
ROTOR = {k: v for k, v in tomllib.loads(MODEL_III_ROTOR_TOML).items() if k != "angle_unit"}

KEYS = sorted(set(ROTOR) | {"name", "description", "poles", "pole_sets", "A", "B", "C",
                            "selection", "method", "numerical_output", "graphical_output",
                            "plotter_output", "run1", "run2", "direct", "angle_unit", "film",
                            "dt", "steps", "x0", "reference", "q", "objective", "viscosty",
                            "desired_form", "specs", "observer", "observer_poles", "overshoot",
                            "settling_time", "zeta", "wn", "rise_time", "far", "speed"})


def exercise(text: str) -> None:
    """Parse, run and present ``text``; only ModelError may come out."""
    try:
        models = parse_models(text, "fuzz.toml")
    except ModelError as e:
        message = str(e)
        assert message.startswith("fuzz.toml")
        assert "\n" not in message and "Traceback" not in message
        return
    runs = run_all(models)
    for r in runs:
        assert r.error is None or ("\n" not in stopped_text(r.error) and stopped_text(r.error))
    text_report(runs, plots=False)
    json.loads(dumps(json_document(runs, "fuzz.toml")))


# --- random documents ----------------------------------------------------------------------

@SETTINGS
@given(st.text(max_size=200))
def test_random_text(text):
    exercise(text)


@st.composite
def mutated(draw):
    """Model III's file with a few characters deleted, inserted or replaced."""
    text = MODEL_III
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(text)))
        op = draw(st.sampled_from(["delete", "insert", "replace", "duplicate-line"]))
        c = draw(st.sampled_from(list('[]{}"=,.-+e0123456789 \n#jinfa') + ["nan", "inf"]))
        if op == "delete":
            text = text[:i] + text[i + 1:]
        elif op == "insert":
            text = text[:i] + c + text[i:]
        elif op == "replace":
            text = text[:i] + c + text[i + 1:]
        else:
            lines = text.splitlines(keepends=True)
            k = i % len(lines)
            text = "".join(lines[:k + 1] + lines[k:])
    return text


@SETTINGS
@given(mutated())
def test_mutated_model_file(text):
    exercise(text)


scalars = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-10 ** 30, max_value=10 ** 30),
    st.booleans(),
    st.text(max_size=8),
    st.sampled_from(["-1+0.5j", "-1-0.5j", "rad", "deg", "rows", "columns", "robust", "pi",
                     "blocks", "companion"]),
)
values = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=5), st.dictionaries(st.sampled_from(KEYS), inner, max_size=4)),
    max_leaves=20)


@SETTINGS
@given(st.lists(st.dictionaries(st.sampled_from(KEYS), values, max_size=10), max_size=3))
def test_random_model_tables(tables):
    exercise(tomlkit.dumps({"model": tables}))


# --- random parameter values in an otherwise good model ------------------------------------

numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=1e-320, max_value=1e300),
    st.floats(min_value=-2.0, max_value=2.0),
    st.sampled_from([0.0, -0.0, 1.0, 0.999999999999, 1e-12, 1e12, 5e-324, 1.7e308]),
    st.integers(min_value=-10 ** 6, max_value=10 ** 6),
)


@SETTINGS
@given(st.dictionaries(st.sampled_from(sorted(ROTOR)), numbers, min_size=1, max_size=4),
       st.sampled_from([["-1+0.5j", "-1-0.5j", -1.25, -1.5], [-2, -3, -4, -5], [0, 0, 0, 0],
                        [-1e-9, -1e9, "-1+1e6j", "-1-1e6j"]]),
       st.sampled_from(["rad", "deg"]), st.sampled_from(["pi", "2pi"]))
def test_random_rotor_parameters(changes, poles, unit, film):
    table = {"name": "R", **ROTOR, **changes, "angle_unit": unit, "film": film, "poles": poles,
             "graphical_output": False}
    exercise(tomlkit.dumps({"model": [table]}))


@st.composite
def systems(draw):
    n = draw(st.integers(1, 5))
    m = draw(st.integers(1, 3))
    entry = st.one_of(st.floats(-10, 10), st.sampled_from([0.0, 1.0, -1.0, 1e-9, 1e9, 1e150]))
    A = draw(st.lists(st.lists(entry, min_size=n, max_size=n), min_size=n, max_size=n))
    B = draw(st.lists(st.lists(entry, min_size=m, max_size=m), min_size=n, max_size=n))
    real = draw(st.lists(st.floats(-20, 20), min_size=n, max_size=n))
    poles = [float(p) for p in real]
    if n >= 2 and draw(st.booleans()):
        poles[:2] = [f"{real[0]}+{abs(real[1]) + 0.5}j", f"{real[0]}-{abs(real[1]) + 0.5}j"]
    table = {"name": "S", "A": A, "B": B, "poles": poles, "graphical_output": False,
             "method": draw(st.sampled_from(["luenberger", "robust", "modal", "direct"])),
             "selection": draw(st.sampled_from(["rows", "columns"]))}
    if draw(st.booleans()):
        table["C"] = [[1.0] + [0.0] * (n - 1)]
        table["run2"] = {"reference": 1.0, "steps": 50}
        if draw(st.booleans()):
            table["observer"] = {"speed": draw(st.sampled_from([0.5, 2.0, 5.0, 1e6]))}
        elif draw(st.booleans()):
            table["observer_poles"] = [-float(k + 3) for k in range(n)]
    if n >= 2 and draw(st.booleans()):
        del table["poles"]
        table["specs"] = draw(st.sampled_from([
            {"overshoot": 0.1, "settling_time": 4.0}, {"zeta": 0.7, "wn": 2.0, "far": 1.5},
            {"overshoot": 1e-12, "rise_time": 1e-6}, {"zeta": 0.999999, "settling_time": 1e9}]))
    table["desired_form"] = draw(st.sampled_from(["companion", "blocks"]))
    return table


@SETTINGS
@given(systems())
def test_random_systems(table):
    exercise(tomlkit.dumps({"model": [table]}))


# --- through the command line: exit status and stderr ---------------------------------------

@settings(max_examples=25, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutated())
def test_command_line_on_mutated_files(tmp_path_factory, capsys, text):
    folder = tmp_path_factory.mktemp("fuzz")
    path = folder / "m.toml"
    path.write_text(text, encoding="utf-8")
    out = folder / "out"
    rc = main(["run", str(path), "--format", "json", "--out", str(out)])
    captured = capsys.readouterr()
    assert rc in (0, 1, 2)
    assert "Traceback" not in captured.err
    if rc == 2:
        assert captured.err.startswith(f"thesis1: {path}") and captured.err.count("\n") == 1
        assert captured.out == "" and not out.exists()
    else:
        json.loads(captured.out)
        assert (out / (out / "latest").read_text().strip() / "thesis1-results.json").is_file()


# (the JSON writer's own properties: tests/present/test_json_writer.py)


@pytest.mark.parametrize("text", ["", "[[model]]", "model = 1", "[model]\nname = 'x'",
                                  "[[model]]\nname = 'x'\nA = [[1e400]]"])
def test_small_documents(text):
    exercise(text)


# --- random bytes: encodings and byte-order marks -------------------------------------------

@SETTINGS
@given(st.sampled_from([b"", b"\xef\xbb\xbf", b"\xff\xfe", b"\xfe\xff"]),
       st.one_of(st.binary(max_size=64), st.sampled_from([MODEL_III.encode("utf-8"),
                                                          MODEL_III.encode("utf-16-le"),
                                                          MODEL_III.encode("utf-16-be")])),
       st.sampled_from(["\n", "\r\n", "\r"]))
def test_random_bytes_and_byte_order_marks(tmp_path_factory, bom, body, newline):
    from thesis1.model import load_models

    path = tmp_path_factory.mktemp("bytes") / "m.toml"
    path.write_bytes(bom + body.replace(b"\n", newline.encode()))
    try:
        load_models(path)
    except ModelError as e:
        message = str(e)
        assert message.startswith(str(path)) and "\n" not in message
