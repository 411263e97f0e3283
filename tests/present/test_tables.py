"""thesis1.present.tables: each kind of section written once, in the listing's look and the
screen's."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from thesis1.present.results import sections
from thesis1 import load_models, run
from thesis1.present.format import eng, fortran_e
from thesis1.present.tables import (LISTING, RENDERERS, coefficient_lines, crate_lines,
                                    eigenvalue_lines, matrix_lines, mode_lines, ordinal, screen,
                                    section_lines, trace_lines)
from thesis1.present.results import Kind
from tests.thesis_data import MODELS_TOML, TABLE_4_1_2, TABLE_4_1_3, hand_A_row, listing_row


@pytest.fixture(scope="module")
def iii():
    return run(load_models(MODELS_TOML)[2], 2)          # Model III, poles −2 … −5


def test_every_kind_has_a_renderer():
    assert set(RENDERERS) == set(Kind)


def test_every_section_of_every_bundled_run_renders_in_both_looks():
    for model in load_models(MODELS_TOML):
        r = run(model)
        for stage in r.stages:
            for section in sections(r[stage]):
                for style in (LISTING, screen(60)):
                    lines = section_lines(section, style)
                    assert lines and all(isinstance(x, str) and "\n" not in x for x in lines)


# -- matrices ------------------------------------------------------------------------------

def test_listing_matrix_is_e15_8_as_the_fortran_format(iii):
    lines = matrix_lines(iii["ABMAT"].A, LISTING)
    # FORMAT(4(1X,E15.8)) after one blank: 1 + 4·16 characters per row
    assert all(len(x) == 1 + 4 * 16 for x in lines)
    # Model III's second row, recomputed from eq. 3.2–3.12 and 4.2 and written by hand as E15.8
    assert lines[1] == listing_row(hand_A_row("III"))
    values = [[float(x[1 + 16 * j: 1 + 16 * (j + 1)]) for j in range(4)] for x in lines]
    assert np.allclose(values, TABLE_4_1_2["III"], atol=1e-3)


def test_listing_matrix_shows_roundoff_as_zero(models):
    # Model I's T-matrix is 25·I; TMAT computes it with entries of 1e-13 … 1e-17
    T = run(models["I"])["TMAT"].T
    assert 0 < np.abs(T - 25 * np.eye(4)).max() < 1e-11
    lines = matrix_lines(T, LISTING)
    expected = [" " + "".join(" " + fortran_e(25.0 if i == j else 0.0) for j in range(4))
                for i in range(4)]
    assert lines == expected


def test_screen_matrix_fits_the_width_and_splits_into_column_blocks(iii):
    Q = iii["COM"].Q                                     # 4 × 8
    lines = matrix_lines(Q, screen(50))
    assert lines[0] == "columns 1–4" and "columns 5–8" in lines
    assert all(len(x) <= 50 for x in lines)
    wide = matrix_lines(Q, screen(200))
    assert "columns" not in wide[0] and len(wide) == 4
    row = wide[1].split()
    assert [float(c) for c in row] == pytest.approx(Q[1], rel=1e-5, abs=1e-300)


def test_screen_matrix_writes_zeros_as_0(iii):
    lines = matrix_lines(iii["ABMAT"].B, screen(80, decimals=3))
    assert [x.split() for x in lines] == [["0", "0"], ["40.000e-03", "0"], ["0", "0"],
                                          ["0", "40.000e-03"]]


# -- eigenvalues and modes ---------------------------------------------------------------------

def test_listing_eigenvalue_table_is_thesis1s(iii):
    lines = eigenvalue_lines(iii["EIGEN"].eigenvalues, LISTING)
    assert lines[0] == " EIGENVALUE NO          RE                IM"
    # FORMAT(10X,I2,2F18.6): the number ends at column 12, RE at 30, IM at 48
    for i, line in enumerate(lines[1:], 1):
        assert len(line) == 48 and int(line[:12]) == i
    got = [complex(float(x[12:30]), float(x[30:48])) for x in lines[1:]]
    assert np.allclose(sorted(got, key=lambda z: (z.real, z.imag)),
                       sorted(TABLE_4_1_3["III"], key=lambda z: (z.real, z.imag)), atol=2e-3)


def test_screen_eigenvalue_table_is_aligned(iii):
    lines = eigenvalue_lines(iii["COE"].eigenvalues, screen(40))
    assert lines[0].split() == ["NO", "RE", "IM"]
    assert [x.split() for x in lines[1:]] == [["1", "-2.000000", "0.000000"],
                                              ["2", "-3.000000", "0.000000"],
                                              ["3", "-4.000000", "0.000000"],
                                              ["4", "-5.000000", "0.000000"]]
    assert len({len(x) for x in lines}) == 1              # right-aligned columns


def test_mode_table_reads_each_mode(models):
    modes = run(models["I"])["EIGEN"].modes
    listing = mode_lines(modes, LISTING)
    assert listing[0] == (f" {'eigenvalue':>26} {'wn (rad/s)':>12} {'zeta':>8} {'T (s)':>10} "
                          f"{'ts 2% (s)':>10}  direction")
    # §4.1.1, Model I: the x pair −39.79 ± 135.7j, ωn = |λ|, ζ = σ/ωn, ts = 4/σ
    lam = complex(modes[0].eigenvalue)
    cells = listing[1].split()
    assert cells[1] == f"{abs(lam):.4g}" and cells[2] == f"{-lam.real / abs(lam):.4g}"
    assert cells[3] == f"{-1 / lam.real:.4g}" and cells[4] == f"{-4 / lam.real:.4g}"
    assert cells[5] == "x" and cells[4] == "0.1005"
    shown = mode_lines(modes, screen(60))
    assert shown[0].split() == ["eigenvalue", "ωn", "rad/s", "ζ", "T", "s", "ts", "2%", "s",
                                "dir"]
    assert shown[3].split()[-1] == "y" and shown[3].split()[4] == "0.07673"


def test_an_infinite_settling_time_is_spelled_out():
    from thesis1.stages.eigen import modes

    (m1, m2) = modes(np.array([[0.0, 1.0], [0.0, 0.0]]), ["x", "x"])   # double integrator
    lines = mode_lines([m1, m2], LISTING)
    assert lines[1].split()[3:5] == ["inf", "inf"] and lines[1].split()[2] == "-"


# -- the crate, the coefficients ---------------------------------------------------------------

def test_crate_lines(iii):
    assert crate_lines(iii["COM"].crate, LISTING) == [
        "           b1   b2", "      I     x    x", "      A     x    x",
        " indices p = (2, 2), n̄ = 4"]
    assert crate_lines(iii["COM"].crate, screen(40)) == crate_lines(iii["COM"].crate, LISTING)


def test_coefficient_lines(iii):
    d = iii["ABMAT"].damping.as_dict()
    listing = coefficient_lines(d, LISTING)
    assert listing[0] == "        **POLAR COORDINATES**      **CARTASIAN COORDINATES**"
    assert listing[1].split() == ["CRR", f"{d['crr']:.8f}", "CXX", f"{d['cxx']:.8f}"]
    shown = coefficient_lines(d, screen(60))
    assert shown[4].split() == ["CSS", eng(d["css"], 3), "CYY", eng(d["cyy"], 3)]


# -- traces ------------------------------------------------------------------------------------

@pytest.mark.parametrize("k, text", [(1, "1st"), (2, "2nd"), (3, "3rd"), (4, "4th"),
                                     (11, "11th"), (12, "12th"), (13, "13th"), (21, "21st"),
                                     (22, "22nd"), (100, "100th"), (111, "111th"),
                                     (455, "455th")])
def test_ordinal(k, text):
    assert ordinal(k) == text


def test_listing_trace_thins_to_about_50_rows(iii):
    resp = iii["RUN2"]                                    # 5001 samples of 0.1 s
    lines = trace_lines(resp, replace(LISTING, window=(0.0, 500.0)))   # the whole record
    assert lines[0] == "      T " + "".join(f"{f'X({i})':>16}" for i in range(1, 5))
    rows = [x for x in lines[1:] if not x.startswith(" (") and not x.startswith(" peak")]
    assert len(rows) == 51                                # every 100th: t = 0, 10, …, 500
    assert [float(x[:8]) for x in rows] == pytest.approx(np.arange(0, 501, 10.0))
    assert [float(v) for v in rows[1].split()[1:]] == pytest.approx(resp.x[100], rel=1e-7)
    assert " (every 100th of 5001 samples shown; all of them are in the JSON and CSV output)" \
        in lines
    peak = [x for x in lines if x.startswith(" peak control effort")][0]
    assert peak == " peak control effort |u|: " + ", ".join(
        f"u{i + 1} = {v:.6g}" for i, v in enumerate(np.abs(resp.u).max(axis=0)))


def test_listing_trace_shows_a_short_record_whole(iii):
    lines = trace_lines(iii["RUN1"], LISTING)             # 31 samples
    assert len(lines) == 1 + 31
    assert not any("every" in x for x in lines)


def test_screen_trace_shows_12_rows_and_the_last_sample(iii):
    resp = iii["RUN2"]
    lines = trace_lines(resp, replace(screen(70), window=(0.0, 500.0)))   # the whole record
    stride = math.ceil(5000 / 11)
    assert lines[-1] == f" (every {ordinal(stride)} of 5001 samples; `w` writes them all as CSV)"
    rows = lines[1:-1]
    assert [float(x.split()[0]) for x in rows] == pytest.approx(
        list(np.arange(0, 5001, stride) * 0.1) + [500.0])
    assert lines[0].split() == ["t", "s", "x", "m", "x'", "m/s", "y", "m", "y'", "m/s"]
    assert all(len(x) <= 70 for x in rows)
