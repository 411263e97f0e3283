"""The bad-input catalog: every way a models file or a command line can be wrong.

Each case runs ``thesis1 run FILE --out DIR`` (through :func:`thesis1.cli.main`, and a few as a
real subprocess) and expects exit status 2, exactly one line on stderr naming the file, the
model and the field — the message is asserted word for word — nothing on stdout, no traceback,
and the output folder exactly as it was (no file written, changed or left half-written).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from thesis1.cli import main

ROTOR = {                              # Model III of Table 4.1.1 (φ = 45 rad, as THESIS1 ran it)
    "land_length": "0.024", "radius": "0.0016", "clearance": "0.0009",
    "attitude_angle": "45.0", "angle_unit": '"rad"', "eccentricity": "0.6",
    "spring_stiffness": "5.0e5", "mass": "25.0", "viscosity": "0.103",
    "poles": '["-1+0.5j", "-1-0.5j", -1.25, -1.5]',
}
SYSTEM = {"A": "[[0, 1], [0, 0]]", "B": "[[0], [1]]", "poles": "[-1, -2]"}


def model(name: str | None = "III", base: dict | None = None, **changes: str | None) -> str:
    """One [[model]] table as TOML text: ``base`` (the rotor by default) with raw TOML values
    changed (``key=None`` drops the key)."""
    fields = dict(ROTOR if base is None else base)
    for key, value in changes.items():
        if value is None:
            fields.pop(key, None)
        else:
            fields[key] = value
    lines = ["[[model]]"] + ([f'name = "{name}"'] if name is not None else [])
    lines += [f"{k} = {v}" for k, v in fields.items()]
    return "\n".join(lines) + "\n"


def system(name: str = "s", **changes: str | None) -> str:
    return model(name, SYSTEM, **changes)


IN = "model 'III'"
S = "model 's'"

# (case id, file text, the message after "thesis1: FILE", with FILE standing for the path)
CATALOG: list[tuple[str, str, str]] = [
    # --- TOML syntax errors, with the line -----------------------------------------------
    ("syntax-unclosed-array", '[[model]]\nname = "III"\nmass = [1, 2\n',
     ":3: TOML syntax error: Unclosed array (at end of document)"),
    ("syntax-duplicate-key", '[[model]]\nname = "III"\nmass = 25.0\nmass = 26.0\n',
     ":4: TOML syntax error: Cannot overwrite a value (column 12)"),
    ("syntax-bare-word", '[[model]]\nname = III\n',
     ":2: TOML syntax error: Invalid value (column 8)"),
    # --- unknown keys, with the near name --------------------------------------------------
    ("unknown-key", model(viscosty="0.1"),
     f": {IN}: viscosty: unknown key (did you mean 'viscosity'?)"),
    ("unknown-key-in-run2", model(run2="{ stesp = 10 }"),
     f": {IN}: run2.stesp: unknown key (did you mean 'steps'?)"),
    ("unknown-top-level-key", "modle = 1\n",
     ": modle: unknown top-level key (did you mean 'model'?) (models go in [[model]] tables)"),
    ("rotor-and-system", model(A="[[0]]"),
     f": {IN}: A: a model is either a rotor (land_length …) or a system (A, B), not both"),
    # --- wrong types and shapes ------------------------------------------------------------
    ("string-for-number", model(mass='"heavy"'),
     f": {IN}: mass: expected a number, got the string 'heavy'"),
    ("boolean-for-number", model(mass="true"),
     f": {IN}: mass: expected a number, got true (a boolean)"),
    ("string-for-poles", model(poles='"fast"'),
     f": {IN}: poles: expected a non-empty list of poles, got the string 'fast'"),
    ("pole-not-complex", model(poles='[-1, "abc", -2, -3]'),
     f": {IN}: poles[1]: 'abc' is not a complex number (write it like \"-1+0.5j\")"),
    ("string-for-switch", model(numerical_output='"yes"'),
     f": {IN}: numerical_output: expected true or false, got the string 'yes'"),
    ("number-for-description", model(description="5"),
     f": {IN}: description: expected a string, got 5"),
    ("unknown-choice", model(angle_unit='"degree"'),
     f": {IN}: angle_unit: expected one of 'deg', 'rad', got 'degree' (did you mean 'deg'?)"),
    ("unknown-method", system(method='"robst"'),
     f": {S}: method: expected one of 'luenberger', 'ackermann', 'direct', 'modal', 'robust', "
     f"'output', 'lqr', got 'robst' (did you mean 'robust'?)"),
    ("steps-not-whole", system(run2="{ steps = 1.5 }"),
     f": {S}: run2.steps: expected a whole number from 1 to 10000000, got 1.5"),
    ("steps-zero", system(run2="{ steps = 0 }"),
     f": {S}: run2.steps: expected a whole number from 1 to 10000000, got 0"),
    ("A-not-square", system(A="[[0, 1, 0], [0, 0, 1]]"),
     f": {S}: A: must be square, got 2×3"),
    ("A-ragged", system(A="[[0, 1], [0]]"),
     f": {S}: A: rows must have equal, non-zero length, got lengths [2, 1]"),
    ("A-empty", system(A="[]"),
     f": {S}: A: expected a matrix as a list of rows, got an empty list"),
    ("A-empty-row", system(A="[[]]"),
     f": {S}: A: rows must have equal, non-zero length, got lengths [0]"),
    ("B-wrong-rows", system(B="[[0], [1], [2]]"),
     f": {S}: B: expected 2 rows, got 3"),
    ("C-wrong-columns", system(C="[[1, 0, 0]]"),
     f": {S}: C: expected 2 columns, got 3"),
    ("x0-wrong-length", model(run1="{ x0 = [1e-4, 0, 0] }"),
     f": {IN}: run1.x0: expected 4 numbers, got 3"),
    ("reference-without-C", system(run2="{ reference = 1.0 }"),
     f": {S}: run2.reference: needs an output matrix C in the model"),
    # --- NaN and infinities, and numbers too large to square -------------------------------
    ("nan-parameter", model(clearance="nan"),
     f": {IN}: clearance: must be finite, got nan"),
    ("inf-in-A", system(A="[[0, 1], [inf, 0]]"),
     f": {S}: A[1][0]: must be finite, got inf"),
    ("minus-inf-pole", system(poles="[-1, -inf]"),
     f": {S}: poles[1]: -inf is not finite"),
    ("nan-in-complex-pole", system(poles='["nan+1j", "nan-1j"]'),
     f": {S}: poles[0]: 'nan+1j' is not finite"),
    ("huge-entry", system(A="[[0, 1], [0, 1e200]]"),
     f": {S}: A[1][1]: must be at most 1e+150 in magnitude, got 1e+200"),
    ("huge-integer", model(mass="1" + "0" * 400),
     f": {IN}: mass: must be at most 1e+150 in magnitude, got an integer of 401 digits"),
    ("huge-pole", system(poles="[-1e200, -2]"),
     f": {S}: poles[0]: must be at most 1e+150 in magnitude, got -1e+200"),
    # --- zero and negative physical parameters ---------------------------------------------
    ("zero-clearance", model(clearance="0"),
     f": {IN}: clearance: must be positive, got 0"),
    ("negative-mass", model(mass="-25.0"),
     f": {IN}: mass: must be positive, got -25.0"),
    ("zero-viscosity", model(viscosity="0.0"),
     f": {IN}: viscosity: must be positive, got 0.0"),
    ("negative-spring", model(spring_stiffness="-5.0e5"),
     f": {IN}: spring_stiffness: must not be negative, got -500000.0"),
    ("negative-dt", model(run2="{ dt = -0.1 }"),
     f": {IN}: run2.dt: must be positive, got -0.1"),
    ("clearance-overflows-A", model(clearance="1e-100"),
     f": {IN}: clearance: 1e-100 m makes the state matrix A overflow (entries beyond 1e+150); "
     f"check the value and its unit"),
    # --- the eccentricity ratio ε must be in [0, 1) ----------------------------------------
    ("eccentricity-one", model(eccentricity="1.0"),
     f": {IN}: eccentricity: must be in [0, 1), got 1.0"),
    ("eccentricity-above-one", model(eccentricity="1.5"),
     f": {IN}: eccentricity: must be in [0, 1), got 1.5"),
    ("eccentricity-negative", model(eccentricity="-0.1"),
     f": {IN}: eccentricity: must be in [0, 1), got -0.1"),
    # --- poles: conjugation and count ------------------------------------------------------
    ("poles-not-conjugate", model(poles='["-1+0.5j", -1.0, -1.25, -1.5]'),
     f": {IN}: poles: not closed under conjugation: -1+0.5j has no partner -1-0.5j"),
    ("pole-set-not-conjugate",
     model(poles=None, pole_sets='[[-1, -2, -3, -4], ["-2+1j", -3, -4, -5]]'),
     f": {IN}: pole_sets[1]: not closed under conjugation: -2+1j has no partner -2-1j"),
    ("too-few-poles", model(poles="[-1.0, -1.25, -1.5]"),
     f": {IN}: poles: expected 4 poles (one per state), got 3"),
    ("too-many-poles", model(poles="[-1.0, -1.25, -1.5, -2, -3]"),
     f": {IN}: poles: expected 4 poles (one per state), got 5"),
    ("too-few-poles-partial",        # x3 is not reached by u: n̄ = 2 of 3 states
     system(A="[[0, 1, 0], [0, 0, 0], [0, 0, -1]]", B="[[0], [1], [0]]", poles="[-1]"),
     f": {S}: poles: expected 2 poles (the controllable part: 2 of 3 states) or 3, got 1"),
    ("poles-and-pole-sets", model(pole_sets="[[-1, -2, -3, -4]]"),
     f": {IN}: pole_sets: give either poles or pole_sets, not both"),
    ("no-poles", model(poles=None),
     f": {IN}: poles: missing (give the desired poles: poles = [...] or pole_sets = [[...], "
     f"...])"),
    # --- B not of full column rank ---------------------------------------------------------
    ("B-rank-deficient", system(A="[[0, 1, 0], [0, 0, 1], [0, 0, 0]]",
                                B="[[1, 2], [1, 2], [0, 0]]", poles="[-1, -2, -3]"),
     f": {S}: B: must have full column rank 2, has rank 1 (drop the dependent inputs)"),
    ("B-wider-than-A", system(A="[[0]]", B="[[1, 2]]", poles="[-1]"),
     f": {S}: B: has more inputs (2) than states (1)"),
    # --- the model list --------------------------------------------------------------------
    ("empty-file", "", ": no models (add a [[model]] table)"),
    ("only-a-comment", "# no models here\n", ": no models (add a [[model]] table)"),
    ("empty-model-array", "model = []\n", ": no models (add a [[model]] table)"),
    ("model-not-a-table", "model = 3\n",
     ": model: expected [[model]] tables (an array of tables)"),
    ("missing-name", model(name=None),
     ": model #1: name: missing (every model needs a name)"),
    ("duplicate-name", model() + model(),
     f": {IN}: name: duplicate model name"),
    ("missing-rotor-parameter", model(viscosity=None),
     f": {IN}: viscosity: missing (a rotor needs INTER parameters 1–8: land_length, radius, "
     f"clearance, attitude_angle, eccentricity, spring_stiffness, mass, viscosity)"),
    ("no-system-at-all", '[[model]]\nname = "III"\npoles = [-1]\n',
     f": {IN}: no system: give the rotor parameters (land_length, radius, …) or the matrices "
     f"A and B"),
]


def snapshot(folder: Path) -> dict[str, bytes | str | None]:
    """Every entry below ``folder``: a file's bytes, a link's target, a folder as None."""
    import os

    return {str(p.relative_to(folder)): (os.readlink(p) if p.is_symlink() else
                                         p.read_bytes() if p.is_file() else None)
            for p in sorted(folder.rglob("*"))}


@pytest.fixture
def out(tmp_path) -> Path:
    """An --out folder holding the report of an earlier run, which must survive untouched."""
    folder = tmp_path / "out"
    folder.mkdir()
    (folder / "thesis1-report.txt").write_text("an earlier report\n")
    (folder / "thesis1-results.json").write_text('{"runs": []}\n')
    return folder


def run_cli(capsys, *argv: str) -> tuple[int, str, str]:
    try:
        rc = main(list(argv))
    except SystemExit as e:          # argparse errors exit through parser.exit
        rc = e.code
    captured = capsys.readouterr()
    return rc, captured.out, captured.err


def assert_refused(rc: int, stdout: str, stderr: str, expected: str) -> None:
    assert rc == 2
    assert stdout == ""
    assert "Traceback" not in stderr
    assert stderr.count("\n") == 1 and stderr.endswith("\n")
    assert stderr == expected + "\n"


@pytest.mark.parametrize("text,message", [c[1:] for c in CATALOG], ids=[c[0] for c in CATALOG])
def test_catalog_run(tmp_path, out, capsys, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    before = snapshot(out)
    rc, stdout, stderr = run_cli(capsys, "run", str(path), "--out", str(out))
    assert_refused(rc, stdout, stderr, f"thesis1: {path}{message}")
    assert snapshot(out) == before


@pytest.mark.parametrize("case", ["syntax-duplicate-key", "unknown-key", "nan-parameter",
                                  "empty-model-array", "duplicate-name"])
def test_catalog_models_command(tmp_path, capsys, case):
    _, text, message = next(c for c in CATALOG if c[0] == case)
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    rc, stdout, stderr = run_cli(capsys, "models", str(path))
    assert_refused(rc, stdout, stderr, f"thesis1: {path}{message}")


def test_catalog_json_format_too(tmp_path, out, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(model(eccentricity="1.0"))
    rc, stdout, stderr = run_cli(capsys, "run", str(path), "--format", "json", "--out", str(out))
    assert_refused(rc, stdout, stderr,
                   f"thesis1: {path}: {IN}: eccentricity: must be in [0, 1), got 1.0")


# --- the command line ----------------------------------------------------------------------

@pytest.fixture
def good(tmp_path) -> Path:
    path = tmp_path / "good.toml"
    path.write_text(model())
    return path


def test_model_not_in_the_file(good, out, capsys):
    before = snapshot(out)
    rc, stdout, stderr = run_cli(capsys, "run", str(good), "--model", "IIII", "--out", str(out))
    assert_refused(rc, stdout, stderr, f"thesis1: {good}: --model: no model named 'IIII' "
                                       f"(models: III) (did you mean 'III'?)")
    assert snapshot(out) == before


def test_model_option_without_a_name(good, capsys):
    rc, stdout, stderr = run_cli(capsys, "run", str(good), "--model")
    assert_refused(rc, stdout, stderr, "thesis1 run: argument --model: expected one argument")


def test_sweep_needs_a_model(good, capsys):
    rc, stdout, stderr = run_cli(capsys, "sweep", str(good), "--param", "mass", "--from", "1",
                                 "--to", "2")
    assert_refused(rc, stdout, stderr,
                   "thesis1 sweep: the following arguments are required: --model")


def test_unknown_method_option(good, out, capsys):
    rc, stdout, stderr = run_cli(capsys, "run", str(good), "--method", "robst", "--out",
                                 str(out))
    assert_refused(rc, stdout, stderr,
                   "thesis1: --method: expected one of luenberger, ackermann, direct, modal, "
                   "robust, output, lqr, got 'robst' (did you mean 'robust'?)")


def test_out_folder_below_a_file(good, tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder\n")
    target = blocker / "results"
    rc, stdout, stderr = run_cli(capsys, "run", str(good), "--out", str(target))
    assert_refused(rc, stdout, stderr,
                   f"thesis1: --out {target}: is inside {blocker}, which is a file, not a "
                   f"folder")
    assert blocker.read_text() == "not a folder\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file", "good.toml"]


def test_out_is_an_existing_file(good, tmp_path, capsys):
    target = tmp_path / "report.txt"
    target.write_text("keep me\n")
    rc, stdout, stderr = run_cli(capsys, "run", str(good), "--out", str(target))
    assert_refused(rc, stdout, stderr,
                   f"thesis1: --out {target}: is a file, not a folder")
    assert target.read_text() == "keep me\n"


def test_file_that_is_not_there(tmp_path, out, capsys):
    path = tmp_path / "missing.toml"
    before = snapshot(out)
    rc, stdout, stderr = run_cli(capsys, "run", str(path), "--out", str(out))
    assert_refused(rc, stdout, stderr, f"thesis1: {path}: no such file")
    assert snapshot(out) == before
    assert not path.exists()


def test_file_that_is_a_folder(tmp_path, capsys):
    rc, stdout, stderr = run_cli(capsys, "run", str(tmp_path))
    assert_refused(rc, stdout, stderr, f"thesis1: {tmp_path}: is a directory, not a models file")


def test_file_that_is_not_text(tmp_path, capsys):
    path = tmp_path / "binary.toml"
    path.write_bytes(b"\xff\xfe[[model]]\n")
    rc, stdout, stderr = run_cli(capsys, "run", str(path))
    assert_refused(rc, stdout, stderr, f"thesis1: {path}:1: byte 0xff at column 1 is not UTF-8; "
                                       f"save the file as UTF-8")


# --- as a real process: the exit status and no traceback ----------------------------------

@pytest.mark.parametrize("case", ["syntax-unclosed-array", "poles-not-conjugate",
                                  "B-rank-deficient"])
def test_catalog_as_a_process(tmp_path, out, case):
    _, text, message = next(c for c in CATALOG if c[0] == case)
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    before = snapshot(out)
    proc = subprocess.run([sys.executable, "-m", "thesis1.cli", "run", str(path), "--out",
                           str(out)], capture_output=True, text=True, timeout=60)
    assert_refused(proc.returncode, proc.stdout, proc.stderr, f"thesis1: {path}{message}")
    assert snapshot(out) == before


# --- atomic output: an interrupted run never leaves half a file ---------------------------

def test_interrupted_write_leaves_the_old_file_and_no_debris(tmp_path, monkeypatch):
    from thesis1.present import files

    target = tmp_path / "thesis1-results.json"
    target.write_text("the complete old results\n")
    real_fdopen = os.fdopen

    class Interrupted(KeyboardInterrupt):
        pass

    def fdopen(fd, *args, **kw):
        f = real_fdopen(fd, *args, **kw)
        real_write = f.write

        def write(text):
            real_write(text[: len(text) // 2])     # half of it reaches the disk …
            f.flush()
            raise Interrupted                       # … then the user presses ^C

        f.write = write
        return f

    monkeypatch.setattr(os, "fdopen", fdopen)
    with pytest.raises(Interrupted):
        files.atomic_write(target, '{"runs": ["new", "and", "long"]}\n')
    monkeypatch.undo()
    assert target.read_text() == "the complete old results\n"
    assert [p.name for p in tmp_path.iterdir()] == ["thesis1-results.json"]


def test_interrupted_run_keeps_every_earlier_output(tmp_path, monkeypatch, capsys):
    """^C while the second trace is being written: the folder keeps the earlier set, every
    file of it as it was, and no temporary file or folder is left behind."""
    from thesis1.present import trace_csv as files

    good = tmp_path / "good.toml"
    good.write_text(model())
    out = tmp_path / "out"
    assert main(["run", str(good), "--out", str(out), "--format", "json"]) == 0
    capsys.readouterr()
    before = snapshot(out)
    calls = {"n": 0}
    real = files.write_trace_csv

    def flaky(resp, f):
        calls["n"] += 1
        if calls["n"] == 2:                 # the second CSV: the report and JSON are staged
            raise KeyboardInterrupt
        real(resp, f)

    monkeypatch.setattr(files, "write_trace_csv", flaky)
    good.write_text(model(poles='[-2, -3, -4, -5]'))
    assert main(["run", str(good), "--out", str(out), "--format", "json"]) == 130
    assert calls["n"] == 2
    assert snapshot(out) == before          # the whole earlier set, nothing new, no debris