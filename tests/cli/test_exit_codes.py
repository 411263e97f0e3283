"""One rule for exit codes (issue 9.3): 2 = it cannot be run (bad file or value, a method that does
not apply, a wrong pole count — one line naming the field, nothing run or written); 1 = it ran
and a check failed; and the --desired-form option of run and compare."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(sys.executable).parent / "thesis1"
ROOT = Path(__file__).resolve().parents[2]


def thesis1(*args, cwd=None):
    return subprocess.run([str(SCRIPT), *map(str, args)], capture_output=True, text=True,
                          cwd=cwd)


@pytest.mark.parametrize("body,line", [
    ('A = [[0, 1], [0, 0]]\nB = [[0, 1], [1, 0]]\npoles = [-1, -2]\nmethod = "ackermann"\n',
     "model 'x': method: ackermann: single input only (B has m = 2 columns); use method "
     "'direct' (K = q p, §2.3.4) for m > 1"),
    ('A = [[0, 1], [0, 0]]\nB = [[0], [1]]\npoles = [-1, -1]\nmethod = "robust"\n',
     "model 'x': poles: robust: a pole repeated more times than rank B = 1 cannot be placed "
     "(-1 is asked 2 times); use method 'luenberger'"),
    ('A = [[0, 1, 0], [-2, -0.5, 0], [0, 0, -0.7]]\nB = [[0], [1], [0]]\n'
     'poles = [-1, -2, -3, -4]\n',
     "model 'x': poles: expected 2 poles (the controllable part: 2 of 3 states) or 3, got 4"),
    ('A = [[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]]\n'
     'B = [[0], [0], [0], [1]]\npoles = [-1e100, -2e100, -3e100, -4e100]\n',
     "model 'x': poles: the characteristic polynomial of these poles overflows: its "
     "coefficients reach about 1e401, beyond 1e300 (scale time, e.g. ms for s, or give "
     "smaller poles)"),
    ('A = [[0, 0], [0, 0]]\nB = [[0], [1]]\npoles = ["-1+1j", "-1-1j"]\n'
     'desired_form = "blocks"\n',
     "model 'x': poles: 1 of the 2 poles go to the controllable part (1 of 2 states) and the "
     "rest cannot be reached, but that splits the pair -1+1j, -1-1j; give the 1 poles of the "
     "controllable part, or the uncontrollable eigenvalues 0 among the 2"),
])
def test_what_cannot_be_run_is_exit_2_one_line_nothing_written(tmp_path, body, line):
    f = tmp_path / "m.toml"
    f.write_text('[[model]]\nname = "x"\n' + body)
    out_dir = tmp_path / "out"
    r = thesis1("run", f, "--out", out_dir, "--format", "json")
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr == f"thesis1: {f}: {line}\n"
    assert not out_dir.exists()


def test_robust_refusal_is_exit_2_not_a_failed_run_inside_the_json(tmp_path):
    f = tmp_path / "m.toml"
    f.write_text('[[model]]\nname = "x"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n'
                 'poles = [-1, -1]\n')
    r = thesis1("run", f, "--method", "robust", "--format", "json")
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr == (f"thesis1: {f}: model 'x': --method: robust: a pole repeated more "
                        f"times than rank B = 1 cannot be placed (-1 is asked 2 times); use "
                        f"method 'luenberger'; or select other models with --model\n")


def test_a_failed_check_is_exit_1_and_the_run_is_reported(tmp_path):
    f = tmp_path / "m.toml"
    f.write_text('[[model]]\nname = "x"\nA = [[0, 1, 0], [-2, -0.5, 0], [0, 0, -0.7]]\n'
                 'B = [[0], [1], [0]]\npoles = [-3, -4, -5]\n')
    r = thesis1("run", f, "--format", "json")
    assert r.returncode == 1
    run = json.loads(r.stdout)["runs"][0]
    assert run["ok"] is False and run["stages"]["COE"]["status"] == "failed"
    assert run["stages"]["COE"]["unreachable"] == [[-3.0, 0.0]]


def test_desired_form_option_on_run_and_compare():
    r = thesis1("run", ROOT / "data" / "models.toml", "--model", "III", "--desired-form",
                "blocks", "--format", "json")
    assert r.returncode == 0, r.stderr
    for run in json.loads(r.stdout)["runs"]:
        assert run["stages"]["DEIG"]["form"] == "blocks"
        assert run["stages"]["DEIG"]["sizes"] == [2, 2]
        # COE counts a unit roundoff of A, B, K (issue 25 §1): 2e-11 at most here
        assert run["stages"]["COE"]["max_pole_error"] < 1e-10
    both = thesis1("compare", ROOT / "data" / "models.toml", "--model", "III")
    one = thesis1("compare", ROOT / "data" / "models.toml", "--model", "III",
                  "--desired-form", "companion")
    assert "luenberger (blocks)" in both.stdout and "luenberger (blocks)" not in one.stdout
    bad = thesis1("run", ROOT / "data" / "models.toml", "--desired-form", "block")
    assert bad.returncode == 2 and "invalid choice: 'block'" in bad.stderr


def test_traces_beyond_the_cap_are_refused_up_front_with_the_figure(tmp_path):
    """What cannot be bounded is refused before anything runs (issue 12.5): 9e6 RUN2 steps of an
    8-state, 1-input system are 81,001,600 trace values, above the documented 5e7."""
    import numpy as np

    from tests.thesis_data import system_toml

    rng = np.random.default_rng(0)
    A, B = rng.standard_normal((8, 8)), rng.standard_normal((8, 1))
    f = tmp_path / "m.toml"
    f.write_text(system_toml(A, B, -np.arange(1.0, 9), "long") + "run2 = { steps = 9000000 }\n")
    r = thesis1("run", f, "--format", "json", "--out", tmp_path / "out")
    assert r.returncode == 2 and r.stdout == "" and not (tmp_path / "out").exists()
    assert r.stderr == (f"thesis1: {f}: model 'long': run2.steps: 200 RUN1 steps × n = 8 + "
                        f"9000000 RUN2 steps × (n + m) = 9: 81,001,600 trace values (and "
                        f"FREQ's 448,000), more than the 50,000,000 one run may hold; lower "
                        f"steps (raise dt)\n")
    # FREQ on the default grid's 4,000 points at most: 2 loops × 8 × 1 × 4,000 × 7
    assert 2 * 8 * 1 * 4_000 * 7 == 448_000
