"""The batch mode: `thesis1 run`, `thesis1 models`, exit codes, JSON, output folder, imports."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from conftest import MODELS_TOML, ROOT
from thesis1.cli import main

ROTOR_DAMPING = ("crr", "crs", "csr", "css", "cxx", "cxy", "cyx", "cyy")


def run_cli(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_run_json_holds_the_promised_keys(capsys):
    code, out, err = run_cli(capsys, "run", str(MODELS_TOML), "--format", "json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    runs = doc["runs"]
    assert [(r["model"], r["pole_set"]) for r in runs] == [
        ("I", 1), ("I", 2), ("II", 1), ("II", 2), ("III", 1), ("III", 2), ("IV", 1), ("IV", 2),
        ("double-integrator", 1), ("two-disk", 1)]
    for r in runs:
        assert r["ok"] is True
        s = r["stages"]
        n = len(s["ABMAT"]["A"])
        assert len(s["EIGEN"]["eigenvalues"]) == n == len(s["COE"]["eigenvalues"])
        assert all(len(z) == 2 for z in s["COE"]["eigenvalues"])
        assert len(s["RUN1"]["t"]) == len(s["RUN1"]["x"]) and len(s["RUN1"]["x"][0]) == n
        assert len(s["RUN2"]["t"]) == len(s["RUN2"]["x"])
        assert len(s["GAIN"]["K"][0]) == n and len(s["RUN2"]["u_peak"]) == len(s["GAIN"]["K"])
        assert s["COE"]["max_pole_error"] < 1e-9
        assert "T" in s["TMAT"] and "indices" in s["COM"]
        if r["model"] in ("I", "II", "III", "IV"):
            assert set(s["ABMAT"]["damping"]) == set(ROTOR_DAMPING)
            assert s["COM"]["indices"] == [2, 2]
    iii2 = runs[5]
    assert iii2["poles"] == [[-2, 0], [-3, 0], [-4, 0], [-5, 0]]
    assert iii2["stages"]["GAIN"]["K"][1][0] == pytest.approx(-3000.0)


def test_json_document_passes_the_shared_contract_check(capsys, tmp_path):
    checker = ROOT.parent / "shared" / "tools" / "check_json_contract.py"
    if not checker.exists():
        pytest.skip("../shared/tools is not beside this checkout")
    code, out, _ = run_cli(capsys, "run", str(MODELS_TOML), "--format", "json")
    (tmp_path / "r.json").write_text(out)
    res = subprocess.run([sys.executable, str(checker), str(tmp_path / "r.json")],
                         capture_output=True, text=True)
    assert res.returncode == 0 and res.stdout.strip() == "contract holds"


def test_text_mirrors_the_fortran_listing(capsys):
    code, out, _ = run_cli(capsys, "run", str(MODELS_TOML), "--model", "III", "--no-plots")
    assert code == 0
    headings = ["DAMPING COEFFICIENTS", "DYNAMIC MATRIX", "INPUT MATRIX", "EIGEN SOLUTION",
                "OPEN LOOP STATES OF SYSTEM", "CONTROLLABILITY MATRIX (B,BA,..(B1,B2)",
                "SELECTED CONTROLLABILITY MATRIX", "INVERSE MATRIX", "TRANSPOSE MATRIX",
                "T-MATRIX", "A-TFORMED MATRIX (A*T*AINV)", "B-TFORMED MATRIX",
                "COEFF. OF CHARACTERISTIC MATRIX(SYSTEM)", "DESIRED MATRIX",
                "COEFFICIENT OF DESIRED MATRIX", "DIFFERENCE OF EIGEN VALUES", "GAIN MATRIX",
                "TRANSFORMED GAIN MATRIX", "CLOSED LOOP MATRIX AFTER FEEDBACK(A+BK)",
                "CLOSED LOOP STATES AFTER STATE FEEDBACK"]
    pos = [out.index(f"***  {h}  ***") for h in headings]
    assert pos == sorted(pos)
    # E15.8 as the Fortran's FORMAT(4(1X,E15.8)): the −20000 of the dynamic matrix.
    assert "  -0.20000000E+05 -0.23470014E+00  0.00000000E+00 -0.12518854E+00" in out
    assert "closed-loop eigenvalues match the desired ones" in out
    assert out.count("RESULT: ok") == 2


def test_numerical_output_off_prints_summaries(capsys, tmp_path):
    src = MODELS_TOML.read_text().replace("numerical_output = true      # 13",
                                          "numerical_output = false     # 13")
    f = tmp_path / "m.toml"
    f.write_text(src)
    code, out, _ = run_cli(capsys, "run", str(f), "--model", "I", "--no-plots")
    assert code == 0
    assert "DYNAMIC MATRIX" not in out
    assert "COM: controllability indices (2, 2), rank 4" in out


def test_a_failed_check_exits_1(capsys, tmp_path):
    """Poles 18 decades apart: K = [−1, −1e9 − 1e−9] is exact, but in double precision the
    eigenvalues of A + B K come out as −1e9 and 0 — COE says so and the run fails (exit 1)."""
    f = tmp_path / "m.toml"
    f.write_text('[[model]]\nname = "far"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n'
                 'poles = [-1e9, -1e-9]\n')
    code, out, _ = run_cli(capsys, "run", str(f), "--format", "json")
    assert code == 1
    run = json.loads(out)["runs"][0]
    assert run["ok"] is False
    coe = run["stages"]["COE"]
    assert coe["status"] == "failed" and coe["max_pole_error"] == pytest.approx(1.0)
    assert coe["verdict"].startswith("closed-loop eigenvalues do NOT match the desired ones: "
                                     "-1e-09 landed at 0")
    assert run["stages"]["GAIN"]["K"][0] == pytest.approx([-1.0, -1e9 - 1e-9], rel=1e-15)


def test_models_lists_the_file(capsys):
    code, out, _ = run_cli(capsys, "models", str(MODELS_TOML))
    lines = out.splitlines()
    assert code == 0 and lines[0].split()[:5] == ["name", "kind", "n", "m", "pole"]
    assert lines[3].split()[:5] == ["III", "rotor", "4", "2", "2"]
    assert lines[6].split()[:5] == ["two-disk", "system", "4", "1", "1"]


def test_bad_input_is_one_line_and_exit_2(capsys, tmp_path):
    code, out, err = run_cli(capsys, "run", str(MODELS_TOML), "--model", "V")
    assert code == 2 and out == ""
    assert err == (f"thesis1: {MODELS_TOML}: --model: no model named 'V' (models: I, II, III, "
                   f"IV, double-integrator, two-disk) (did you mean 'IV'?)\n")


def test_out_writes_report_traces_and_nothing_on_bad_input(capsys, tmp_path):
    out_dir = tmp_path / "out"
    code, _, err = run_cli(capsys, "run", str(MODELS_TOML), "--model", "III", "--out",
                           str(out_dir), "--format", "json")
    assert code == 0
    names = sorted(p.name for p in out_dir.iterdir())
    assert names == ["III-set1-run1.csv", "III-set1-run2.csv", "III-set2-run1.csv",
                     "III-set2-run2.csv", "thesis1-report.txt", "thesis1-results.json"]
    csv_lines = (out_dir / "III-set2-run2.csv").read_text().splitlines()
    assert csv_lines[0] == "t,x (m),x' (m/s),y (m),y' (m/s),u1,u2"
    assert len(csv_lines) == 5002
    assert json.loads((out_dir / "thesis1-results.json").read_text())["runs"][1]["pole_set"] == 2
    before = {p.name: p.read_bytes() for p in out_dir.iterdir()}
    bad = tmp_path / "bad.toml"
    bad.write_text(MODELS_TOML.read_text().replace("clearance = 0.0009", "clearance = -0.0009"))
    code, _, err = run_cli(capsys, "run", str(bad), "--out", str(out_dir))
    assert code == 2
    assert err == f"thesis1: {bad}: model 'III': clearance: must be positive, got -0.0009\n"
    assert {p.name: p.read_bytes() for p in out_dir.iterdir()} == before


def _modules_after(code: str) -> set[str]:
    res = subprocess.run([sys.executable, "-c", code + "\nimport sys\nprint(' '.join("
                          "sorted(sys.modules)))"], capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 0, res.stderr
    return set(res.stdout.split())


def test_help_imports_nothing_numeric():
    mods = _modules_after("from thesis1 import cli\nimport contextlib, io\n"
                          "with contextlib.redirect_stdout(io.StringIO()):\n"
                          "    try:\n        cli.main(['--help'])\n"
                          "    except SystemExit:\n        pass")
    assert not {"numpy", "scipy", "textual", "plotext"} & mods


def test_batch_mode_never_imports_textual():
    mods = _modules_after("from thesis1 import cli\nimport contextlib, io\n"
                          "with contextlib.redirect_stdout(io.StringIO()):\n"
                          f"    cli.main(['run', {str(MODELS_TOML)!r}, '--format', 'json'])")
    assert "numpy" in mods and "textual" not in mods


def test_console_script_runs_from_another_directory(tmp_path):
    res = subprocess.run(["thesis1", "models", str(MODELS_TOML)], capture_output=True,
                         text=True, cwd=tmp_path)
    assert res.returncode == 0 and "double-integrator" in res.stdout


def test_negative_sweep_limits_need_no_equals_sign(capsys):
    code, out, err = run_cli(capsys, "sweep", str(MODELS_TOML), "--model", "III", "--param",
                             "attitude_angle", "--from", "-1", "--to", "1", "--steps", "3")
    assert code == 0 and err == ""
    rows = [line.split() for line in out.splitlines()[2:5]]
    assert [r[0] for r in rows] == ["-1", "0", "1"]
    # The rotation is orthogonal: the eigenvalues do not move with the attitude angle.
    assert rows[0][1:] == rows[2][1:]
