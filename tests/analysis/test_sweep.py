"""Bearing sweeps: Table 4.1.3 reproduced by a sweep through the clearances of Table 4.1.1,
the stacked A against Table 4.1.2 and eq. 3.4 by hand, the branches against scipy's assignment
solver, the validation of every value (the models file's own messages), the chunks (progress,
Ctrl-C), the command's output and its errors."""

from __future__ import annotations

import dataclasses
import io
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from tests.thesis_data import MODELS_TOML, TABLE_4_1_1, TABLE_4_1_2, TABLE_4_1_3, hand_damping
from thesis1.analysis.sweep import resolve_parameter, sweep, sweep_values
from thesis1.bearing import ROTOR_ARRAY_FIELDS, stacked_state_matrices, state_matrices
from thesis1.cli import main
from thesis1.model import ModelError
from thesis1.present.sweep import sweep_json, sweep_table

CLEARANCES = [TABLE_4_1_1[name][2] for name in ("I", "II", "III", "IV")]


def assert_matches_table(eigenvalues, printed, tol=0.002):
    """Each printed eigenvalue of Table 4.1.3 has a distinct computed one within ±tol in both
    the real and the imaginary part (the table truncates to three decimals)."""
    remaining = list(eigenvalues)
    for p in printed:
        p = complex(p)
        j = min(range(len(remaining)), key=lambda k: abs(remaining[k] - p))
        z = remaining.pop(j)
        assert abs(z.real - p.real) <= tol and abs(z.imag - p.imag) <= tol, (p, z)


def run_cli(capsys, *args):
    code = main(["sweep", str(MODELS_TOML), *args])
    out, err = capsys.readouterr()
    return code, out, err


# --- the stacked A (eq. 3.2/3.5, 3.12, 4.2) --------------------------------------------------

def test_stacked_A_is_table_4_1_2_and_the_hand_computation(models):
    """One stacked A through the four clearances: Table 4.1.2 as printed (to one unit of its
    third decimal; Model I's A[4,4] is misprinted −423.840 for −429.840) and c_xx, c_xy, c_yy
    of eq. 3.4 and 3.12 recomputed by hand."""
    A, B = stacked_state_matrices(models["III"].rotor, clearance=CLEARANCES)
    assert A.shape == (4, 4, 4) and B.shape == (4, 4, 2)
    for k, name in enumerate(("I", "II", "III", "IV")):
        if name == "II":          # Model II has its own land length, radius and viscosity
            continue
        printed = np.array(TABLE_4_1_2[name])
        if name == "I":
            printed[3, 3] = -429.840
        assert np.allclose(A[k], printed, rtol=0, atol=1e-3)
        cxx, cxy, cyy = hand_damping(name)
        assert A[k, 1, 1] == pytest.approx(-cxx / 25.0, rel=1e-12)
        assert A[k, 1, 3] == A[k, 3, 1] == pytest.approx(-cxy / 25.0, rel=1e-12)
        assert A[k, 3, 3] == pytest.approx(-cyy / 25.0, rel=1e-12)
    assert np.all(B == [[0, 0], [1 / 25.0, 0], [0, 0], [0, 1 / 25.0]])


@pytest.mark.parametrize("film, angle_unit", [("pi", "rad"), ("2pi", "rad"), ("pi", "deg"),
                                              ("2pi", "deg")])
@pytest.mark.parametrize("field", ROTOR_ARRAY_FIELDS)
def test_stacked_A_is_the_scalar_A_at_every_value(models, field, film, angle_unit):
    rotor = dataclasses.replace(models["III"].rotor, film=film, angle_unit=angle_unit)
    base = getattr(rotor, field)
    values = np.linspace(0.05, 0.9, 7) if field == "eccentricity" else \
        np.linspace(0.3, 3.0, 7) * (base or 1.0)
    A, B = stacked_state_matrices(rotor, **{field: values})
    for k, v in enumerate(values):
        A1, B1 = state_matrices(dataclasses.replace(rotor, **{field: float(v)}))
        assert np.allclose(A[k], A1, rtol=1e-14, atol=0) and np.array_equal(B[k], B1)


def test_stacked_A_refuses_an_unknown_field(models):
    with pytest.raises(TypeError, match="not a rotor array field: film"):
        stacked_state_matrices(models["III"].rotor, film=["pi"])


# --- the sweep ---------------------------------------------------------------------------------

def test_clearance_sweep_reproduces_table_4_1_3(models):
    """Models I, III and IV differ only in clearance: one sweep of Model III through the four
    clearances of Table 4.1.1 gives their rows of Table 4.1.3.  Model II also has its own land
    length, radius and viscosity: its row comes from the same sweep of Model II."""
    result = sweep(models["III"], "clearance", CLEARANCES)
    assert result.completed == 4 and not result.interrupted
    assert np.allclose(result.values, CLEARANCES, rtol=0)
    for name, row in zip(("I", "II", "III", "IV"), result.eigenvalues):
        if name != "II":
            assert_matches_table(row, TABLE_4_1_3[name])
    result_II = sweep(models["II"], "clearance", CLEARANCES)
    assert_matches_table(result_II.eigenvalues[1], TABLE_4_1_3["II"])


def test_model_II_is_model_III_at_an_equivalent_clearance(models):
    """A depends on the geometry only through η l³ R / c³ (eq. 3.2): Model II is the Model III
    bearing at c = c_II (η_III l_III³ R_III / (η_II l_II³ R_II))^{1/3}."""
    l2, R2, c2, eta2 = TABLE_4_1_1["II"]
    l3, R3, _, eta3 = TABLE_4_1_1["III"]
    c_equivalent = c2 * (eta3 * l3 ** 3 * R3 / (eta2 * l2 ** 3 * R2)) ** (1 / 3)
    result = sweep(models["III"], 3, [c_equivalent])
    assert result.param == "clearance"
    assert_matches_table(result.eigenvalues[0], TABLE_4_1_3["II"])


def test_each_row_is_the_eigenvalues_of_the_models_own_A(models):
    """Every row against numpy's eigenvalues of the A that the edited model itself builds
    (Model.with_values → its System), value by value."""
    values = sweep_values(5e-5, 1e-3, 37, log=True)
    result = sweep(models["III"], "clearance", values)
    for v, row in zip(values, result.eigenvalues):
        A = models["III"].with_values(clearance=float(v)).system.A
        expected = np.linalg.eigvals(A)
        cost = np.abs(row[:, None] - expected[None, :])
        i, j = linear_sum_assignment(cost)
        assert np.all(cost[i, j] <= 1e-9 * np.abs(expected).max())


def test_branches_are_the_least_distance_assignment(models):
    """From each value to the next, the branch order is an optimal one-to-one assignment:
    its total distance equals the optimum of scipy's linear_sum_assignment."""
    for param, values in (("clearance", sweep_values(5e-5, 1e-3, 300, log=True)),
                          ("viscosity", sweep_values(0.01, 1.0, 300, log=True)),
                          ("spring_stiffness", sweep_values(0.0, 1e6, 300))):
        lam = sweep(models["IV"], param, values).eigenvalues
        for k in range(len(lam) - 1):
            cost = np.abs(lam[k][:, None] - lam[k + 1][None, :])
            i, j = linear_sum_assignment(cost)
            assert np.trace(cost) <= cost[i, j].sum() * (1 + 1e-12) + 1e-12, (param, k)


def test_zeta_and_branches(models):
    values = sweep_values(5e-5, 1e-3, 120, log=True)
    result = sweep(models["III"], "clearance", values)
    lam = result.eigenvalues
    assert result.zeta == pytest.approx(-lam.real / np.abs(lam))
    # the branches do not depend on the step: a sweep four times finer, taken every fourth
    # value, follows each eigenvalue into the same column
    fine = sweep(models["III"], "clearance", sweep_values(5e-5, 1e-3, 4 * 119 + 1, log=True))
    assert np.allclose(fine.eigenvalues[::4], lam, rtol=1e-9, atol=1e-9)
    # small clearance: four real (overdamped) modes, as Model IV; large: lightly damped pairs
    assert np.all(np.abs(lam[0].imag) < 1e-9) and np.all(result.zeta[0] > 0.999)
    assert np.all(np.abs(lam[-1].imag) > 140) and np.all(result.zeta[-1] < 0.01)
    assert np.allclose(values, np.geomspace(5e-5, 1e-3, 120))


def test_the_first_row_is_in_thesis1s_order(models):
    """Slowest first, each pair with +Im first — as EIGEN lists them."""
    row = sweep(models["III"], "clearance", [9e-4, 8e-4]).eigenvalues[0]
    assert np.all(np.diff(-row.real) >= -1e-12)
    assert row[0].imag > 0 and row[1] == row[0].conjugate()


def test_every_inter_parameter_can_be_swept(models):
    for number, name in enumerate(["land_length", "radius", "clearance", "attitude_angle",
                                   "eccentricity", "spring_stiffness", "mass", "viscosity"], 1):
        assert resolve_parameter(number) == name == resolve_parameter(name)
    base = models["III"]
    result = sweep(base, "spring_stiffness", [2.0e5, 8.0e5])
    # with c_xy small, the undamped frequency of both modes is about √(k_s / M)
    assert np.abs(result.eigenvalues[0].imag).max() == pytest.approx(math.sqrt(2e5 / 25),
                                                                     rel=1e-3)
    assert np.abs(result.eigenvalues[1].imag).max() == pytest.approx(math.sqrt(8e5 / 25),
                                                                     rel=1e-3)
    result = sweep(base, "mass", [25.0])
    assert_matches_table(result.eigenvalues[0], TABLE_4_1_3["III"])


# --- every value validated as the models file would --------------------------------------------

@pytest.mark.parametrize("param, values, bad", [
    ("eccentricity", [0.2, 0.5, 1.0, 0.3, 1.5], 1.0),
    ("clearance", [1e-4, 2e-4, -1e-4, 0.0], -1e-4),
    ("spring_stiffness", [1e5, -1.0], -1.0),
    ("viscosity", [0.1, math.nan], math.nan),
    ("mass", [25.0, math.inf], math.inf),
    ("radius", [0.0016, 1e151], 1e151),
    ("clearance", [9e-4, 1e-60], 1e-60),             # A overflows (η l³ R / c³ ≈ 1e174)
    ("mass", [25.0, 1e-200], 1e-200),                # B = 1/M overflows
])
def test_a_bad_value_is_the_models_own_error_and_nothing_runs(models, param, values, bad):
    with pytest.raises(ModelError) as expected:
        models["III"].with_values(**{param: bad})
    calls = []
    with pytest.raises(ModelError) as got:
        sweep(models["III"], param, values, progress=lambda done, total: calls.append(done))
    assert str(got.value) == str(expected.value) and got.value.field == expected.value.field
    assert calls == []


def test_the_error_messages_word_for_word(models):
    cases = [("eccentricity", [0.2, 1.0], "model 'III': eccentricity: must be in [0, 1), got 1.0"),
             ("clearance", [1e-4, 0.0], "model 'III': clearance: must be positive, got 0.0"),
             ("viscosity", [math.nan], "model 'III': viscosity: must be finite, got nan"),
             ("clearance", [1e-60], "model 'III': clearance: 1e-60 m makes the state matrix A "
                                    "overflow (entries beyond 1e+150); check the value and its "
                                    "unit")]
    for param, values, message in cases:
        with pytest.raises(ModelError) as e:
            sweep(models["III"], param, values)
        assert str(e.value) == message


def test_sweep_refuses_a_general_system(models):
    with pytest.raises(ValueError, match="is a general") as e:
        sweep(models["two-disk"], "clearance", [1e-4])
    assert str(e.value) == ("model 'two-disk': is a general (A, B) system: a sweep changes a "
                            "rotor's INTER parameters 1–8")


# --- chunks: progress and Ctrl-C -------------------------------------------------------------

def test_progress_fires_after_each_chunk(models):
    calls = []
    sweep(models["III"], "viscosity", np.linspace(0.05, 0.2, 10),
          progress=lambda done, total: calls.append((done, total)))
    assert calls == [(k, 10) for k in range(1, 11)]          # up to 100 values: one by one
    calls.clear()
    sweep(models["III"], "viscosity", np.linspace(0.05, 0.2, 1000),
          progress=lambda done, total: calls.append((done, total)))
    assert calls == [(k, 1000) for k in range(10, 1001, 10)]  # then about 100 chunks


def test_interrupted_sweep_keeps_what_was_computed(models):
    def stop_at_three(done, total):
        if done == 3:
            raise KeyboardInterrupt

    result = sweep(models["III"], "viscosity", np.linspace(0.05, 0.2, 10),
                   progress=stop_at_three)
    assert result.interrupted and result.completed == 3 and result.requested == 10
    assert result.eigenvalues.shape == (3, 4)


def interrupt_at_eigvals_call(monkeypatch, call: int) -> None:
    """Ctrl-C (KeyboardInterrupt) at the ``call``-th np.linalg.eigvals (a sweep calls it once per
    value, or once per chunk of values)."""
    real = np.linalg.eigvals
    calls = {"n": 0}

    def eigvals(a):
        calls["n"] += 1
        if calls["n"] == call:
            raise KeyboardInterrupt
        return real(a)

    monkeypatch.setattr(np.linalg, "eigvals", eigvals)


def test_interrupt_inside_a_chunk_keeps_the_finished_chunks(models, monkeypatch):
    """Ctrl-C while numpy computes the 6th chunk of 1000 values (10 each): 50 kept, and they
    are the uninterrupted sweep's first 50 rows."""
    values = np.linspace(0.05, 0.2, 1000)
    whole = sweep(models["III"], "viscosity", values)
    interrupt_at_eigvals_call(monkeypatch, 6)
    result = sweep(models["III"], "viscosity", values)
    assert result.interrupted and result.completed == 50
    assert np.array_equal(result.values, values[:50])
    assert np.array_equal(result.eigenvalues, whole.eigenvalues[:50])


# --- presenters and the command ------------------------------------------------------------

def test_table_rows_are_the_sweeps_numbers(models):
    result = sweep(models["III"], "clearance", [3e-4, 9e-4])
    lines = sweep_table(result).splitlines()
    assert lines[0] == "Model III: open-loop eigenvalues against clearance (m)"
    for line, v, lam, z in zip(lines[2:], result.values, result.eigenvalues, result.zeta):
        cells = [float(c) for c in line.split()]
        assert cells[0] == pytest.approx(v, rel=1e-5)
        assert cells[1::3] == pytest.approx(lam.real, abs=1e-6)
        assert cells[2::3] == pytest.approx(lam.imag, abs=1e-6)
        assert cells[3::3] == pytest.approx(z, abs=1e-5)
    assert len(lines) == 4


def test_json_data_are_the_sweeps_arrays(models):
    result = sweep(models["IV"], "clearance", [6.3e-5, 9e-4])
    doc = sweep_json(result)
    assert doc["eigenvalues"].shape == (2, 4, 2) and doc["eigenvalues"].flags.c_contiguous
    assert np.array_equal(doc["eigenvalues"][..., 0] + 1j * doc["eigenvalues"][..., 1],
                          result.eigenvalues)
    assert np.array_equal(doc["zeta"], result.zeta) and doc["completed"] == 2


def test_command_text_table_and_plot(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")                  # the four branches on one row
    code, out, err = run_cli(capsys, "--model", "III", "--param", "clearance", "--from", "3e-4",
                             "--to", "9e-4", "--steps", "4")
    assert code == 0
    lines = out.splitlines()
    assert lines[0] == "Model III: open-loop eigenvalues against clearance (m)"
    assert lines[1].split()[:4] == ["clearance", "Re", "λ1", "Im"]
    assert [float(ln.split()[0]) for ln in lines[2:6]] == pytest.approx([3e-4, 5e-4, 7e-4,
                                                                         9e-4])
    last = [float(v) for v in lines[5].split()[1:]]
    assert_matches_table([complex(last[i], last[i + 1]) for i in range(0, 12, 3)],
                         TABLE_4_1_3["III"])
    assert "Model III: Re λ against clearance" in out and "s-plane track" in out
    assert err == ""                             # no progress bar when stderr is no terminal


def test_command_text_at_80_columns_lists_the_branches_in_blocks(capsys, monkeypatch):
    """COLUMNS=80: one branch a block (14 + 36 columns each), the same numbers as the table in
    one block at 200 columns."""
    argv = ("--model", "III", "--param", "clearance", "--from", "3e-4", "--to", "9e-4",
            "--steps", "4")
    monkeypatch.setenv("COLUMNS", "200")
    wide = run_cli(capsys, *argv)[1].split("\n\n")[0].splitlines()
    monkeypatch.setenv("COLUMNS", "80")
    code, out, _ = run_cli(capsys, *argv)
    assert code == 0 and max(len(line) for line in out.splitlines()) <= 80
    narrow = out.split("\n\n")[0].splitlines()
    assert narrow[0] == wide[0] and len(narrow) == 1 + 4 * (1 + 4)
    for b in range(4):                                    # block b: branch b + 1
        block = narrow[1 + 5 * b: 6 + 5 * b]
        assert block[0].split() == ["clearance", "Re", f"λ{b + 1}", "Im", f"λ{b + 1}",
                                    f"ζ{b + 1}"]
        for row, full in zip(block[1:], wide[2:6]):
            cells = full.split()
            assert row.split() == [cells[0]] + cells[1 + 3 * b: 4 + 3 * b]


def test_command_json(capsys):
    code, out, err = run_cli(capsys, "--model", "IV", "--param", "clearance", "--from",
                             "6.3e-5", "--to", "6.3e-4", "--steps", "3", "--log", "--format",
                             "json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert doc["source"] == str(MODELS_TOML)
    doc = doc["sweep"]
    assert doc["param"] == "clearance" and doc["completed"] == 3 and not doc["interrupted"]
    assert doc["values"] == pytest.approx([6.3e-5, math.sqrt(6.3e-5 * 6.3e-4), 6.3e-4])
    first = [complex(*z) for z in doc["eigenvalues"][0]]
    assert_matches_table(first, TABLE_4_1_3["IV"])
    assert np.array(doc["zeta"]) == pytest.approx(
        -np.array(doc["eigenvalues"])[..., 0] / np.abs(np.array(doc["eigenvalues"]) @ [1, 1j]))


def test_command_progress_bar_on_a_terminal(capsys, monkeypatch):
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    err = Terminal()
    monkeypatch.setattr("sys.stderr", err)
    code, out, _ = run_cli(capsys, "--model", "III", "--param", "clearance", "--from", "1e-4",
                           "--to", "1e-3", "--steps", "60")
    assert code == 0
    assert "sweep" in err.getvalue() and "60/60" in err.getvalue()
    assert err.getvalue().endswith("\x1b[2K")         # the bar erased at the end


def test_command_ctrl_c_prints_what_was_computed(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")                  # the four branches on one row
    interrupt_at_eigvals_call(monkeypatch, 4)
    code, out, err = run_cli(capsys, "--model", "III", "--param", "clearance", "--from", "1e-4",
                             "--to", "1e-3", "--steps", "10")
    assert code == 130
    assert err == "thesis1: sweep interrupted: 3 of 10 values computed\n"
    assert "(interrupted: 3 of 10 values computed)" in out
    lines = out.splitlines()
    table = lines[2:lines.index("(interrupted: 3 of 10 values computed)")]
    assert [float(ln.split()[0]) for ln in table] == pytest.approx([1e-4, 2e-4, 3e-4])


def test_command_ctrl_c_json_says_interrupted(capsys, monkeypatch):
    interrupt_at_eigvals_call(monkeypatch, 3)
    code, out, err = run_cli(capsys, "--model", "III", "--param", "mass", "--from", "10",
                             "--to", "40", "--steps", "5", "--format", "json")
    doc = json.loads(out)["sweep"]
    assert code == 130 and err == "thesis1: sweep interrupted: 2 of 5 values computed\n"
    assert doc["interrupted"] and doc["completed"] == 2 and doc["requested"] == 5
    assert doc["values"] == [10.0, 17.5] and len(doc["eigenvalues"]) == 2


@pytest.mark.parametrize("argv, message", [
    (["--model", "III", "--param", "clearence", "--from", "1e-4", "--to", "1e-3"],
     "model 'III': --param: unknown parameter 'clearence' (did you mean 'clearance'?); INTER "
     "parameters 1–8: land_length, radius, clearance, attitude_angle, eccentricity, "
     "spring_stiffness, mass, viscosity"),
    (["--model", "III", "--param", "clearance", "--from", "1e-4", "--to", "1e-3", "--steps",
      "1"], "model 'III': --steps: expected a whole number of at least 2, got 1"),
    (["--model", "III", "--param", "eccentricity", "--from", "0.2", "--to", "1"],
     "model 'III': --to 1: eccentricity must be in [0, 1), got 1.0"),
    (["--model", "III", "--param", "clearance", "--from", "0", "--to", "1e-3"],
     "model 'III': --from 0: clearance must be positive, got 0.0"),
    (["--model", "III", "--param", "viscosity", "--from", "0", "--to", "1", "--log"],
     "model 'III': --log needs positive --from and --to, got 0 and 1"),
    (["--model", "two-disk", "--param", "clearance", "--from", "1", "--to", "2"],
     "model 'two-disk': --model: is a general (A, B) system: a sweep changes a rotor's INTER "
     "parameters 1–8"),
    (["--model", "III", "--param", "clearance", "--from", "1e-4", "--to", "1e-3", "--steps",
      "100001"], "model 'III': --steps: at most 100000, got 100001"),
])
def test_command_bad_input_is_one_line_exit_2(capsys, argv, message):
    assert main(["sweep", str(MODELS_TOML)] + argv) == 2
    captured = capsys.readouterr()
    assert captured.err == f"thesis1: {MODELS_TOML}: {message}\n"
    assert captured.out == ""


def test_batch_sweep_imports_neither_scipy_nor_textual():
    code = ("import sys; from thesis1.cli import main; "
            f"rc = main(['sweep', {str(MODELS_TOML)!r}, '--model', 'III', '--param', "
            "'clearance', '--from', '1e-4', '--to', '1e-3', '--steps', '200', '--format', "
            "'json']); "
            "print(rc, sorted(m for m in ('scipy', 'textual', 'rich') if m in sys.modules), "
            "file=sys.stderr)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.stderr.strip().splitlines()[-1] == "0 []"
    assert json.loads(res.stdout)["sweep"]["completed"] == 200
