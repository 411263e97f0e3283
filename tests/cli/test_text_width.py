"""Text that fits (issue 28 §3): the listing's plots, matrices and prose within the terminal's
width (COLUMNS, ``--width``, 80 when not a terminal), and the summary that ends every run."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from thesis1.cli import main
from thesis1.model import parse_models
from thesis1.present.tables import listing, matrix_lines
from thesis1.present.text import SummaryRow, fit_lines, summary_text
from thesis1.stages import run
from tests.thesis_data import MODELS_TOML

THESIS1 = Path(sys.executable).parent / "thesis1"


def _thesis1(*argv, columns: str | None) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "COLUMNS"}
    if columns is not None:
        env["COLUMNS"] = columns
    return subprocess.run([str(THESIS1), *map(str, argv)], capture_output=True, text=True,
                          encoding="utf-8", env=env, timeout=300)


@pytest.fixture(scope="module")
def bundled():
    """The bundled models' listing at COLUMNS=80 and their JSON (the runs to summarise)."""
    text = _thesis1("run", MODELS_TOML, columns="80")
    doc = json.loads(_thesis1("run", MODELS_TOML, "--format", "json", columns="80").stdout)
    return text, doc


def test_the_bundled_listing_at_80_columns_has_no_longer_line(bundled):
    res, _ = bundled
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert len(lines) > 1000 and max(len(line) for line in lines) <= 80
    assert max(len(line) for line in lines) == 80          # the plots take the width


def test_the_summary_lists_every_run_with_its_figures(bundled):
    res, doc = bundled
    tail = res.stdout[res.stdout.rindex("\n SUMMARY: "):].strip("\n").splitlines()
    runs = doc["runs"]
    assert tail[0] == f" SUMMARY: {len(runs)} runs, {len(runs)} ok"
    assert tail[1].split() == ["model", "set", "method", "status", "pole", "error",
                               "closed", "loop"]
    assert len(tail) == 2 + len(runs) <= 24                 # one screen
    words = {"asymptotically stable": "stable", "marginally stable": "marginal",
             "unstable": "UNSTABLE"}
    for line, r in zip(tail[2:], runs):
        coe = r["stages"]["COE"]
        assert line.split() == [r["model"], str(r["pole_set"]), r["stages"]["GAIN"]["method"],
                                "ok" if r["ok"] else "FAILED",
                                f"{coe['max_pole_error']:.1e}", words[coe["stability"]]]


def test_width_and_columns_size_the_plots(tmp_path):
    f = tmp_path / "m.toml"
    f.write_text('[[model]]\nname = "s"\nA = [[0, 1], [-2, -3]]\nB = [[0], [1]]\n'
                 'poles = [-1, -2]\ngraphical_output = true\n')
    widths = {}
    for argv, columns in ((["--width", "120"], "60"), ([], "100"), ([], None)):
        res = _thesis1("run", f, *argv, columns=columns)
        assert res.returncode == 0, res.stderr
        widths[(tuple(argv), columns)] = max(len(line) for line in res.stdout.splitlines())
    # --width wins over COLUMNS; COLUMNS is the width; neither and not a terminal: 80
    assert list(widths.values()) == [120, 100, 80]


def test_a_width_out_of_bounds_is_refused(capsys, tmp_path):
    with pytest.raises(SystemExit) as e:
        main(["run", str(MODELS_TOML), "--width", "30"])
    assert e.value.code == 2
    assert capsys.readouterr() == ("", "thesis1 run: argument --width: expected a whole number "
                                       "of columns from 40 to 1000, got '30'\n")


def test_a_wide_matrix_is_listed_in_blocks_of_columns():
    a = np.arange(1.0, 13.0).reshape(2, 6)
    lines = matrix_lines(a, listing(80))
    # 1 + 16 per E15.8 column: four fit in 80
    assert lines == ["  columns 1–4",
                     "   0.10000000E+01  0.20000000E+01  0.30000000E+01  0.40000000E+01",
                     "   0.70000000E+01  0.80000000E+01  0.90000000E+01  0.10000000E+02",
                     "  columns 5–6",
                     "   0.50000000E+01  0.60000000E+01",
                     "   0.11000000E+02  0.12000000E+02"]
    assert matrix_lines(a, listing(200)) == matrix_lines(a, listing(None))   # one block


def test_a_six_state_listing_fits_80_columns():
    n = 6
    A = [[1.0 if j == i + 1 else 0.0 for j in range(n)] for i in range(n)]
    text = (f'[[model]]\nname = "six"\nA = {json.dumps(A)}\nB = '
            f'{json.dumps([[0.0]] * (n - 1) + [[1.0]])}\n'
            f'poles = {json.dumps([-1.0 - k for k in range(n)])}\n')
    from thesis1.present.text import run_text

    r = run(parse_models(text, "six.toml")[0])
    out = run_text(r, False, 80)
    assert max(len(line) for line in out.splitlines()) <= 80
    assert "  columns 1–4" in out and "  columns 5–6" in out


def test_long_lines_wrap_at_spaces_and_lose_nothing():
    line = "   " + " ".join(f"word{i}" for i in range(40))
    out = fit_lines(line, 40).split("\n")
    assert max(len(x) for x in out) <= 40 and len(out) > 1
    assert out[0].startswith("   word0") and all(x.startswith("       ") for x in out[1:])
    assert " ".join(x.strip() for x in out) == line.strip()


def test_the_summary_cuts_a_long_name_to_fit():
    rows = [SummaryRow("m" * 70, 1, "luenberger", "ok", 1.25e-12, "asymptotically stable"),
            SummaryRow("short", 2, "robust", "FAILED", 0.5, "unstable"),
            SummaryRow("stopped-one", 1, "luenberger", "stopped", None, None)]
    out = summary_text(rows, 80).splitlines()
    assert out[0] == " SUMMARY: 3 runs, 1 ok, 2 not"
    assert max(len(x) for x in out) <= 80
    assert out[2].split() == ["m" * (len(out[2].split()[0]) - 1) + "…", "1", "luenberger",
                              "ok", "1.2e-12", "stable"]
    assert out[3].split() == ["short", "2", "robust", "FAILED", "5.0e-01", "UNSTABLE"]
    assert out[4].split() == ["stopped-one", "1", "luenberger", "stopped", "—", "—"]
