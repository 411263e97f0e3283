"""``thesis1 figures``: every figure of chapter 4 with the thesis's captions, the files written
(text and HTML always, SVG and PNG with matplotlib), bad input refused, plotter output's kinds."""

from __future__ import annotations

import io

import numpy as np
import pytest

from thesis1 import load_models, run
from thesis1.analysis.chapter4 import chapter4_runs
from thesis1.cli import main
from thesis1.present import figures as F
from thesis1.present.stage_sections import coe_verdict
from tests.present.test_plots import canvases, inner
from tests.thesis_data import MODELS_TOML

# The thesis's list of figures (chapter 4), as printed there.
THESIS_LIST = """\
Figure 4.1.1	Eigenvalues of selected models.
Figure 4.1.2	Free response of Model I in the x-direction
Figure 4.1.3	Free response of Model I in the y-direction
Figure 4.1.4	Free response of Model II in the x-direction
Figure 4.1.5	Free response of Model II in the y-direction
Figure 4.1.6	Free response of Model III in the x-direction
Figure 4.1.7	Free response of Model III in the y-direction
Figure 4.1.8	Free response of Model IV in the x-direction
Figure 4.1.9	Free response of Model IV in the y-direction
Figure 4.1.10	Closed - loop response of Model III in the x-direction respect to the desired first set of eigenvalues.
Figure 4.1.11	Closed - loop response of Model III in the y-direction respect to the desired first set of eigenvalues.
Figure 4.1.12	Closed - loop response of Model III in the x-direction respect to the desired second set of eigenvalues.
Figure 4.1.13	Closed - loop response of Model III in the y-direction respect to the desired second set of eigenvalues.
"""  # noqa: E501


def run_cli(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def chapter4():
    return F.chapter4_figures(chapter4_runs(load_models(MODELS_TOML), str(MODELS_TOML)))


def test_every_figure_of_chapter_4_with_the_thesis_caption(chapter4):
    expected = [line.split("\t") for line in THESIS_LIST.splitlines()]
    assert [(f"Figure {f.number}", f.caption) for f in chapter4[:13]] == \
        [(a, b) for a, b in expected]
    assert [f.heading for f in chapter4[:13]] == [f"{a}  {b}" for a, b in expected]
    # then FREQ's figure of Model III for each pole set (§3.2.4; not a figure of the thesis)
    assert [f.number for f in chapter4[13:]] == ["freq-III-set1", "freq-III-set2"]


def test_figure_4_1_1_has_one_s_plane_per_model_with_its_eigenvalues(chapter4, models):
    fig = chapter4[0]
    assert [p.title for p in fig.panels] == ["MODEL I", "MODEL II", "MODEL III", "MODEL IV"]
    for p, name in zip(fig.panels, ("I", "II", "III", "IV")):
        A = run(models[name])["ABMAT"].A
        assert np.allclose(sorted(p.value.open_loop, key=lambda z: (z.real, z.imag)),
                           sorted(np.linalg.eigvals(A), key=lambda z: (z.real, z.imag)))
    text = F.figure_text(fig)
    assert text.rstrip().endswith("Figure 4.1.1  Eigenvalues of selected models.")
    # Models I–III: four distinct poles each, four x on the plane (Table 4.1.3)
    planes = canvases(text)
    assert len(planes) == 4
    for plane in planes[:3]:
        assert sum(inner(row).count("x") for row in plane) == 4


def test_direction_figures_draw_that_direction_only(chapter4):
    by = {f.number: f for f in chapter4}
    (x,) = by["4.1.2"].panels
    (y,) = by["4.1.3"].panels
    assert x.states == (0, 1) and y.states == (2, 3)          # x, x' and y, y'
    assert x.response.name == "RUN1" and by["4.1.10"].panels[0].response.name == "RUN2"
    text = F.figure_text(by["4.1.3"])
    assert " displacement (µm):   ⠤⠤ y" in text and "velocity" in text
    assert "⠤⠤ x" not in text
    # the window: 1.5 × the response's own settling (about the thesis's 0.102 s) → 0.2 s
    assert "RUN1 — model I, y-direction, free response, 0–0.2 s of 0.3 s" in text


def test_closed_loop_figures_open_on_three_settling_times(chapter4):
    by = {f.number: f for f in chapter4}
    assert "pole set 1, 0–12 s of 500 s" in F.figure_text(by["4.1.10"])     # -1 ± 0.5j: 4 s
    assert "pole set 2, 0–6 s of 500 s" in F.figure_text(by["4.1.13"])      # -2: 2 s
    assert by["4.1.10"].notes == () and by["4.1.10"].ok


def test_free_responses_carry_the_sampling_warning_as_a_note(chapter4):
    by = {f.number: f for f in chapter4}
    assert any("RUN1: dt = 0.01 s is too coarse" in n for n in by["4.1.6"].notes)
    assert by["4.1.8"].notes == ()                    # Model IV: real poles
    assert "\n note: RUN1: dt = 0.01 s is too coarse" in F.figure_text(by["4.1.6"])
    assert "<p class=\"note\">note: RUN1: dt = 0.01 s" in F.figure_html(by["4.1.6"])


def test_figures_command_writes_text_html_and_an_index(capsys, tmp_path, monkeypatch):
    monkeypatch.setattr(F, "matplotlib_available", lambda: False)
    out = tmp_path / "figs"
    code, stdout, stderr = run_cli(capsys, "figures", str(MODELS_TOML), "--out", str(out))
    assert code == 0
    names = sorted(p.name for p in out.iterdir())
    expected = sorted([f"fig-4.1.{i}.{k}" for i in range(1, 14) for k in ("txt", "html")]
                      + [f"fig-freq-III-set{s}.{k}" for s in (1, 2) for k in ("txt", "html")]
                      + ["index.html"])
    assert names == expected
    assert stderr == "thesis1: SVG and PNG need matplotlib: pip install 'thesis1[figures]'\n"
    lines = stdout.splitlines()
    assert lines[0] == "Figure 4.1.1  Eigenvalues of selected models."
    assert lines[1] == f"    {out}/fig-4.1.1.{{txt,html}}"
    assert lines[-1] == f"index: {out}/index.html"
    txt = (out / "fig-4.1.12.txt").read_text()
    assert "Figure 4.1.12  Closed - loop response of Model III in the x-direction respect to " \
           "the desired second set of eigenvalues." in txt
    page = (out / "fig-4.1.12.html").read_text()
    assert page.startswith("<!DOCTYPE html>") and "Closed - loop response" in page
    index = (out / "index.html").read_text()
    assert index.count("<li>") == 15 and 'href="fig-4.1.13.txt"' in index


def test_figures_command_writes_svg_and_png_with_matplotlib(capsys, tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "figs"
    code, stdout, stderr = run_cli(capsys, "figures", "--out", str(out))    # bundled file
    assert code == 0 and stderr == ""
    assert f"    {out}/fig-4.1.1.{{txt,html,svg,png}}" in stdout.splitlines()
    for i in range(1, 14):
        assert (out / f"fig-4.1.{i}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        svg = (out / f"fig-4.1.{i}.svg").read_text()
        assert svg.lstrip().startswith("<?xml") and "<svg" in svg
    svg = (out / "fig-4.1.10.svg").read_text()
    assert "Closed - loop response of Model III in the x-direction" in svg     # text kept
    assert "0–12 s of 500 s" in svg and "displacement (µm)" in svg
    assert '<img src="fig-4.1.1.svg"' in (out / "index.html").read_text()


def test_a_file_without_model_ii_is_refused_and_nothing_written(capsys, tmp_path):
    f = tmp_path / "m.toml"
    f.write_text(MODELS_TOML.read_text().replace('name = "II"', 'name = "two"', 1))
    have = ", ".join(m.name for m in load_models(f))
    assert have.startswith("I, two, III, IV")
    message = (f"chapter 4's figures need models I, II, III and IV; there is no model II "
               f"(the file has {have})")
    out = tmp_path / "figs"
    code, stdout, stderr = run_cli(capsys, "figures", str(f), "--out", str(out))
    assert code == 2 and stdout == ""
    assert stderr == f"thesis1: {f}: {message}\n"
    assert not out.exists()


def test_model_iii_with_one_pole_set_is_refused(capsys, tmp_path):
    src = MODELS_TOML.read_text()
    # Model III is the third [[model]]; give it only its first pole set
    head, sep, tail = src.partition('name = "III"')
    tail = tail.replace('pole_sets = [["-1+0.5j", "-1-0.5j", -1.25, -1.5], [-2, -3, -4, -5]]',
                        'pole_sets = [["-1+0.5j", "-1-0.5j", -1.25, -1.5]]', 1)
    f = tmp_path / "m.toml"
    f.write_text(head + sep + tail)
    code, stdout, stderr = run_cli(capsys, "figures", str(f), "--out", str(tmp_path / "o"))
    assert code == 2 and stdout == ""
    assert stderr == (f"thesis1: {f}: model 'III': pole_sets: Figs. 4.1.12–4.1.13 need a "
                      f"second pole set; there is 1\n")


def test_a_failed_placement_is_drawn_noted_and_exits_1(capsys, tmp_path, monkeypatch):
    monkeypatch.setattr(F, "matplotlib_available", lambda: False)    # the text figure is read
    src = MODELS_TOML.read_text()
    head, sep, tail = src.partition('name = "III"')
    tail = tail.replace("eccentricity = 0.6", "eccentricity = 0.9999999", 1)
    assert tail != (src.partition('name = "III"')[2])
    f = tmp_path / "m.toml"
    f.write_text(head + sep + tail)
    out = tmp_path / "o"
    code, stdout, _ = run_cli(capsys, "figures", str(f), "--out", str(out))
    r = run([m for m in load_models(f) if m.name == "III"][0])
    assert not r["COE"].ok and code == 1     # ε → 1: COE fails, and the exit code says so
    txt = (out / "fig-4.1.10.txt").read_text()
    # (the rotor is controllable at ε = 0.9999999, issue 19 item 2: K is designed for all four
    # states and misses them by the digits the companion form loses; COE's verdict is noted)
    assert f" note: COE: {coe_verdict(r['COE'])}" in txt
    assert coe_verdict(r["COE"]).startswith("closed-loop eigenvalues do NOT match")


def test_plotter_output_writes_the_same_kinds(models):
    r = run(models["III"])
    writers = F.response_figure_writers(r, "RUN2", "iii-run2", "RUN2 — model III")
    names = [n for n, _ in writers]
    assert names == ["iii-run2." + k for k in F.figure_kinds()]
    files = {}
    for name, write in writers:
        buf = io.BytesIO()
        write(buf)
        files[name.rsplit(".", 1)[1]] = buf.getvalue()
    assert files["txt"].decode().startswith(" RUN2 — model III, 0–12 s of 500 s")
    assert b"control effort (N)" in files["html"]
    if "png" in files:
        assert files["png"][:4] == b"\x89PNG" and b"control effort (N)" in files["svg"]


def test_no_matplotlib_means_text_and_html_only(monkeypatch):
    import builtins

    real = builtins.__import__

    def fake(name, *args, **kwargs):
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ImportError("no matplotlib")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", fake)
    assert not F.matplotlib_available()
    assert F.figure_kinds() == ("txt", "html")
