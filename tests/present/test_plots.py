"""The plots show what moves (issue 10, items 1–3): the default time window, units and ticks,
legend outside the data, tall panels, the s-plane markers, the sampling warning, the app's
time keys and resizing."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.pilot_helpers import aio
from thesis1 import run
from thesis1.poles import SPlane
from thesis1.present import plots
from thesis1.present.json import dumps, json_document
from thesis1.present.findings import finding_text
from thesis1.stages.run1 import _round_down_125, sampling_warning
from thesis1.step_info import slowest_settling
from thesis1.present.results import sections


def canvases(text: str) -> list[list[str]]:
    """The rows inside each plot frame (between ┌ and └) of a text figure."""
    out, rows, inside = [], [], False
    for line in text.splitlines():
        if "┌" in line:
            inside, rows = True, []
        elif "└" in line and inside:
            inside = False
            out.append(rows)
        elif inside:
            rows.append(line)
    return out


def inner(row: str) -> str:
    """A canvas row without its tick label and frame: what is drawn."""
    start = min(i for i in (row.find(c) for c in "│┤├") if i >= 0)
    return row[start + 1:].rstrip("│┤ ")


# -- item 1: the default window --------------------------------------------------------------

def test_default_run2_window_of_model_iii_ends_within_60_s_and_json_keeps_all_samples(models):
    r = run(models["III"])
    resp = r["RUN2"]
    # the slowest closed-loop pole is -1 ± 0.5j: 2 % settling 4/1 = 4 s; the traces
    # themselves settle in 7.6 s (tests/present/test_plot_axes.py): window 1.5 × 7.6 → 12 s
    slowest = max(np.linalg.eigvals(r["COE"].A_closed).real)
    assert resp.settling_time == pytest.approx(4.0 / -slowest, rel=1e-9)
    assert resp.settling_time == pytest.approx(4.0, rel=1e-9)
    lo, hi = plots.default_window(resp)
    assert (lo, hi) == (0.0, 12.0) and hi <= 60.0
    text = plots.response_figure(resp, title="RUN2 — model III")
    assert text.splitlines()[0] == " RUN2 — model III, 0–12 s of 500 s"
    # the time axis ends at 12 s, not at 500
    tick_rows = [line for line in text.splitlines() if re.fullmatch(r"[\s\d.]+", line)
                 and line.strip()]
    assert tick_rows and all(line.split()[-1] == "12" for line in tick_rows)
    doc = json.loads(dumps(json_document([r])))
    run2 = doc["runs"][0]["stages"]["RUN2"]
    assert len(run2["t"]) == 5001 and run2["t"][-1] == pytest.approx(500.0)
    assert len(run2["x"]) == 5001


def test_second_pole_set_window_follows_its_faster_settling(models):
    resp = run(models["III"], 2)["RUN2"]             # poles -2, -3, -4, -5: 4/2 = 2 s
    assert resp.settling_time == pytest.approx(2.0, rel=1e-9)
    assert plots.default_window(resp) == (0.0, 6.0)
    assert plots.window_text(resp, plots.default_window(resp)) == "0–6 s of 500 s"


def test_run1_window_of_a_record_shorter_than_its_settling_is_the_record(models):
    r = run(models["III"])
    resp = r["RUN1"]
    sigma = max(np.linalg.eigvals(r["ABMAT"].A).real)            # -0.109197
    assert resp.settling_time == pytest.approx(4.0 / -sigma, rel=1e-9)  # 36.6 s
    assert resp.settling_time == pytest.approx(max(r["EIGEN"].settling_times.values()))
    assert plots.default_window(resp) == (0.0, pytest.approx(0.3))      # 30 × 0.01 s
    assert plots.window_text(resp, plots.default_window(resp)) == "0–0.3 s, the whole record"


def test_model_i_run2_window_rounds_up_to_a_round_number(models):
    # Model I set 1: also -1 ± 0.5j → 12 s; a settling time of 3.72 s would give 3 × 3.72 =
    # 11.17 → 12 (1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10^k)
    assert plots.nice_up(11.17) == 12.0 and plots.nice_up(12.0) == 12.0
    assert plots.nice_up(0.301) == 0.4 and plots.nice_up(6.0) == 6.0


def test_a_pole_on_the_imaginary_axis_draws_the_whole_record(models):
    r = run(models["double-integrator"])                  # open loop s² : poles 0, 0
    assert slowest_settling(r["EIGEN"].eigenvalues) == math.inf
    resp = r["RUN1"]
    assert plots.default_window(resp) == (0.0, pytest.approx(resp.t[-1]))


# -- item 1: units, ticks, legend, heights -----------------------------------------------------

@pytest.mark.parametrize("unit, peak, factor, label", [
    ("m", 6.364e-4, 1e6, "µm"), ("m", 0.0009, 1e6, "µm"), ("m", 2e-3, 1e3, "mm"),
    ("m/s", 0.3, 1e3, "mm/s"), ("N", 450.0, 1.0, "N"), ("N", 2.0e4, 1e-3, "kN"),
    ("", 2e-3, 1e3, "×10⁻³"), ("", 5.0, 1.0, ""), ("-", 5e4, 1e-3, "×10³"),
    ("m", 0.0, 1.0, "m"), ("", 0.9998, 1.0, ""), ("N", 950.0, 1e-3, "kN"),
    ("m", 3.2e-47, 1e48, "×10⁻⁴⁸ m"), ("m", 4e12, 1e-12, "×10¹² m"),
])
def test_axis_is_scaled_to_an_si_prefix_or_a_power_of_ten(unit, peak, factor, label):
    f, lab = plots.scaled_unit(unit, peak)
    assert f == pytest.approx(factor) and lab == label
    if peak:                                          # what the axis shows, its top tick
        assert 1.0 <= 1.1 * peak * f < 1000.0      # included (the axis is padded)


def test_ticks_sit_on_a_1_2_5_grid_with_just_the_decimals_needed():
    assert plots.nice_ticks(-0.3, 1.2, 5) == ([0.0, 0.5, 1.0], ["0", "0.5", "1.0"])
    assert plots.nice_ticks(0.0, 12.0, 8) == ([0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0],
                                              ["0", "2", "4", "6", "8", "10", "12"])
    assert plots.nice_ticks(-640.0, 880.0, 4)[1] == ["-500", "0", "500"]


def test_an_axis_with_room_gets_at_least_two_ticks():
    # Model III's s-plane, Im s in ±158 rad/s on 11 rows: 3 asked for gives a step of 200, so
    # only 0 (the open-loop poles at ±141 rad/s could not be read off); the axis asks again
    assert plots.nice_ticks(-158.4, 158.4, 3)[0] == [0.0]
    assert plots.axis_ticks(-158.4, 158.4, 3, 5) == ([-100.0, 0.0, 100.0], ["-100", "0", "100"])
    assert plots.axis_ticks(-0.3, 1.2, 5, 8) == plots.nice_ticks(-0.3, 1.2, 5)   # enough: as is
    assert plots.axis_ticks(-158.4, 158.4, 1, 1) == ([0.0], ["0"])               # no room


def test_panels_carry_units_have_a_legend_outside_the_canvas_and_are_tall(models):
    resp = run(models["III"])["RUN2"]
    text = plots.response_figure(resp, title="RUN2")
    lines = text.splitlines()
    legends = [line for line in lines if line.startswith(" ") and ":   " in line]
    assert [line.split(":")[0].strip() for line in legends] == [
        "displacement (µm)", "velocity (mm/s)", "control effort (N)"]
    # x0 = c (cos φ, 0, sin φ, 0) with c = 0.9 mm, φ = 45°: 636 µm, and within the window the
    # displacement peaks where the data say (the y axis spans it)
    peak_um = float(np.max(np.abs(resp.x[:121, [0, 2]]))) * 1e6
    assert 636.0 < peak_um < 1000.0
    cans = canvases(text)
    assert len(cans) == 3
    for rows in cans:
        assert len(rows) >= 12                        # today's panels were 4–7 rows
        for row in rows:                              # nothing but the traces in the canvas
            assert not re.search(r"[A-Za-z]", inner(row)), row
    # each legend line is directly above its frame
    for i, line in enumerate(lines):
        if line in legends:
            assert "┌" in lines[i + 1]


def test_plain_text_tells_the_traces_apart_by_marker(models):
    text = plots.response_figure(run(models["III"])["RUN2"])
    first = canvases(text)[0]
    drawn = "".join(inner(r) for r in first)
    assert "•" in drawn and re.search("[\u2801-\u28ff]", drawn)   # y in •, x in braille
    assert " displacement (µm):   ⠤⠤ x   •• y" in text


def test_output_panel_draws_the_reference_line(models):
    r = run(models["two-disk"])                       # a step of 1 in the second disk
    resp = r["RUN2"]
    assert "output" in plots.panels(resp)
    text = plots.response_figure(resp, names=["output"])
    assert " output:   ⠤⠤ y1   ── reference" in text
    rows = canvases(text)[0]
    # the reference 1.0 is a full horizontal rule on its row
    ref_rows = [r for r in rows if r.lstrip().startswith("1.0")]
    assert ref_rows and inner(ref_rows[0]).count("─") > 40


def test_explicit_window_and_height_are_kept(models):
    resp = run(models["III"])["RUN2"]
    text = plots.response_figure(resp, window=(100.0, 200.0), height=90)
    assert text.splitlines()[0] == " 100–200 s of 500 s"
    default = min(len(rows) for rows in canvases(plots.response_figure(resp)))
    assert min(len(rows) for rows in canvases(text)) >= default + 5 >= 17


def test_html_keeps_colours_and_escapes(models):
    """rich writes the HTML: plotext's colour 1 (red, the first trace) in rich's default
    terminal palette, 256-colour and true-colour codes, the characters escaped."""
    from rich.terminal_theme import DEFAULT_TERMINAL_THEME as theme

    def span(rgb: str) -> str:
        return f'<span style="color: {rgb}; text-decoration-color: {rgb}">'

    page = plots.response_html(run(models["III"])["RUN2"], title="RUN2 <III>")
    assert page.startswith("<!DOCTYPE html>") and "RUN2 &lt;III&gt;" in page
    red = theme.ansi_colors[1].hex                    # x in red, its legend sample too
    assert page.count(span(red) + "━━</span> x") == 1
    assert "\x1b[" not in page
    assert plots.ansi_to_html("\x1b[38;5;4mab\x1b[0m<c") == \
        f"{span(theme.ansi_colors[4].hex)}ab</span>&lt;c"
    assert plots.ansi_to_html("\x1b[38;5;208mab\x1b[0m") == f"{span('#ff8700')}ab</span>"
    assert plots.ansi_to_html("\x1b[38;2;1;2;3m&\x1b[39m") == f"{span('#010203')}&amp;</span>"
    assert plots.uncolorize("\x1b[38;5;1m⠤⠤\x1b[0m x\x1b[0m") == "⠤⠤ x"



_ANSI_PIECES = ["\x1b", "[", "]", "(", "m", "0", "1", ";", "38", "5", "\\", "\r", "\n", "\x07",
                "\x08", "\x0b", "\x0c", "a", " ", "?", "@", "Z", "_", "~", "K", "é", "⠤",
                "\x1b[0m", "\x1b[38;5;1m", "\x1b[1;4m", "\x1b]8;;http://x\x1b\\", "\x1b[2K"]


@settings(max_examples=400, deadline=None)
@given(st.lists(st.sampled_from(_ANSI_PIECES), max_size=24).map("".join))
def test_uncolorize_is_the_plain_text_rich_reads(text):
    """The regular expression takes out exactly what rich's Text.from_ansi does (escape codes,
    each line's text before its last carriage return, bell, backspace, VT, FF)."""
    from rich.text import Text

    if "\x1b" in text:
        assert plots.uncolorize(text) == Text.from_ansi(text).plain
    else:
        assert plots.uncolorize(text) == text


def test_uncolorize_of_the_listings_figures_is_riches_plain_text(models):
    """Byte for byte on what plotext draws: RUN2's three panels, the s-plane, FREQ's Bode."""
    from rich.text import Text

    from thesis1.present.bode import bode_text

    r = run(models["III"])
    figures = [plots.response_ansi(r["RUN2"], width=100, height=40),
               bode_text(r["FREQ"], width=100, mono=False)]
    for text in figures:
        assert text.count("\x1b[") > 100
        assert plots.uncolorize(text) == Text.from_ansi(text).plain


# -- item 2: the s-plane -----------------------------------------------------------------------

def marker_columns(text: str, marker: str) -> list[int]:
    cols = []
    for rows in canvases(text):
        for r in rows:
            cols += [m.start() for m in re.finditer(re.escape(marker), r)]
    return cols


def test_eigen_and_coe_have_an_splane_section_with_their_poles(models):
    r = run(models["III"])
    (eig_sec,) = [s for s in sections(r["EIGEN"]) if s.kind == "splane"]
    assert eig_sec.value.open_loop == tuple(complex(z) for z in r["EIGEN"].eigenvalues)
    assert eig_sec.value.desired == () and eig_sec.value.achieved == ()
    (coe_sec,) = [s for s in sections(r["COE"]) if s.kind == "splane"]
    v = coe_sec.value
    assert v.open_loop == eig_sec.value.open_loop
    assert v.desired == (-1 + 0.5j, -1 - 0.5j, -1.25, -1.5)
    assert np.allclose(sorted(v.achieved, key=lambda z: (z.real, z.imag)),
                       sorted(np.linalg.eigvals(r["COE"].A_closed),
                              key=lambda z: (z.real, z.imag)))
    assert [name for name, _ in v.groups()] == ["open loop", "desired", "achieved"]


def test_splane_markers_open_loop_desired_achieved_and_on_desired():
    value = SPlane.of(open_loop=[-4 + 3j, -4 - 3j], desired=[-1, -2], achieved=[-1, -3])
    text = plots.splane_figure(value, width=80, height=16)
    assert "x open loop   o desired   + achieved   ⊕ achieved on desired" in text
    assert len(marker_columns(text, "x")) == 2
    (o,), (plus,), (on,) = (marker_columns(text, m) for m in "o+⊕")
    xs = marker_columns(text, "x")
    assert xs[0] == xs[1] < plus < o < on           # -4 < -3 < -2 < -1 across the plane
    # the columns are where Re s says: -1 and -3 are as far from -2 on either side
    assert abs((o - plus) - (on - o)) <= 1


def test_splane_of_model_iii_coe_zooms_on_the_desired_poles(models):
    r = run(models["III"])
    (sec,) = [s for s in sections(r["COE"]) if s.kind == "splane"]
    boxes = plots.splane_boxes(plots.pole_groups(sec.value))
    assert [sub for sub, _ in boxes] == ["", "near the desired poles"]
    zoom = boxes[1][1]
    assert zoom[2] < -0.5 and zoom[3] > 0.5 and zoom[3] < 1.0    # Im ±0.5 in view, not ±141
    text = plots.splane_figure(sec.value)
    whole, near = canvases(text)
    assert sum(inner(r).count("x") for r in whole) == 4          # -0.11±141j, -0.6±141j
    assert sum(inner(r).count("⊕") for r in near) == 4           # placed to 1e-15
    assert sum(inner(r).count("o") + inner(r).count("+") for r in near) == 0


def test_eigen_splane_of_model_iii_shows_four_open_loop_poles_and_no_zoom(models):
    (sec,) = [s for s in sections(run(models["III"])["EIGEN"]) if s.kind == "splane"]
    text = plots.splane_figure(sec.value)
    (plane,) = canvases(text)
    assert sum(inner(r).count("x") for r in plane) == 4
    assert " Im s (rad/s):   x open loop" in text and "Re s (1/s)" in text


# -- item 3: sampling honesty ------------------------------------------------------------------

def test_poles_above_the_nyquist_limit_and_run2_says_so(models):
    # (ε = 0.9999999 used to leave the 141 rad/s modes in place only because its crate search
    # called the rotor partially controllable; issue 19 item 2. Asked for directly here.)
    m = models["III"].with_values(poles=["-1+150j", "-1-150j", -2, -3])
    r = run(m)
    acl = np.linalg.eigvals(r["COE"].A_closed)
    omega = float(np.max(np.abs(acl.imag)))
    assert omega > 140 and 0.1 * omega > math.pi      # beyond π/dt = 31.4 rad/s
    fine = math.pi / (8 * omega)                      # 0.00277 s → 0.002 s
    assert 0.002 <= fine < 0.005
    (w,) = [w for w in r["RUN2"].warnings if w.code == "coarse-sampling"]
    k = int(np.argmax(np.abs(acl.imag)))
    assert w.stage == "RUN2" and w["dt"] == 0.1 and w["aliased"] and w["fine"] == 0.002
    assert w["mode"] == pytest.approx(complex(acl[k].real, omega), rel=1e-9)
    assert w["turn"] == pytest.approx(0.1 * omega, rel=1e-9)
    assert w["nyquist"] == pytest.approx(math.pi / 0.1, rel=1e-15)
    assert w in r.warnings
    # the words, once: the mode, the turn per sample and the Nyquist limit with their figures
    text = finding_text(w, with_stage=True)
    assert text == (f"RUN2: dt = 0.1 s is too coarse for the mode {w['mode'].real:.6g}±"
                    f"{w['mode'].imag:.6g}j (dt·|Im λ| = {w['turn']:.3g} > π/4; beyond the "
                    f"Nyquist limit π/dt = 31.4 rad/s: the samples alias to a slower "
                    f"oscillation); dt ≤ 0.002 s resolves it")
    assert any(s.role == "warning" and s.value == text for s in sections(r["RUN2"]))


def test_well_sampled_closed_loop_has_no_sampling_warning(models):
    r = run(models["III"])                            # |Im λ| = 0.5: 0.05 rad per step
    assert not [w for w in r["RUN2"].warnings if w.code == "coarse-sampling"]


def test_run1_at_thesis_dt_is_coarse_for_141_rad_s_and_says_how_many_samples(models):
    r = run(models["III"])
    (w,) = r["RUN1"].warnings
    omega = float(np.max(np.abs(r["EIGEN"].eigenvalues.imag)))
    assert (w.stage, w.code, w["dt"], w["aliased"], w["fine"]) == ("RUN1", "coarse-sampling",
                                                                   0.01, False, 0.002)
    assert w["turn"] == pytest.approx(0.01 * omega, rel=1e-12) and w["turn"] > math.pi / 4
    assert w["samples"] == pytest.approx(2 * math.pi / (0.01 * omega), rel=1e-12)
    assert w["samples"] < 8
    text = finding_text(w)
    assert f"{w['samples']:.2g} samples per period, fewer than 8" in text
    assert text.endswith("dt ≤ 0.002 s resolves it")
    # Model IV's poles are real: nothing to alias
    assert run(models["IV"])["RUN1"].warnings == ()


@pytest.mark.parametrize("dt, omega, warns", [
    (0.1, 141.42, True), (0.005, 141.42, False), (math.pi / 4 / 100 * 1.001, 100.0, True),
    (math.pi / 4 / 100 * 0.999, 100.0, False), (1.0, 0.0, False),
])
def test_sampling_limit_is_pi_over_4(dt, omega, warns):
    assert bool(sampling_warning("RUN1", dt, np.array([-1 + omega * 1j, -1 - omega * 1j]))) \
        is warns


@pytest.mark.parametrize("x, down", [(0.002777, 0.002), (0.0049, 0.002), (0.0051, 0.005),
                                     (0.01, 0.01), (0.99, 0.5), (1.0, 1.0), (7.0, 5.0)])
def test_suggested_dt_is_rounded_down_to_1_2_5(x, down):
    assert _round_down_125(x) == down


# -- the app: time keys, resizing, the s-plane widget --------------------------------------------

def _demo_app(response, splane=None):
    from textual.app import App
    from textual.containers import VerticalScroll

    from thesis1.app.splane_plot import SPlanePlot
    from thesis1.app.trace_plot import TIME_BINDINGS, TimeAxisKeys, TracePlot

    class Demo(TimeAxisKeys, App):
        BINDINGS = TIME_BINDINGS

        def compose(self):
            with VerticalScroll():
                names = plots.panels(response)
                for i, name in enumerate(names):
                    yield TracePlot(response, name, "RUN2 closed-loop response" if i == 0
                                    else None, share=len(names))
                if splane is not None:
                    yield SPlanePlot(splane)

    return Demo()


@aio
async def test_time_keys_zoom_pan_and_show_the_whole_record(models):
    from thesis1.app.trace_plot import TracePlot

    resp = run(models["III"])["RUN2"]
    app = _demo_app(resp)
    async with app.run_test(size=(100, 40)) as pilot:
        await pilot.pause()
        plots_ = list(app.query(TracePlot))
        assert [p.panel for p in plots_] == ["displacement", "velocity", "effort"]
        first = plots_[0]
        assert first.shown_window == (0.0, 12.0)
        assert "RUN2 closed-loop response, 0–12 s of 500 s" in str(first.border_title)
        assert "displacement (µm):" in str(first.border_title)
        await pilot.press("plus")
        await pilot.pause()
        assert all(p.shown_window == (0.0, 6.0) for p in plots_)     # every panel at once
        await pilot.press("greater_than_sign")
        await pilot.pause()
        assert first.shown_window == (1.5, 7.5)
        await pilot.press("less_than_sign", "less_than_sign")
        await pilot.pause()
        assert first.shown_window == (0.0, 6.0)                       # never before t = 0
        await pilot.press("minus", "minus", "minus")
        await pilot.pause()
        assert first.shown_window == (0.0, 48.0)
        await pilot.press("asterisk")
        await pilot.pause()
        assert all(p.shown_window == (0.0, 500.0) for p in plots_)
        assert "0–500 s, the whole record" in str(first.border_title)
        await pilot.press("greater_than_sign")                        # nothing past the end
        await pilot.pause()
        assert first.shown_window == (0.0, 500.0)
        await pilot.press("asterisk")
        await pilot.pause()
        assert first.shown_window == (0.0, 12.0)                      # back to the default


@aio
async def test_user_window_survives_a_redraw_with_a_new_response(models):
    from thesis1.app.trace_plot import TracePlot, zoom_time

    resp = run(models["III"])["RUN2"]
    app = _demo_app(resp)
    async with app.run_test(size=(100, 40)) as pilot:
        await pilot.pause()
        zoom_time(app.screen, 0.25)
        other = run(models["III"], 2)["RUN2"]
        for p in app.query(TracePlot):
            p.show(other, p.panel, p.title)
        await pilot.pause()
        assert app.query(TracePlot).first().shown_window == (0.0, 3.0)


@aio
async def test_panels_redraw_and_resize_with_the_terminal(models):
    from thesis1.app.trace_plot import TracePlot

    resp = run(models["III"])["RUN2"]
    app = _demo_app(resp)
    async with app.run_test(size=(100, 30)) as pilot:
        await pilot.pause()
        first = app.query(TracePlot).first()
        small, draws = first.size.height, first.draws
        await pilot.resize_terminal(160, 60)
        await pilot.pause()
        assert first.size.height > small + 5           # the panels grew with the screen
        assert first.draws > draws                     # and were drawn again at the new size
        assert first.size.width > 150


@aio
async def test_splane_widget_draws_one_plane_or_two(models):
    from rich.text import Text

    from thesis1.app.splane_plot import PlanePlot, SPlanePlot

    def title(w) -> str:
        return Text.from_markup(w.border_title).plain

    r3, r4 = run(models["III"]), run(models["IV"])
    (coe4,) = [s for s in sections(r4["COE"]) if s.kind == "splane"]
    (eig3,) = [s for s in sections(r3["EIGEN"]) if s.kind == "splane"]
    app = _demo_app(r3["RUN2"], coe4.value)
    async with app.run_test(size=(100, 80)) as pilot:
        await pilot.pause()
        planes = list(app.query(PlanePlot))
        assert [p.subtitle for p in planes] == ["", "near the desired poles"]
        assert title(planes[0]) == "s-plane, Im s (rad/s):  x open loop  ⊕ achieved on desired"
        assert title(planes[1]) == ("s-plane, near the desired poles, Im s (rad/s):  "
                                    "⊕ achieved on desired")
        widget = app.query_one(SPlanePlot)
        widget.show(eig3.value)
        await pilot.pause()
        await pilot.pause()
        planes = list(app.query(PlanePlot))
        assert len(planes) == 1 and title(planes[0]) == "s-plane, Im s (rad/s):  x open loop"
