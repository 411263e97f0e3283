"""The model-loading messages: one clear line for each problem, naming the file, the model and the
field, word for word; exit 2 in batch mode with that line alone on stderr.

Encodings other than UTF-8 are named (UTF-32, UTF-16, with or without a byte-order mark) and
bytes that are not UTF-8 (Latin-1) are pointed at by line and column; integers beyond the doubles
are out of range; long values are shortened; a misspelt key gets "did you mean"; control
characters in a key or a name cannot forge a second line.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from thesis1.cli import main
from thesis1.model import (COMMON_KEYS, METHODS, ModelError, did_you_mean, load_models,
                           parse_models, select_models)
from thesis1.model.errors import SHORTEN_AT, SHORTEN_KEEP, describe, nearest, shorten
from thesis1.printable import printable

#: A valid general-system model, named with a non-ASCII letter (it tells the encodings apart).
GOOD = ('[[model]]\nname = "Caf\u00e9"\nA = [[0, 1], [-2, -3]]\nB = [[0], [1]]\n'
        'poles = [-1, -2]\n')


def refused(tmp_path: Path, capsys, data: bytes | str) -> str:
    """``thesis1 run FILE`` on ``data``: asserts exit 2, nothing on stdout, one line on stderr
    and no traceback; returns that line without the ``thesis1: FILE`` head."""
    path = tmp_path / "m.toml"
    if isinstance(data, str):
        data = data.encode("utf-8")
    path.write_bytes(data)
    try:
        rc = main(["run", str(path)])
    except SystemExit as e:
        rc = e.code
    out, err = capsys.readouterr()
    assert (rc, out) == (2, "")
    assert "Traceback" not in err and err.count("\n") == 1 and err.endswith("\n")
    head = f"thesis1: {path}"
    assert err.startswith(head)
    return err[len(head):-1]


# --- encodings ------------------------------------------------------------------------------

@pytest.mark.parametrize("encoding,bom", [
    ("utf-32", "BOM as Python writes it"), ("utf-32-le", "\ufeff"), ("utf-32-be", "\ufeff"),
    ("utf-32-le", ""), ("utf-32-be", "")])
def test_utf32_is_named(tmp_path, capsys, encoding, bom):
    text = GOOD if bom.startswith("BOM") else bom + GOOD
    assert refused(tmp_path, capsys, text.encode(encoding)) == (
        ": UTF-32 is not supported; save the file as UTF-8")


@pytest.mark.parametrize("encoding,bom", [
    ("utf-16", "BOM as Python writes it"), ("utf-16-le", "\ufeff"), ("utf-16-be", "\ufeff"),
    ("utf-16-le", ""), ("utf-16-be", "")])
def test_utf16_is_named(tmp_path, capsys, encoding, bom):
    text = GOOD if bom.startswith("BOM") else bom + GOOD
    assert refused(tmp_path, capsys, text.encode(encoding)) == (
        ": UTF-16 is not supported; save the file as UTF-8")


def test_latin1_is_pointed_at_by_line_and_column(tmp_path, capsys):
    # line 2 is 'name = "Café"': the é is the 12th character, one byte 0xe9 in Latin-1
    assert refused(tmp_path, capsys, GOOD.encode("latin-1")) == (
        ":2: byte 0xe9 at column 12 is not UTF-8 (perhaps Latin-1 or Windows-1252); save the "
        "file as UTF-8")


def test_the_column_counts_characters_not_bytes(tmp_path, capsys):
    # 'description = "ü → é"' in UTF-8, then a Latin-1 é: the bad byte is character 20
    line = 'description = "\u00fc \u2192 '.encode("utf-8") + b"\xe9\"\n"
    data = GOOD.encode("utf-8") + line
    assert refused(tmp_path, capsys, data) == (
        ":6: byte 0xe9 at column 20 is not UTF-8 (perhaps Latin-1 or Windows-1252); save the "
        "file as UTF-8")


def test_bytes_that_are_no_8_bit_text_get_no_guess(tmp_path, capsys):
    # two bytes beyond ASCII in a row after a UTF-16 mark: not Latin-1 text, nor UTF-16
    assert refused(tmp_path, capsys, b"\xff\xfe[[model]]\n") == (
        ":1: byte 0xff at column 1 is not UTF-8; save the file as UTF-8")


def test_utf8_with_and_without_a_bom_reads(tmp_path):
    path = tmp_path / "m.toml"
    for data in (GOOD.encode("utf-8"), b"\xef\xbb\xbf" + GOOD.encode("utf-8")):
        path.write_bytes(data)
        assert [m.name for m in load_models(path)] == ["Caf\u00e9"]


# --- numbers out of range ---------------------------------------------------------------------

def test_an_integer_pole_beyond_the_doubles_is_out_of_range(tmp_path, capsys):
    text = GOOD.replace("poles = [-1, -2]", "poles = [-1, " + "9" * 400 + "]")
    assert refused(tmp_path, capsys, text) == (
        ": model 'Café': poles[1]: must be at most 1e+150 in magnitude, got an integer of 400 "
        "digits")


def test_a_pole_string_beyond_the_doubles_is_out_of_range():
    with pytest.raises(ModelError) as e:
        parse_models(GOOD.replace("poles = [-1, -2]", 'poles = [-1, "-1e400"]'))
    assert str(e.value) == ("model 'Café': poles[1]: must be at most 1e+150 in magnitude, got "
                            "'-1e400'")


def test_an_integer_of_more_digits_than_python_reads_is_out_of_range(tmp_path, capsys):
    # tomllib's int() refuses beyond 4300 digits with a ValueError (it was a traceback)
    text = GOOD.replace("poles = [-1, -2]", "poles = [-1, -" + "9" * 5000 + "]")
    assert refused(tmp_path, capsys, text) == (
        ":5: an integer of 5000 digits is out of range (a number must be at most 1e+150 in "
        "magnitude)")


def test_a_huge_integer_entry_of_a_matrix_is_out_of_range():
    with pytest.raises(ModelError) as e:
        parse_models(GOOD.replace("[-2, -3]]", "[-2, " + "7" * 320 + "]]"))
    assert str(e.value) == ("model 'Café': A[1][1]: must be at most 1e+150 in magnitude, got an "
                            "integer of 320 digits")


# --- long values ------------------------------------------------------------------------------

def test_a_long_value_is_shortened(tmp_path, capsys):
    text = GOOD + 'method = "' + "x" * 5000 + '"\n'
    line = refused(tmp_path, capsys, text)
    assert line == (": model 'Café': method: expected one of 'luenberger', 'ackermann', 'direct', "
                    "'modal', 'robust', 'output', 'lqr', got '" + "x" * 59 + "…")


def test_a_long_pole_string_is_shortened():
    with pytest.raises(ModelError) as e:
        parse_models(GOOD.replace("poles = [-1, -2]", 'poles = [-1, "' + "y" * 5000 + '"]'))
    assert str(e.value) == ("model 'Café': poles[1]: '" + "y" * 59 + "… is not a complex number "
                            "(write it like \"-1+0.5j\")")


def test_a_long_model_name_and_a_long_key_are_shortened():
    name = "n" * 600
    with pytest.raises(ModelError) as e:
        parse_models(GOOD.replace("Café", name) + "k" * 300 + " = 1\n")
    assert str(e.value) == f"model '{'n' * 59}…: {'k' * 60}…: unknown key"
    assert e.value.model == name                  # kept whole for a program


def test_a_long_string_where_a_number_goes_is_shortened():
    with pytest.raises(ModelError) as e:
        parse_models(GOOD.replace("[-2, -3]]", '[-2, "' + "z" * 200 + '"]]'))
    assert str(e.value) == f"model 'Café': A[1][1]: expected a number, got the string '{'z' * 59}…"


def test_shorten_and_describe():
    assert (SHORTEN_AT, SHORTEN_KEEP) == (80, 60)
    assert shorten("a" * 80) == "a" * 80
    assert shorten("a" * 81) == "a" * 60 + "…"
    assert describe("b" * 100) == "the string '" + "b" * 59 + "…"
    assert describe(10 ** 4400) == "an integer of 4401 digits"     # str() would refuse it
    assert describe(-10 ** 21) == "an integer of 22 digits"
    assert describe(10 ** 20) == "100000000000000000000"


def test_select_models_lists_ten_names_and_how_many_more():
    models = parse_models("".join(GOOD.replace("Café", f"model-{i:03d}") for i in range(40)))
    with pytest.raises(ModelError) as e:
        select_models(models, ["model-039x"], path="m.toml")
    listing = ", ".join(f"model-{i:03d}" for i in range(10))
    assert str(e.value) == (f"m.toml: --model: no model named 'model-039x' (models: "
                            f"{listing}, … (30 more)) (did you mean 'model-039'?)")


# --- unknown keys: did you mean --------------------------------------------------------------

def test_a_misspelt_name_is_named_with_the_suggestion(tmp_path, capsys):
    text = GOOD.replace('name = "Café"', 'nmae = "Café"')
    assert refused(tmp_path, capsys, text) == (
        ": model #1: nmae: unknown key (did you mean 'name'?)")


def test_a_missing_name_without_a_misspelling_says_missing():
    with pytest.raises(ModelError) as e:
        parse_models(GOOD.replace('name = "Café"\n', ""))
    assert str(e.value) == "model #1: name: missing (every model needs a name)"


@pytest.mark.parametrize("key,suggestion", [("descripton", "description"), ("Poles", "poles"),
                                            ("desired-form", "desired_form"),
                                            ("methd", "method")])
def test_unknown_keys_get_the_nearest_key_of_the_schema(key, suggestion):
    assert suggestion in COMMON_KEYS
    with pytest.raises(ModelError) as e:
        parse_models(GOOD + f'{key} = "x"\n')
    assert str(e.value) == f"model 'Café': {key}: unknown key (did you mean '{suggestion}'?)"


def test_did_you_mean_is_reusable_for_the_command_line():
    assert did_you_mean("ROBUST", METHODS) == " (did you mean 'robust'?)"
    assert did_you_mean("Luenburger", METHODS) == " (did you mean 'luenberger'?)"
    assert did_you_mean("zzz", METHODS) == ""
    assert nearest("ACKERMAN", METHODS) == "ackermann"
    assert nearest("xyz", METHODS) is None


# --- control characters: one line stays one line ----------------------------------------------

def test_a_key_cannot_forge_a_second_line(tmp_path, capsys):
    text = GOOD + '"k\\nthesis1: forged line" = 1\n'
    assert refused(tmp_path, capsys, text) == (
        ": model 'Café': k\\nthesis1: forged line: unknown key")


def test_a_long_top_level_key_is_shortened():
    with pytest.raises(ModelError) as e:
        parse_models("k" * 100 + " = 1\n" + GOOD, path="m.toml")
    assert str(e.value) == f"m.toml: {'k' * 60}…: unknown top-level key (models go in [[model]] tables)"


def test_an_escape_sequence_in_a_top_level_key_is_escaped():
    with pytest.raises(ModelError) as e:
        parse_models('"evil\\u001b]0;pwned\\u0007" = 1\n' + GOOD, path="m.toml")
    assert str(e.value) == ("m.toml: evil\\x1b]0;pwned\\x07: unknown top-level key (models go in "
                            "[[model]] tables)")


def test_a_model_name_with_control_characters_is_escaped():
    with pytest.raises(ModelError) as e:
        parse_models(GOOD.replace("Café", "a\\u009bb\\u202ec") + "method = 1\n")
    message = str(e.value)
    assert message == ("model 'a\\x9bb\\u202ec': method: expected one of 'luenberger', "
                       "'ackermann', 'direct', 'modal', 'robust', 'output', 'lqr', got 1")
    assert message.isprintable()


def test_every_part_of_a_model_error_is_escaped():
    e = ModelError("bad\nvalue\x1b[2J", path="dir\n/m.toml", model="#1", field="a\rb")
    assert str(e) == "dir\\n/m.toml: model #1: a\\rb: bad\\nvalue\\x1b[2J"
    assert e.message == "bad\\nvalue\\x1b[2J"


@settings(max_examples=200, deadline=None)
@given(key=st.text(min_size=1, max_size=200), name=st.text(min_size=1, max_size=200))
def test_any_key_or_name_gives_one_printable_line(key, name):
    """Whatever characters a key or a name holds, the message is one printable line, and
    neither is echoed beyond :data:`SHORTEN_AT` characters."""
    from thesis1.model import build_model

    raw = {"name": name, "A": [[0, 1], [-2, -3]], "B": [[0], [1]], "poles": [-1, -2],
           "method": "none"}
    if key not in raw:
        raw[key] = 1
    with pytest.raises(ModelError) as e:
        build_model(raw, 0)
    message = str(e.value)
    assert "\n" not in message and "\r" not in message
    assert printable(message) == message          # nothing left that drives a terminal
    assert len(message) < 2 * SHORTEN_AT + 200


def test_a_real_process_prints_one_line(tmp_path):
    """The real command line: exit 2, one line on stderr, stdout empty."""
    path = tmp_path / "m.toml"
    path.write_text(GOOD + '"k\\nthesis1: forged line" = 1\n', encoding="utf-8")
    thesis1 = Path(sys.executable).with_name("thesis1")       # the console script beside python
    proc = subprocess.run([str(thesis1), "run", str(path)],
                          capture_output=True, text=True, timeout=120)
    assert (proc.returncode, proc.stdout) == (2, "")
    assert proc.stderr == f"thesis1: {path}: model 'Café': k\\nthesis1: forged line: unknown key\n"
