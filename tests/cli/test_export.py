"""``thesis1 export``: the .mat read back by ``scipy.io.loadmat`` equals the run's JSON, the
exported script run in a fresh interpreter prints COE's eigenvalues (its numbers exact), the
JSON is the run's, and bad arguments are one line, exit 2, nothing written."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
import scipy.io

from thesis1.model import bundled_models_path
from thesis1.stages import run

pytest.importorskip("control")

MODELS = str(bundled_models_path())


def _thesis1(*args):
    return subprocess.run([sys.executable, "-m", "thesis1.cli", "export", *args],
                          capture_output=True, text=True)


def _complex(pairs):
    return np.array([complex(*p) for p in pairs])


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    d = tmp_path_factory.mktemp("export")
    out = {}
    for to, suffix in (("mat", ".mat"), ("json", ".json"), ("python", ".py")):
        path = d / f"III-sensors{suffix}"
        p = _thesis1(MODELS, "--model", "III-sensors", "--to", to, "-o", str(path))
        assert (p.returncode, p.stdout, p.stderr) == (0, "", "")
        out[to] = path
    return out


def test_the_mat_file_equals_the_json(exported):
    mat = scipy.io.loadmat(exported["mat"])
    doc = json.loads(exported["json"].read_text())
    (r,) = doc["runs"]
    st = r["stages"]
    np.testing.assert_array_equal(mat["A"], np.array(st["ABMAT"]["A"]))
    np.testing.assert_array_equal(mat["B"], np.array(st["ABMAT"]["B"]))
    np.testing.assert_array_equal(mat["K"], np.array(st["GAIN"]["K"]))
    np.testing.assert_array_equal(mat["L"], np.array(st["OBS"]["L"]))
    np.testing.assert_array_equal(mat["achieved_poles"].ravel(),
                                  _complex(st["COE"]["eigenvalues"]))
    assert mat["C"].shape == (2, 4) and not mat["D"].any()
    assert [str(u[0]) for u in mat["state_units"].ravel()] == ["m", "m/s", "m", "m/s"]
    assert str(mat["model"][0]) == "III-sensors" and int(mat["pole_set"][0, 0]) == 1


def test_the_script_prints_coe_s_eigenvalues_in_a_fresh_interpreter(exported, models):
    p = subprocess.run([sys.executable, "-I", str(exported["python"])], capture_output=True,
                       text=True)
    assert p.returncode == 0, p.stderr
    printed = np.array([complex(float(a), float(b))
                        for a, b in (ln.split() for ln in p.stdout.splitlines())])
    coe = run(models["III-sensors"])["COE"].eigenvalues
    assert len(printed) == len(coe)
    for z in coe:                       # each of COE's, to its own digits
        assert np.min(np.abs(printed - z)) <= 1e-9 * abs(z)


def test_the_script_s_numbers_are_exact(exported, models):
    ns: dict = {}
    exec(compile(exported["python"].read_text(), "script", "exec"), ns)   # not __main__
    r = run(models["III-sensors"])
    np.testing.assert_array_equal(ns["A"], r.system.A)
    np.testing.assert_array_equal(ns["K"], r["GAIN"].K)
    np.testing.assert_array_equal(ns["L"], r["OBS"].L)


def test_a_model_without_observer_has_no_L(tmp_path):
    path = tmp_path / "III.mat"
    p = _thesis1(MODELS, "--model", "III", "--pole-set", "2", "--to", "mat", "-o", str(path))
    assert p.returncode == 0, p.stderr
    mat = scipy.io.loadmat(path)
    assert "L" not in mat
    np.testing.assert_allclose(np.sort_complex(mat["desired_poles"].ravel()),
                               [-5, -4, -3, -2])


@pytest.mark.parametrize("args, line", [
    (["--to", "mat"], "thesis1: {f}: --model: the file has 8 models: name one with --model"),
    (["--model", "III", "--pole-set", "3", "--to", "mat"],
     "thesis1: {f}: model 'III': --pole-set: expected 1 to 2, got 3"),
])
def test_bad_arguments_are_one_line(tmp_path, args, line):
    out = tmp_path / "x.mat"
    p = _thesis1(MODELS, *args, "-o", str(out))
    assert p.returncode == 2 and p.stdout == "" and not out.exists()
    assert p.stderr.strip() == line.format(f=MODELS)


def test_an_unknown_format_is_refused():
    p = _thesis1(MODELS, "--model", "III", "--to", "xls", "-o", "x")
    assert p.returncode == 2 and "invalid choice: 'xls'" in p.stderr


def test_a_failed_check_is_exit_1_with_the_file_written(tmp_path):
    from tests.thesis_data import MODEL_III_ROTOR_TOML

    f = tmp_path / "m.toml"
    f.write_text(f'[[model]]\nname = "III-modal"\n{MODEL_III_ROTOR_TOML}'
                 f'poles = ["-1+0.5j", "-1-0.5j", -1.25, -1.5]\nmethod = "modal"\n')
    out = tmp_path / "x.json"
    p = _thesis1(str(f), "--to", "json", "-o", str(out))
    assert p.returncode == 1 and out.exists()
    assert p.stderr.strip() == (f"thesis1: {f}: model 'III-modal': exported to {out}, but the "
                                f"run's check failed (thesis1 run says which)")
    assert json.loads(out.read_text())["runs"][0]["ok"] is False
