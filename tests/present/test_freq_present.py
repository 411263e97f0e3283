"""FREQ's presenters: the sections of the listing and the app, the summary, the JSON keys of the
README, and the Bode / unbalance drawing on a plotext-like object (log ω axis, units)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thesis1.model import parse_models
from thesis1.present.bode import (bode_text, draw_bode_magnitude, draw_bode_phase,
                                  draw_unbalance, log_ticks)
from thesis1.present.json import dumps, json_document
from thesis1.present.results import sections, summary, to_json
from thesis1.present.text import run_text
from thesis1.stages import run

from tests.pilot_helpers import workers_done
from tests.thesis_data import MODEL_III_ROTOR_TOML


@pytest.fixture(scope="module")
def iii():
    m = parse_models(f'[[model]]\nname = "III"\n{MODEL_III_ROTOR_TOML}'
                     'poles = ["-1+0.5j", "-1-0.5j", -1.25, -1.5]\n'
                     'unbalance = { mass_eccentricity = 1e-5 }\n', "m.toml")[0]
    return run(m)


class Recorder:
    """A plotext-like figure that records the calls."""

    def __init__(self):
        self.calls = []

    def __getattr__(self, name):
        def call(*args, **kwargs):
            self.calls.append((name, args, kwargs))
        return call

    def named(self, name):
        return [c for c in self.calls if c[0] == name]


def test_sections_name_the_thesis_equations(iii):
    f = iii["FREQ"]
    blocks = {s.heading: s for s in sections(f)}
    assert "CHARACTERISTIC EQUATION Δ(s) = |sI − A| (EQ. 3.18)" in blocks
    table = next(s.value for h, s in blocks.items() if h.startswith("TRANSFER FUNCTIONS"))
    rows = {line.split()[0]: line for line in table.splitlines()[1:]}
    assert set(rows) == {f"T{i}{j}" for i in range(1, 5) for j in (1, 2)}
    assert rows["T32"].rstrip().endswith("3.21") and rows["T12"].rstrip().endswith("3.20")
    assert "y/U_y" in rows["T32"]
    peaks = blocks["WHAT THE FEEDBACK REMOVES AT EACH RESONANCE (OPEN LOOP)"].value
    t11 = next(line for line in peaks.splitlines() if line.split()[0] == "T11")
    p = next(p for p in f.peaks if p.channel == "T11")
    assert f"{p.reduction_db:.5g}" in t11 and f"{p.omega:.6g}" in t11
    unb = blocks["UNBALANCE RESPONSE (STEADY-STATE ORBIT)"].value
    u = f.unbalance
    assert f"{u.peak_open[0] * 1e6:.4g} µm" in unb
    assert f"{u.force_peak:.5g} N" in unb


def test_summary_names_the_resonance_and_the_unbalance(iii):
    line = summary(iii["FREQ"])
    assert line.startswith("FREQ: ")
    assert "141.42 rad/s" in line and "dB removed by the feedback" in line
    assert "unbalance peak x 257 µm open" in line


def test_json_keys_and_shapes(iii):
    doc = json_document([iii])
    fr = doc["runs"][0]["stages"]["FREQ"]
    N = len(fr["omega"])
    for loop in ("open_loop", "closed_loop"):
        assert np.shape(fr[loop]["magnitude"]) == (4, 2, N)
        assert np.shape(fr[loop]["phase"]) == (4, 2, N)
    assert len(fr["characteristic_polynomial"]) == 5
    assert {"channel", "omega", "magnitude_open", "magnitude_closed",
            "reduction_db"} <= set(fr["peaks"][0])
    u = fr["unbalance"]
    assert np.shape(u["amplitude_open"]) == np.shape(u["amplitude_closed"]) == \
        (2, len(u["speed"]))
    assert isinstance(u["force_peak"], float)
    assert '"FREQ":{"omega":[' in dumps(doc)            # orjson writes it (numpy arrays)
    assert to_json(iii["FREQ"])["grid"] == "default"


def test_log_ticks_are_decades_in_rad_per_s():
    t, labels = log_ticks(0.1118, 1414.2)
    assert labels == ["1", "10", "100", "1000"]
    assert t == pytest.approx([0.0, 1.0, 2.0, 3.0])
    t, labels = log_ticks(2.0, 30.0)          # fewer than two decades: 1-2-5 inside them
    assert labels == ["2", "5", "10", "20"]


def test_bode_magnitude_is_drawn_in_db_against_log_omega(iii):
    f = iii["FREQ"]
    plt = Recorder()
    label = draw_bode_magnitude(plt, f, 2, 1)
    assert label == "|T32 (y/U_y)| (dB re 1 m/N)"
    (_, (x_open, y_open), kw_open), (_, (x_closed, y_closed), kw_closed) = plt.named("plot")
    assert kw_open["color"] != kw_closed["color"]
    assert np.allclose(x_open, np.log10(f.omega))
    assert np.allclose(y_open, 20 * np.log10(np.abs(f.open_loop[2, 1])))
    assert np.allclose(y_closed, 20 * np.log10(np.abs(f.closed_loop[2, 1])))
    assert plt.named("xlabel")[0][1] == ("ω (rad/s)",)
    assert plt.named("xticks")[0][1][1] == ["1", "10", "100", "1000"]
    lo, hi = plt.named("ylim")[0][1]
    assert lo <= min(y_open + y_closed) and hi >= max(y_open + y_closed)
    assert len(plt.named("yticks")[0][1][0]) >= 2


def test_bode_phase_and_unbalance_panels(iii):
    f = iii["FREQ"]
    plt = Recorder()
    assert draw_bode_phase(plt, f, 0, 0) == "phase of T11 (x/U_x) (deg)"
    y = plt.named("plot")[0][1][1]
    assert np.allclose(y, np.degrees(np.unwrap(np.angle(f.open_loop[0, 0]))))
    plt = Recorder()
    assert draw_unbalance(plt, f, 1) == "unbalance amplitude y (µm, log)"
    curves = plt.named("plot")
    assert len(curves) == 2
    assert np.allclose(curves[0][1][1], np.log10(f.unbalance.amplitude_open[1] * 1e6))
    assert np.allclose(curves[1][1][1], np.log10(f.unbalance.amplitude_closed[1] * 1e6))
    assert np.allclose(curves[0][1][0], np.log10(f.unbalance.speed))
    assert plt.named("xlabel")[0][1] == ("Ω (rad/s)",)


def test_listing_draws_the_figures_with_plotext(iii):
    text = run_text(iii, plots=True)
    part = text[text.index(" [FREQ]"):]
    assert "|T11 (x/U_x)| (dB re 1 m/N):" in part and "phase of T32 (y/U_y) (deg):" in part
    assert "unbalance amplitude x (µm, log):" in part and "ω (rad/s)" in part and "Ω (rad/s)" in part
    assert "\x1b[" not in part                         # plain text: markers, no colour codes
    drawn = bode_text(iii["FREQ"], width=80)
    assert max(len(line) for line in drawn.splitlines()) <= 82
    no_plots = run_text(iii, plots=False)
    assert "(dB re 1 m/N):" not in no_plots[no_plots.index(" [FREQ]"):]


def test_stage_view_shows_freq():
    pytest.importorskip("textual")
    from textual.widgets import Static

    from thesis1.app.stage_view import StageView

    m = parse_models(f'[[model]]\nname = "III"\n{MODEL_III_ROTOR_TOML}'
                     'poles = [-2, -3, -4, -5]\n', "m.toml")[0]
    r = run(m)
    view = StageView()
    view.numerical, view.graphical = True, False
    texts = [str(w.content) for w in view.widgets_for(r, "FREQ") if isinstance(w, Static)]
    assert texts[0] == summary(r["FREQ"])
    assert any("TRANSFER FUNCTIONS" in t for t in texts)


def test_thesis1_figures_draw_freq_in_text_and_svg(models):
    from thesis1.analysis.chapter4 import chapter4_runs
    from thesis1.present import figures as F

    figs = F.chapter4_figures(chapter4_runs(list(models.values()), "models.toml"))
    fig = next(f for f in figs if f.number == "freq-III-set1")
    text = F.figure_text(fig)
    assert "|T11 (x/U_x)| (dB re 1 m/N):" in text and "ω (rad/s)" in text
    assert "Figure freq-III-set1  Frequency response of Model III" in text
    pytest.importorskip("matplotlib")
    svg = F.figure_svg(fig)
    assert "ω (rad/s)" in svg and "dB re 1 m/N" in svg and "closed loop" in svg


def test_the_app_shows_freq_with_its_figures():
    pytest.importorskip("textual")
    import asyncio

    from textual.widgets import Static

    from thesis1.app.main import Thesis1App
    from thesis1.app.stage_bar import StageBar
    from thesis1.app.stage_view import StageView
    from thesis1.model import load_models

    from tests.pilot_helpers import until
    from tests.thesis_data import MODELS_TOML

    async def main():
        app = Thesis1App(str(MODELS_TOML), load_models(MODELS_TOML), model_name="III")
        async with app.run_test(size=(120, 40)) as pilot:
            await until(pilot, lambda: app.screen.query(StageView).first().run is not None,
                        what="the first run")
            await pilot.press("left", "left")           # ← from ABMAT: MARGINS, then FREQ
            await workers_done(app)
            await pilot.pause()
            assert app.screen.query_one(StageBar).current == "FREQ"
            view = app.screen.query_one(StageView)
            texts = "\n".join(str(w.render()) for w in view.query(Static))
            assert "TRANSFER FUNCTIONS" in texts
            assert "ω (rad/s)" in texts and "|T11 (x/U_x)| (dB re 1 m/N)" in texts

    asyncio.run(main())


# -- FREQ's findings: the words of each code, once ---------------------------------------------

FREQ_WORDS = {
    ("ill-conditioned", (("loop", "A"), ("omega", 1.0), ("cond", 2.5e12), ("digits", 3),
                         ("singular", False))):
        "jωI − (A) is ill-conditioned at ω = 1 rad/s (condition 2.5e+12): G there has about "
        "3 correct digits",
    ("ill-conditioned", (("loop", "A + B K"), ("omega", 2.0), ("cond", math.inf),
                         ("digits", 0), ("singular", True))):
        "jωI − (A + B K) is ill-conditioned at ω = 2 rad/s (condition inf): singular — a pole "
        "on the imaginary axis; G is not finite there (NaN, null in the JSON)",
    ("polynomial-error", (("error", 3.2e-5), ("states", 12))):
        "the coefficients of T_ij = N_ij/Δ reproduce G(jω) only to 3.2e-05 (relative): "
        "polynomial forms of 12 states lose digits; the frequency response is from the "
        "state-space solve",
    ("grid-misses-peak", (("channel", "T11"), ("omega", 141.42), ("db", 3.14))):
        "the grid steps over the resonance of T11 at 141.42 rad/s: the curve misses its peak "
        "by 3.1 dB (the peak in PEAKS is refined; give more points)",
    ("grid-without-zero-modes", (("count", 2), ("largest", 3.6e-9), ("start", 0.1))):
        "2 mode(s) at zero (|λ| ≤ 3.6e-09, round-off of 0) are left out of the default grid, "
        "which starts at 0.1 rad/s from the modes that are not at zero (a pole at 0: |G| may "
        "grow without bound towards ω = 0)",
    ("coefficients-at-rounding-level", (("loop", "open"), ("powers", (2, 1, 0)))):
        "Δ(s) of the open loop: the coefficient(s) of s^2, s, 1 are shown as 0 — no larger than "
        "what a rounding-level change of A's entries (relative ε) makes of them; so are the "
        "N_ij coefficients below the rounding of their own products",
    ("unconfirmed-maxima", (("loop", "closed"), ("count", 4))):
        "4 local maxima of the closed loop's |G| are not listed: a direct solve at the peak "
        "and at its valleys did not confirm them (a bump of rounding, not a resonance)",
    ("observer-separation", ()):
        "with the observer the closed loop from v to y is the same C(sI − A − BK)⁻¹B: the "
        "estimation error is not excited by v (the separation of §2.1), so its poles do not "
        "appear here",
    ("open-loop-not-stable", (("real", 2.2e-18),)):
        "the open loop is not asymptotically stable (largest Re λ = 2.2e-18): its G(jω) is not "
        "a steady-state response (the closed loop's is what the loop delivers)",
    ("no-open-loop-orbit", ()):
        "the open loop is not asymptotically stable: it has no steady unbalance orbit "
        "(amplitude_open is G(jΩ)'s, not a response)",
    ("closed-loop-not-stable", (("real", 0.5),)):
        "the closed loop is not asymptotically stable (largest Re λ = 0.5): its G(jω) is not a "
        "steady-state response",
    ("unbalance-nondimensional", ()):
        "the unbalance response is given in the physical states (m, N): with states = "
        "\"nondimensional\" it is not computed; run the model with states = \"physical\" for it",
    ("cross-terms-vanish", (("angle_deg", 0.0), ("equation", "3.22"), ("direct", "ss"),
                            ("cxy", 0.0), ("cyx", 0.0), ("reduced_error", 1e-15),
                            ("film", "2pi"))):
        "φ₀ = 0°: the cross damping terms vanish (c_xy = 0, c_yx = 0 N s/m), x and y are "
        "uncoupled: T₃₂ = 1/(M s² + c_ss s + k_s) (eq. 3.22); checked on the grid: T₃₂ agrees "
        "to 1.0e-15 (relative)",
    ("cross-terms-do-not-vanish", (("angle_deg", 90.0), ("equation", "3.23"), ("direct", "rr"),
                                   ("cxy", 12.5), ("cyx", -12.5), ("reduced_error", 0.25),
                                   ("film", "pi"))):
        "φ₀ = 90° with the 180° film: the cross terms do NOT vanish (c_xy = 12.5, c_yx = -12.5 "
        "N s/m: eq. 3.12 gives c_xy = ±c_rs there, and c_rs ≠ 0 for ε > 0); eq. 3.23's "
        "T₃₂ = 1/(M s² + c_rr s + k_s) is off by up to 2.5e-01 (relative) on the grid — it "
        "holds for the 2π film (film = \"2pi\") or ε = 0",
}


@pytest.mark.parametrize("code, values", list(FREQ_WORDS))
def test_the_words_of_each_freq_finding(code, values):
    from thesis1.findings import Finding
    from thesis1.present.findings import finding_text

    f = Finding("FREQ", code, values=dict(values))
    assert finding_text(f) == FREQ_WORDS[(code, values)]
    assert finding_text(f, with_stage=True) == "FREQ: " + FREQ_WORDS[(code, values)]


def test_every_freq_code_the_stage_emits_has_its_words():
    """The codes written in stages/freq.py are those worded here (and registered)."""
    import importlib
    import re
    from pathlib import Path

    from thesis1.present.findings import registered_codes

    stage = importlib.import_module("thesis1.stages.freq")
    source = Path(stage.__file__).read_text(encoding="utf-8")
    emitted = set(re.findall(r'_(?:note|warning)\("([a-z0-9-]+)"', source))
    emitted |= {"cross-terms-vanish", "cross-terms-do-not-vanish"}
    assert emitted == {code for code, _ in FREQ_WORDS}
    assert emitted <= registered_codes()


def test_findings_in_the_listing_and_the_json(models):
    """The two-disk example: its notes as sections of the listing (words from the codes) and
    as {stage, code, severity, message, values} objects in the JSON, no warning."""
    from thesis1.present.findings import finding_text

    r = run(models["two-disk"])
    f = r["FREQ"]
    assert f.warnings == ()
    notes = [s.value for s in sections(f) if s.role.name == "NOTE"]
    assert notes == [finding_text(n) for n in f.notes]
    assert [n.code for n in f.notes] == ["grid-without-zero-modes",
                                         "coefficients-at-rounding-level", "open-loop-not-stable"]
    doc = to_json(f)
    assert doc["warnings"] == []
    first = doc["notes"][0]
    assert set(first) == {"stage", "code", "severity", "message", "values"}
    assert (first["stage"], first["code"], first["severity"]) == \
        ("FREQ", "grid-without-zero-modes", "note")
    assert first["values"] == dict(f.notes[0].values)
    assert first["message"] == finding_text(f.notes[0])
    assert '"code":"grid-without-zero-modes"' in dumps(json_document([r]))


def test_delta_shows_the_zeroed_coefficients_as_zero(models):
    """Two-disk: Δ(s) = s⁴ + 0.1 s³ + s² (the rigid-body mode's s and 1 are round-off)."""
    from thesis1.present.freq import polynomial_text

    f = run(models["two-disk"])["FREQ"]
    block = next(s.value for s in sections(f) if s.heading.startswith("CHARACTERISTIC"))
    assert block.splitlines()[0] == "open loop:   " + polynomial_text(f.characteristic_polynomial)
    assert polynomial_text(f.characteristic_polynomial) == "s⁴ + 0.1 s³ + s²"


def test_the_phase_panel_of_the_two_disk_example_has_its_own_ticks(models):
    """Issue 25 §3: the y ticks of a wide phase range are thesis1's 1-2-5 ticks (plotext's own
    read 381.7, 294.4)."""
    f = run(models["two-disk"])["FREQ"]
    rec = Recorder()
    draw_bode_phase(rec, f, 0, 0, width=80)
    (ticks, labels), _ = rec.named("yticks")[0][1:]
    lo = min(np.nanmin(f.open_phase), np.nanmin(f.closed_phase))
    hi = max(np.nanmax(f.open_phase), np.nanmax(f.closed_phase))
    assert len(ticks) >= 2 and labels == [f"{t:g}" for t in ticks]
    step = ticks[1] - ticks[0]
    assert step in (50.0, 100.0, 200.0, 250.0, 500.0)
    assert all(t % step == 0 for t in ticks) and lo - 0.1 * (hi - lo) <= ticks[0]
