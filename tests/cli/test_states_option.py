"""``thesis1 run --states nondimensional`` (issue 19): every rotor in eq. 3.14's states, from the
command line, as a real process."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from tests.thesis_data import MODELS_TOML


def _json(*extra: str) -> dict:
    res = subprocess.run([sys.executable, "-m", "thesis1.cli", "run", str(MODELS_TOML), "--model",
                          "III", "--format", "json", *extra], capture_output=True)
    assert res.returncode == 0, res.stderr.decode()
    return json.loads(res.stdout)


def _eigenvalues(run: dict) -> np.ndarray:
    return np.sort_complex(np.array([complex(*z) for z in
                                     run["stages"]["EIGEN"]["eigenvalues"]]))


def test_states_nondimensional_from_the_command_line():
    scaled, physical = _json("--states", "nondimensional"), _json()
    for s, p in zip(scaled["runs"], physical["runs"]):
        a = s["stages"]["ABMAT"]
        assert a["states"] == "nondimensional" and p["stages"]["ABMAT"]["states"] == "physical"
        assert a["condition_A_nondimensional"] < 10 < 1e4 < a["condition_A_physical"]
        lam_s, lam_p = _eigenvalues(s), _eigenvalues(p)
        assert np.max(np.abs(lam_s - lam_p) / np.abs(lam_p)) < 1e-12
        # K_physical is the physical design: it places the poles on the physical A, B
        A = np.array(p["stages"]["ABMAT"]["A"])
        B = np.array(p["stages"]["ABMAT"]["B"])
        K = np.array(s["stages"]["GAIN"]["K_physical"])
        got = np.sort_complex(np.linalg.eigvals(A + B @ K))
        want = np.sort_complex(np.array([complex(*z) for z in s["poles"]]))
        assert np.max(np.abs(got - want) / np.abs(want)) < 1e-9
