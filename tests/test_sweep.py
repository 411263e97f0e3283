"""Bearing sweeps: Table 4.1.3 reproduced by a sweep through the clearances of Table 4.1.1,
the eigenvalue branches, the command's output, interruption and its errors."""

from __future__ import annotations

import io
import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from conftest import MODELS_TOML, TABLE_4_1_1, TABLE_4_1_3
from thesis1.cli import main
from thesis1.analysis.sweep import resolve_parameter, sweep, sweep_command, sweep_values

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


def test_interrupted_sweep_keeps_what_was_computed(models):
    def stop_at_three(done, total):
        if done == 3:
            raise KeyboardInterrupt

    result = sweep(models["III"], "viscosity", np.linspace(0.05, 0.2, 10),
                   progress=stop_at_three)
    assert result.interrupted and result.completed == 3 and result.requested == 10
    assert result.eigenvalues.shape == (3, 4)


def args(**kw):
    base = dict(file=str(MODELS_TOML), param="clearance", start=1e-4, stop=1e-3, steps=5,
                log=False, format="text")
    base.update(kw)
    return SimpleNamespace(**base)


def test_command_text_table_and_plot(models, capsys):
    assert sweep_command(models["III"], args(steps=4, start=3e-4, stop=9e-4)) == 0
    out = capsys.readouterr()
    lines = out.out.splitlines()
    assert lines[0] == "Model III: open-loop eigenvalues against clearance (m)"
    assert lines[1].split()[:4] == ["clearance", "Re", "λ1", "Im"]
    assert [float(ln.split()[0]) for ln in lines[2:6]] == pytest.approx([3e-4, 5e-4, 7e-4,
                                                                         9e-4])
    last = [float(v) for v in lines[5].split()[1:]]
    assert_matches_table([complex(last[i], last[i + 1]) for i in range(0, 12, 3)],
                         TABLE_4_1_3["III"])
    assert "Model III: Re λ against clearance" in out.out and "s-plane track" in out.out
    assert out.err == ""                         # no progress bar when stderr is no terminal


def test_command_json(models, capsys):
    assert sweep_command(models["IV"], args(format="json", steps=3, start=6.3e-5,
                                            stop=6.3e-4, log=True)) == 0
    doc = json.loads(capsys.readouterr().out)["sweep"]
    assert doc["param"] == "clearance" and doc["completed"] == 3
    assert doc["values"] == pytest.approx([6.3e-5, math.sqrt(6.3e-5 * 6.3e-4), 6.3e-4])
    first = [complex(*z) for z in doc["eigenvalues"][0]]
    assert_matches_table(first, TABLE_4_1_3["IV"])


def test_command_progress_bar_on_a_terminal(models, capsys, monkeypatch):
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    err = Terminal()
    monkeypatch.setattr("sys.stderr", err)
    assert sweep_command(models["III"], args(steps=60)) == 0
    assert "sweep [" in err.getvalue() and "60/60" in err.getvalue()


def test_command_ctrl_c_prints_what_was_computed(models, capsys, monkeypatch):
    import thesis1.stages as stages

    real_eigen = stages.eigen
    calls = {"n": 0}

    def eigen(ctx):
        calls["n"] += 1
        if calls["n"] == 4:
            raise KeyboardInterrupt
        return real_eigen(ctx)

    monkeypatch.setattr(stages, "eigen", eigen)
    assert sweep_command(models["III"], args(steps=10)) == 130
    out = capsys.readouterr()
    assert out.err == "thesis1: sweep interrupted: 3 of 10 values computed\n"
    assert "(interrupted: 3 of 10 values computed)" in out.out
    lines = out.out.splitlines()
    table = lines[2:lines.index("(interrupted: 3 of 10 values computed)")]
    assert [float(ln.split()[0]) for ln in table] == pytest.approx([1e-4, 2e-4, 3e-4])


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
])
def test_command_bad_input_is_one_line_exit_2(capsys, argv, message):
    assert main(["sweep", str(MODELS_TOML)] + argv) == 2
    captured = capsys.readouterr()
    assert captured.err == f"thesis1: {MODELS_TOML}: {message}\n"
    assert captured.out == ""


def test_sweep_refuses_a_general_system(models):
    with pytest.raises(ValueError, match="is a general"):
        sweep(models["two-disk"], "clearance", [1e-4])
