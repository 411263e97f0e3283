"""The batch mode: `thesis1 run`, `thesis1 models`, exit codes, JSON, output folder, imports."""

from __future__ import annotations

import json
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.thesis_data import MODELS_TOML, ROOT, hand_A_row, listing_row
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
        ("double-integrator", 1), ("two-disk", 1), ("III-sensors", 1),
        ("double-integrator-specs", 1)]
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
    # E15.8 as the Fortran's FORMAT(4(1X,E15.8)): the dynamic matrix's second row, recomputed
    # from the bearing formulas (eq. 3.2–3.12, 4.2) and written by hand.
    assert listing_row(hand_A_row("III")) in out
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
    """ẋ₂ = 0 is not controllable from B = e₁: −2 cannot be reached and 0 stays — COE fails
    and the run exits 1."""
    f = tmp_path / "m.toml"
    f.write_text('[[model]]\nname = "stuck"\nA = [[0, 1], [0, 0]]\nB = [[1], [0]]\n'
                 'poles = [-1, -2]\n')
    code, out, _ = run_cli(capsys, "run", str(f), "--format", "json")
    assert code == 1
    run = json.loads(out)["runs"][0]
    assert run["ok"] is False
    assert run["stages"]["COE"]["status"] == "failed"


def test_eig_over_reporting_does_not_fail_a_placed_pole(capsys, tmp_path):
    """Poles 18 decades apart: K = [−1, −1e9 − 1e−9] (−1e9 in double). eig of A + B K gives
    −1e9 and 0, but that double matrix's eigenvalues are the roots of s² + 1e9 s + 1: −1e9 and
    −1e-9 to 1e-18 — COE checks in 34 digits and passes it, saying what eig reported."""
    f = tmp_path / "m.toml"
    f.write_text('[[model]]\nname = "far"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n'
                 'poles = [-1e9, -1e-9]\n')
    code, out, _ = run_cli(capsys, "run", str(f), "--format", "json")
    assert code == 0
    coe = json.loads(out)["runs"][0]["stages"]["COE"]
    assert coe["status"] == "ok" and coe["high_precision"] is True
    assert coe["eig_error"] == pytest.approx(1.0, abs=1e-6) and coe["max_pole_error"] < 1e-12
    assert "eig in double precision reported 1.0e+00" in coe["verdict"]
    run = json.loads(out)["runs"][0]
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
                   f"IV, double-integrator, two-disk, III-sensors, double-integrator-specs) "
                   f"(did you mean 'IV'?)\n")


def test_out_writes_report_traces_and_nothing_on_bad_input(capsys, tmp_path):
    out_dir = tmp_path / "out"
    code, _, err = run_cli(capsys, "run", str(MODELS_TOML), "--model", "III", "--out",
                           str(out_dir), "--format", "json")
    assert code == 0
    folder = out_dir / (out_dir / "latest").read_text().strip()     # the set latest names
    names = sorted(p.name for p in folder.iterdir())
    assert names == [".thesis1-manifest.json", "III-set1-run1.csv", "III-set1-run2.csv",
                     "III-set2-run1.csv", "III-set2-run2.csv", "thesis1-report.txt",
                     "thesis1-results.json"]
    assert sorted(p.name for p in out_dir.iterdir()) == sorted([folder.name, "latest"])
    manifest = json.loads((folder / ".thesis1-manifest.json").read_text())
    assert sorted(manifest["files"]) == names[1:]
    csv_lines = (folder / "III-set2-run2.csv").read_text().splitlines()
    assert csv_lines[0] == "t,x (m),x' (m/s),y (m),y' (m/s),u1,u2"
    assert len(csv_lines) == 5002
    assert json.loads((folder / "thesis1-results.json").read_text())["runs"][1]["pole_set"] == 2
    before = {p: p.read_bytes() for p in out_dir.rglob("*") if p.is_file()}
    bad = tmp_path / "bad.toml"
    bad.write_text(MODELS_TOML.read_text().replace("clearance = 0.0009", "clearance = -0.0009"))
    code, _, err = run_cli(capsys, "run", str(bad), "--out", str(out_dir))
    assert code == 2
    assert err == f"thesis1: {bad}: model 'III': clearance: must be positive, got -0.0009\n"
    assert {p: p.read_bytes() for p in out_dir.rglob("*") if p.is_file()} == before


def test_method_ackermann_on_a_two_input_model_is_bad_input_naming_it(capsys):
    # the rotor models have m = 2 inputs (B of eq. 4.2 is 4 × 2); ackermann needs one
    code, out, err = run_cli(capsys, "run", str(MODELS_TOML), "--method", "ackermann")
    assert (code, out) == (2, "")
    assert err == (f"thesis1: {MODELS_TOML}: model 'I': --method: ackermann: single input "
                   f"only (B has m = 2 columns); use method 'direct' (K = q p, §2.3.4) for "
                   f"m > 1; or select other models with --model\n")
    code, out, err = run_cli(capsys, "run", str(MODELS_TOML), "--model", "double-integrator",
                             "--method", "ackermann", "--format", "json")
    assert code == 0 and err == ""
    # z'' = u with poles -1, -2: s² − k₂ s − k₁ = s² + 3 s + 2 in u = K x, so K = [−2, −3]
    (gain,) = [r["stages"]["GAIN"] for r in json.loads(out)["runs"]]
    assert gain["method"] == "ackermann" and gain["K"] == [[-2.0, -3.0]]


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
    assert not {"numpy", "scipy", "textual", "plotext", "rich"} & mods


def test_each_batch_path_imports_only_what_it_uses():
    """--no-plots draws nothing (no plotext, no rich); JSON writes no listing; the listing's
    figures are drawn without plotext (present/plots/canvas.py); without --out
    nothing of the files' set (tempfile, csv, the set writer) is loaded.  (Model III: every
    stage, FREQ and both pole sets' figures; the imports do not depend on the model count.)"""
    def after(*args: str) -> set[str]:
        return _modules_after("from thesis1 import cli\nimport contextlib, io\n"
                              "with contextlib.redirect_stdout(io.StringIO()):\n"
                              f"    cli.main(['run', {str(MODELS_TOML)!r}, '--model', 'III', "
                              f"*{args!r}])")

    sets = {"thesis1.present.files", "thesis1.present.outset", "tempfile", "csv"}
    plain = after("--no-plots")
    assert "thesis1.present.text" in plain and "threadpoolctl" in plain
    assert not {"plotext", "rich", "textual", "tomlkit", "thesis1.present.json"} & plain
    assert not sets & plain
    doc = after("--format", "json")
    assert "thesis1.present.json" in doc
    assert not {"plotext", "rich", "thesis1.present.text", "tomlkit"} & doc
    assert not sets & doc
    drawn = after()                  # every panel of the listing drawn as plain text itself
    assert "thesis1.present.plots.canvas" in drawn
    assert not {"plotext", "rich", "textual", "tomlkit"} & drawn


def test_batch_mode_never_imports_textual():
    mods = _modules_after("from thesis1 import cli\nimport contextlib, io\n"
                          "with contextlib.redirect_stdout(io.StringIO()):\n"
                          f"    cli.main(['run', {str(MODELS_TOML)!r}, '--format', 'json'])")
    assert "numpy" in mods and not {"textual", "scipy", "rich"} & mods


# The console script pip installed beside this interpreter: found without PATH, so the tests
# pass with the README's two quickstart commands exactly as written.
THESIS1 = Path(sys.executable).parent / "thesis1"


def test_console_script_runs_from_another_directory(tmp_path):
    res = subprocess.run([str(THESIS1), "models", str(MODELS_TOML)], capture_output=True,
                         text=True, cwd=tmp_path)
    assert res.returncode == 0 and "double-integrator" in res.stdout


def test_negative_sweep_limits_need_no_equals_sign(capsys):
    # "-1e-3" is not a number to argparse (its test is -digits or -digits.digits): it would be
    # taken for an option without the glue
    code, out, err = run_cli(capsys, "sweep", str(MODELS_TOML), "--model", "III", "--param",
                             "attitude_angle", "--from", "-1e-3", "--to", "1e-3", "--steps", "3")
    assert code == 0 and err == ""
    rows = [line.split() for line in out.splitlines()[2:5]]
    assert [r[0] for r in rows] == ["-0.001", "0", "0.001"]
    # The rotation is orthogonal: the eigenvalues do not move with the attitude angle.
    assert rows[0][1:] == rows[2][1:]


def test_a_glued_negative_value_is_checked_like_any_other(capsys):
    """--from -5e0 (glued: argparse alone would take it for an option) reaches the model's
    check: a negative mass is refused naming the option."""
    code, out, err = run_cli(capsys, "sweep", str(MODELS_TOML), "--model", "III", "--param",
                             "mass", "--from", "-5e0", "--to", "-1")
    assert code == 2 and out == ""
    assert err.startswith(f"thesis1: {MODELS_TOML}: model 'III': --from -5: mass ")


def test_help_lists_every_command_of_the_table(capsys):
    from thesis1.cli import COMMANDS

    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    out = capsys.readouterr().out
    assert exc.value.code == 0
    for name, _, help_ in COMMANDS:
        line = next(line for line in out.splitlines() if line.startswith(f"  thesis1 {name} "))
        assert line.endswith(help_)
    assert {"run", "models", "compare", "sweep"} <= {n for n, _, _ in COMMANDS}


def test_every_command_module_has_the_two_functions():
    import importlib

    from thesis1.cli import COMMANDS

    for name, module, _ in COMMANDS + (("app", "app", ""),):
        mod = importlib.import_module(f"thesis1.cli.{module}")
        assert callable(mod.add_arguments) and callable(mod.handle), name


def test_argument_error_is_one_line_and_exit_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["run", str(MODELS_TOML), "--format", "xml"])
    out, err = capsys.readouterr()
    assert exc.value.code == 2 and out == ""
    assert err == ("thesis1 run: argument --format: invalid choice: 'xml' "
                   "(choose from 'text', 'json')\n")


# --- issue 12.8: small things -----------------------------------------------------------------

def test_empty_out_is_refused(capsys, tmp_path):
    code, out, err = run_cli(capsys, "run", str(MODELS_TOML), "--model", "III", "--out", "")
    assert (code, out) == (2, "")
    assert err == "thesis1: --out: expected a folder name, got ''\n"


def test_a_model_named_twice_runs_once(capsys, tmp_path):
    code, out, err = run_cli(capsys, "run", str(MODELS_TOML), "--model", "III", "--model", "I",
                             "--model", "III", "--format", "json", "--out", str(tmp_path / "o"))
    assert code == 0
    runs = json.loads(out)["runs"]
    assert [(r["model"], r["pole_set"]) for r in runs] == [("III", 1), ("III", 2), ("I", 1),
                                                         ("I", 2)]
    o = tmp_path / "o"
    folder = o / (o / "latest").read_text().strip()
    assert err == f"wrote 11 files into {folder} ({o / 'latest'} names it)\n"
    files = json.loads((folder / ".thesis1-manifest.json").read_text())["files"]
    assert len(files) == len(set(files)) == 10    # 8 CSVs, the report and the JSON, once each


def test_dangling_symlink_as_out_says_what_is_there(capsys, tmp_path):
    link = tmp_path / "out"
    link.symlink_to(tmp_path / "gone")
    code, out, err = run_cli(capsys, "run", str(MODELS_TOML), "--model", "III", "--out",
                             str(link))
    assert (code, out) == (2, "")
    assert err == f"thesis1: --out {link}: is a dangling symbolic link to {tmp_path / 'gone'}\n"
    assert not (tmp_path / "gone").exists()
    code, out, err = run_cli(capsys, "run", str(MODELS_TOML), "--model", "III", "--out",
                             str(link / "sub"))
    assert code == 2
    assert err == (f"thesis1: --out {link / 'sub'}: {link} is a dangling symbolic link to "
                   f"{tmp_path / 'gone'}\n")


# --- exit 3: I/O and resource failures, with real processes ------------------------------------

def _thesis1(*args, **kw) -> subprocess.CompletedProcess:
    kw.setdefault("stdout", subprocess.PIPE)
    return subprocess.run([str(THESIS1), *args], stderr=subprocess.PIPE, text=True,
                          timeout=120, **kw)


@pytest.mark.parametrize("command", [
    ["models"], ["run"], ["run", "--format", "json"], ["compare", "--model", "III"],
    ["sweep", "--model", "III", "--param", "mass", "--from", "20", "--to", "30", "--steps", "3"]])
def test_full_stdout_is_one_line_and_exit_3(command):
    with open("/dev/full", "w") as full:
        res = _thesis1(command[0], str(MODELS_TOML), *command[1:], stdout=full)
    assert res.returncode == 3
    assert res.stderr == "thesis1: cannot write to standard output: No space left on device\n"


@pytest.mark.parametrize("args", [["--help"], ["run", "--help"], ["--version"]])
def test_help_into_a_full_stdout_is_not_exit_0(args):
    """argparse drops the write error of --help; thesis1 says so (exit 3)."""
    with open("/dev/full", "w") as full:
        res = _thesis1(*args, stdout=full)
    assert res.returncode == 3
    assert res.stderr == "thesis1: cannot write to standard output: No space left on device\n"


def test_the_app_without_a_terminal_says_so():
    """``thesis1 FILE`` (no command) is the app; without a terminal it is refused (exit 2)."""
    res = _thesis1(str(MODELS_TOML), stdin=subprocess.DEVNULL)
    assert (res.returncode, res.stdout) == (2, "")
    assert res.stderr == ("thesis1: the app needs a terminal; for batch output use "
                          "`thesis1 run FILE`\n")


_RANK_0 = ('[[model]]\nname = "a"\nA = [[0, 1], [0, 0]]\nB = [[0], [0]]\npoles = [-1, -2]\n')
_FIELD = ('[[model]]\nname = "b"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\npoles = [-1, "x"]\n')


@pytest.mark.parametrize("text", [
    _RANK_0,                    # a check that needs the numbers (B's rank: the System's)
    _FIELD,                     # a field's
    _RANK_0 + _FIELD,           # both: the first model's, as the full check reports it
    _FIELD.replace('"x"', "-3") + _RANK_0,
])
def test_the_apps_start_refuses_a_bad_file_as_the_full_check_does(tmp_path, text):
    """The app's start checks the file in a child process while it imports Textual: a bad
    file is still one line and exit 2 before anything is drawn — the line ``thesis1 models``
    gives for it (the file's first problem, before the want of a terminal)."""
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    app = _thesis1(str(bad), stdin=subprocess.DEVNULL)
    models = _thesis1("models", str(bad))
    assert (app.returncode, app.stdout, models.returncode) == (2, "", 2)
    assert app.stderr == models.stderr and app.stderr.count("\n") == 1
    assert app.stderr.startswith(f"thesis1: {bad}: model ")


def test_the_apps_start_refuses_a_bad_model_name_as_run_does():
    app = _thesis1(str(MODELS_TOML), "--model", "IIII", stdin=subprocess.DEVNULL)
    run = _thesis1("run", str(MODELS_TOML), "--model", "IIII")
    assert (app.returncode, app.stdout, run.returncode) == (2, "", 2)
    assert app.stderr == run.stderr and "--model: no model named 'IIII'" in app.stderr


def test_the_check_in_a_child_answers_what_loading_raises(tmp_path):
    """:func:`check_elsewhere` (a forked child completes the check of the models read without
    numpy) answers None for a good file and the full check's ModelError for a bad one or a
    bad name; the process that asked has not loaded numpy."""
    bad = tmp_path / "bad.toml"
    bad.write_text(_FIELD.replace('"x"', "-3") + _RANK_0)
    code = ("import sys\n"
            "from thesis1.cli.common import check_elsewhere, load\n"
            "from thesis1.model import ModelError\n"
            f"good = load({str(MODELS_TOML)!r}, systems=False)\n"
            f"v = check_elsewhere(good, {str(MODELS_TOML)!r}, ['III'])\n"
            "assert v is not None and v.wait() is None\n"
            f"e = check_elsewhere(good, {str(MODELS_TOML)!r}, ['IIII']).wait()\n"
            "assert isinstance(e, ModelError) and e.field == '--model', e\n"
            "assert all(m.system is None for m in good)\n"
            f"e = check_elsewhere(load({str(bad)!r}, systems=False), {str(bad)!r}).wait()\n"
            "assert isinstance(e, ModelError), e\n"
            "assert 'numpy' not in sys.modules\n"
            "try:\n"
            f"    load({str(bad)!r})\n"
            "except ModelError as f:\n"
            "    assert (str(e), e.field, e.model) == (str(f), f.field, f.model)\n"
            "else:\n"
            "    raise AssertionError('loaded')\n")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


@pytest.mark.parametrize("command", ["models", "run", "compare"])
def test_closed_stdout_is_one_line_and_exit_3(command):
    res = subprocess.run(["bash", "-c", f'"$0" {command} "$1" >&-', str(THESIS1),
                          str(MODELS_TOML)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 3
    assert res.stderr == "thesis1: standard output is closed\n"


def test_reader_that_goes_away_is_not_a_failure():
    """``thesis1 run FILE | head -1``: the rest is dropped, the run's own exit code, no noise.
    (Every run is written by the same emit whether it draws figures or not: --no-plots.)"""
    proc = subprocess.Popen([str(THESIS1), "run", str(MODELS_TOML), "--no-plots"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    first = proc.stdout.readline()
    proc.stdout.close()
    err = proc.stderr.read()
    assert proc.wait(timeout=120) == 0
    # the report's own first line: its first model's (model I's listing opens the report)
    whole = subprocess.run([str(THESIS1), "run", str(MODELS_TOML), "--model", "I",
                            "--no-plots"], capture_output=True, timeout=120).stdout
    assert first == whole.splitlines(keepends=True)[0] == b"=" * 78 + b"\n"
    assert err == b""


def _big_run2(tmp_path, steps: int = 10_000_000) -> Path:
    f = tmp_path / "big.toml"
    f.write_text('[[model]]\nname = "big"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n'
                 f'poles = [-1, -2]\nrun2 = {{ steps = {steps} }}\n')
    return f


def test_out_of_memory_is_one_line_and_exit_3(tmp_path):
    """RLIMIT_AS at 300 MB: enough for the interpreter and numpy, not for 10⁷ RUN2 samples."""
    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (300 * 2**20, 300 * 2**20))

    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    res = _thesis1("run", str(_big_run2(tmp_path)), "--format", "json", preexec_fn=limit,
                   env=env)
    assert res.returncode == 3 and res.stdout == ""
    assert res.stderr == "thesis1: out of memory\n"


def test_out_dir_that_fails_at_write_time_is_exit_3(tmp_path):
    """A file-size limit (the disk-full case without filling a disk): the folder passes the
    check before the run, the first CSV cannot be written."""
    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (10_000, 10_000))

    out = tmp_path / "out"
    res = _thesis1("run", str(MODELS_TOML), "--model", "III", "--out", str(out),
                   preexec_fn=limit)
    assert res.returncode == 3 and res.stdout == ""
    # One line; what follows "File too large" says what the folder holds now.
    assert res.stderr.startswith(f"thesis1: --out {out}: cannot write: File too large")
    assert res.stderr.count("\n") == 1 and res.stderr.endswith("\n")


def test_ctrl_c_exits_130_with_one_line(tmp_path):
    """SIGINT in the middle of a long run: Tits–Yang on 28 states, 3 inputs (several seconds of
    iterations however fast the machine; the report would be printed only at the end)."""
    import numpy as np

    from tests.thesis_data import system_toml

    rng = np.random.default_rng(1)
    f = tmp_path / "slow.toml"
    f.write_text(system_toml(rng.standard_normal((28, 28)), rng.standard_normal((28, 3)),
                             -np.arange(1.0, 29) / 4, "slow", method="robust"))
    proc = subprocess.Popen([str(THESIS1), "run", str(f)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Interrupt it once it has spent 1.5 s of CPU: past the imports (well under 1 s of CPU)
    # and inside the iterations, however loaded the machine (a fixed sleep could land in the
    # imports of a slow start).
    clock = os.sysconf("SC_CLK_TCK")
    deadline = time.monotonic() + 60
    while proc.poll() is None and time.monotonic() < deadline:
        fields = Path(f"/proc/{proc.pid}/stat").read_text().rsplit(")", 1)[1].split()
        if (int(fields[11]) + int(fields[12])) / clock >= 1.5:      # utime + stime
            break
        time.sleep(0.05)
    assert proc.poll() is None, "the run ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130 and out == ""
    assert err == "thesis1: interrupted\n"


class _InterruptedWhileNamed:
    """A class attribute whose ``__set_name__`` meets a Ctrl-C, as Textual's reactive
    attributes do when SIGINT lands while a widget module is imported."""

    def __set_name__(self, owner, name):
        raise KeyboardInterrupt


def test_ctrl_c_inside_a_class_being_created_is_still_one_line(monkeypatch, capsys):
    """Python 3.11 hands such a Ctrl-C on as "RuntimeError: Error calling __set_name__"
    (seen once in CI: Ctrl-C 0.3 s into the app's start gave a traceback and exit 1)."""
    import thesis1.cli.run as run_command

    def handle(args):
        class Widget:
            attribute = _InterruptedWhileNamed()
        return 0

    monkeypatch.setattr(run_command, "handle", handle)
    assert main(["run", str(MODELS_TOML)]) == 130
    assert capsys.readouterr().err == "thesis1: interrupted\n"


def test_an_error_that_is_no_interrupt_is_not_taken_for_one(monkeypatch):
    import thesis1.cli.run as run_command

    def handle(args):
        raise RuntimeError("a bug")

    monkeypatch.setattr(run_command, "handle", handle)
    with pytest.raises(RuntimeError, match="a bug"):
        main(["run", str(MODELS_TOML)])


# --- the progress bar: rich on a terminal, nothing otherwise -----------------------------------

_PROGRESS = ("import sys\nfrom thesis1.cli.progress import progress\n"
             "with progress(3, 'sweep') as bar:\n    bar.advance(1)\n    bar.advance(2)\n"
             "print(bar.completed, 'rich' in sys.modules)")


def test_progress_draws_nothing_into_a_pipe():
    res = subprocess.run([sys.executable, "-c", _PROGRESS], capture_output=True, text=True)
    assert (res.returncode, res.stdout, res.stderr) == (0, "3 False\n", "")


def test_progress_draws_a_bar_on_a_terminal():
    import pty

    master, slave = pty.openpty()
    res = subprocess.run([sys.executable, "-c", _PROGRESS], stderr=slave,
                         stdout=subprocess.PIPE, text=True, timeout=60)
    os.close(slave)
    drawn = b""
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:             # EIO: the other side is closed
            break
        if not chunk:
            break
        drawn += chunk
    os.close(master)
    assert (res.returncode, res.stdout) == (0, "3 True\n")
    text = drawn.decode()
    assert "sweep" in text and "0/3" in text and "3/3" in text
    assert text.endswith("\x1b[2K")     # transient: the bar is erased at the end


def test_run_shows_its_progress_on_a_terminal_and_nothing_in_a_pipe():
    """Long runs (robust on a large system, a file of many rotors) show a bar over the runs on
    a terminal (issue 12.7); into a pipe, stderr stays empty."""
    import pty

    script = Path(sys.executable).parent / "thesis1"
    models = ROOT / "data" / "models.toml"
    quiet = subprocess.run([str(script), "run", str(models), "--format", "json"],
                           capture_output=True, text=True)
    assert quiet.stderr == ""
    master, slave = pty.openpty()
    res = subprocess.run([str(script), "run", str(models), "--format", "json"], stderr=slave,
                         stdout=subprocess.DEVNULL, timeout=120)
    os.close(slave)
    drawn = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:
            break
        if not chunk:
            break
        drawn += chunk
    os.close(master)
    assert res.returncode == 0
    text = drawn.decode()
    total = sum(len(m.pole_sets) for m in __import__("thesis1").load_models(models))
    assert "run" in text and f"{total}/{total}" in text
