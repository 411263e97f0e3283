"""thesis1.present.json: orjson, non-finite numbers as null, written a block at a time."""

from __future__ import annotations

import io
import json
import math
import subprocess
import sys

import numpy as np
import orjson
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from thesis1 import load_models, run
from thesis1.present import json as pjson
from thesis1.present.findings import finding_text
from thesis1.present.json import dumps, dumps_bytes, iter_json, json_document, write_json
from tests.thesis_data import MODELS_TOML


def _strict(text: str):
    """json.loads refusing NaN and Infinity (RFC 8259)."""
    def refuse(name):
        raise ValueError(f"{name} is not JSON")

    return json.loads(text, parse_constant=refuse)


def _clean(o):
    """What the document should read back as: non-finite floats as None."""
    if isinstance(o, float):
        return o if math.isfinite(o) else None
    if isinstance(o, dict):
        return {k: _clean(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_clean(v) for v in o]
    return o


text = st.text(st.characters(blacklist_categories=("Cs",)), max_size=5)
json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-2 ** 63, 2 ** 63 - 1),
              st.floats(allow_nan=True, allow_infinity=True), text),
    lambda inner: st.one_of(st.lists(inner, max_size=6),
                            st.lists(st.lists(st.floats(allow_nan=True), max_size=4),
                                     max_size=4),
                            st.dictionaries(text, inner, max_size=5)),
    max_leaves=40)


@settings(max_examples=200, deadline=None)
@given(st.dictionaries(text, json_values, max_size=6))
def test_any_document_reads_back_with_nonfinite_as_null(doc):
    out = dumps(doc)
    assert out.endswith("\n") and out.count("\n") == 1      # newlines in strings are escaped
    assert _strict(out) == _clean(doc)


def test_numpy_arrays_and_scalars_are_taken_as_they_are():
    doc = {"x": np.array([[1.5, np.nan], [np.inf, -np.inf]]), "s": np.float64(np.nan),
           "i": np.int64(7), "t": np.arange(3.0)[::-1],                 # not contiguous
           "z": np.array([1 + 2j, -3j]), "c": complex(0.5, -1)}
    assert _strict(dumps(doc)) == {"x": [[1.5, None], [None, None]], "s": None, "i": 7,
                                   "t": [2.0, 1.0, 0.0], "z": [[1.0, 2.0], [0.0, -3.0]],
                                   "c": [0.5, -1.0]}


def test_the_layout_is_compact_with_a_trailing_newline():
    assert dumps({"a": [1.0, 2.5], "b": {"c": None}}) == '{"a":[1.0,2.5],"b":{"c":null}}\n'


@pytest.mark.parametrize("shape", [(10,), (7, 3), (1, 5), (20, 1)])
def test_large_arrays_are_written_in_blocks_with_the_same_bytes(monkeypatch, shape):
    monkeypatch.setattr(pjson, "CHUNK", 4)                 # every array here is "large"
    rng = np.random.default_rng(1)
    a = rng.standard_normal(shape)
    a.flat[3] = np.nan
    doc = {"runs": [{"t": a, "small": [1, 2], "nested": {"x": a.T.copy(), "u": None}}],
           "file": "m.toml"}
    pieces = list(iter_json(doc))
    assert len(pieces) > 6                                  # really in pieces
    whole = orjson.dumps(doc, option=orjson.OPT_SERIALIZE_NUMPY)
    assert b"".join(pieces) == whole
    binary = io.BytesIO()
    write_json(doc, binary)
    assert binary.getvalue() == whole + b"\n" == dumps_bytes(doc)
    textual = io.StringIO()
    write_json(doc, textual)
    assert textual.getvalue() == whole.decode() + "\n"


def test_a_long_trace_never_becomes_one_piece():
    x = np.ones((1_000_000, 2))
    biggest = max(len(p) for p in iter_json({"x": x}))
    assert biggest < 3 * pjson.CHUNK * 4                    # "1.0," per number
    assert biggest < x.size * 4 / 10


def test_a_run_reads_back_exactly():
    r = run(load_models(MODELS_TOML)[2], 2)
    doc = _strict(dumps(json_document([r], "models.toml")))
    assert doc["file"] == "models.toml" and doc["runs"][0]["pole_set"] == 2
    stages = doc["runs"][0]["stages"]
    assert stages["RUN2"]["x"] == r["RUN2"].x.tolist()      # every sample, every bit
    assert stages["RUN2"]["t"] == r["RUN2"].t.tolist()
    assert stages["GAIN"]["K"] == r["GAIN"].K.tolist()
    assert doc["runs"][0]["poles"] == [[-2.0, 0.0], [-3.0, 0.0], [-4.0, 0.0], [-5.0, 0.0]]
    # a mode that never settles: its time constant is null, not a string or Infinity
    di = run(load_models(MODELS_TOML)[4])                   # the double integrator
    modes = _strict(dumps(json_document([di])))["runs"][0]["stages"]["EIGEN"]["modes"]
    assert modes[0]["settling_time"] is None and modes[0]["zeta"] is None


def test_cli_json_is_one_line_and_passes_the_contract_shape():
    res = subprocess.run([sys.executable, "-m", "thesis1.cli", "run", str(MODELS_TOML),
                          "--format", "json", "--model", "III"], capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0 and res.stderr == ""
    assert res.stdout.count("\n") == 1 and res.stdout.endswith("}\n")
    doc = _strict(res.stdout)
    assert [r["pole_set"] for r in doc["runs"]] == [1, 2]


# -- the finding objects (issue 24 §1) -----------------------------------------------------

FINDING_KEYS = ["stage", "code", "severity", "message", "values"]


def _check_finding(f: dict, severities: set[str]) -> None:
    assert list(f) == FINDING_KEYS, f
    assert isinstance(f["stage"], str) and f["stage"] and isinstance(f["code"], str)
    assert f["code"] == f["code"].lower() and " " not in f["code"]          # kebab-case
    assert f["severity"] in severities and isinstance(f["message"], str) and f["message"]
    assert isinstance(f["values"], dict)


def test_the_runs_warnings_notes_and_error_are_finding_objects():
    """Every run's ``warnings`` and ``notes`` entry is {stage, code, severity, message, values}
    with its figures as data (a mode as [re, im]), ``error`` null; a stopped run's error is
    {stage, code, message}; every stage's own warnings and notes have the same shape."""
    models = load_models(MODELS_TOML)
    III = next(m for m in models if m.name == "III")
    stopped = run(III, poles=[-1, -2, -3])                     # 3 poles for 4 states
    doc = _strict(dumps(json_document([run(m) for m in models] + [stopped])))
    seen = set()
    for r in doc["runs"][:-1]:
        assert r["error"] is None
        for f in r["warnings"]:
            _check_finding(f, {"warning", "failed"})
            seen.add((f["stage"], f["code"]))
        for f in r["notes"]:
            _check_finding(f, {"note"})
        for name, stage in r["stages"].items():
            for key in ("warnings", "notes"):
                for f in stage.get(key, ()):
                    _check_finding(f, {"note", "warning", "failed"})
                    assert f["stage"] == name
    assert ("RUN1", "coarse-sampling") in seen                 # Models I–III at dt = 0.01 s
    coarse = next(f for f in doc["runs"][2]["warnings"] if f["code"] == "coarse-sampling")
    omega = max(abs(z.imag) for z in run(III)["EIGEN"].eigenvalues)
    assert coarse["values"]["mode"][1] == pytest.approx(omega, rel=1e-12)
    assert coarse["values"]["dt"] == 0.01 and coarse["values"]["aliased"] is False
    error = doc["runs"][-1]["error"]
    assert list(error) == ["stage", "code", "message"]
    assert (error["stage"], error["code"]) == ("DEIG", "pole-count")
    assert error["message"] == finding_text(stopped.error)      # the words: test_findings.py
    assert stopped.error.values == {"n_bar": 4, "n": 4, "given": 3}
    assert not doc["runs"][-1]["ok"] and "DEIG" not in doc["runs"][-1]["stages"]
