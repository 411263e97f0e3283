"""w and plotter output in the app (Textual's Pilot): the report, JSON, traces and plots written to
one consistent set, and the toast that says where.

Expected numbers come from the thesis (Table 4.1.1, the Fortran's labels) or are recomputed
here independently of thesis1.bearing (eq. 3.3, 3.4, 3.12 and eq. 4.2 by hand) or by the engine
on the model the edit should have produced, never copied from the app's own output.
"""

from __future__ import annotations

import pytest

from tests.pilot_helpers import aio, settle as _settle, toasts

pytest.importorskip("textual")

from tests.app.app_helpers import (  # noqa: E402
    new_app as _app, running as _running, thesis_models as _models, value_shown as _value_shown)


# -- w and plotter output -----------------------------------------------------------------------

def _run_files() -> list[str]:
    """The traces and, in every kind plotter output writes (svg and png with matplotlib), the
    plots of Model III's first pole set."""
    from thesis1.present.figures import figure_kinds

    return sorted(f"III-set1-run{k}.{kind}" for k in (1, 2) for kind in ("csv",) + figure_kinds())


RUN_FILES = set(_run_files())


def _latest(out):
    """The set ``out/latest`` names."""
    return out / (out / "latest").read_text().strip()


@aio
async def test_w_writes_the_report_traces_and_plots_and_says_where(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    models = [m.with_values(run2={"steps": 300}) if m.name == "III" else m for m in _models()]
    app = _app(models, outdir="out")
    async with _running(app, (100, 30)) as pilot:
        assert _value_shown(app, "15") == "no"
        await pilot.press("w")
        await _settle(app, pilot)
        folder = _latest(tmp_path / "out")
        written = sorted(p.name for p in folder.iterdir() if not p.name.startswith("."))
        assert RUN_FILES <= set(written)                                 # plots included
        assert {"thesis1-report.txt", "thesis1-results.json"} <= set(written)
        note = next(m for m in toasts(app) if "wrote" in m)
        assert note.endswith("to ./out/")
        assert note.startswith(f"wrote {len(written)} files")
    rows = (folder / "III-set1-run1.csv").read_text().splitlines()
    assert rows[0] == "t,x (m),x' (m/s),y (m),y' (m/s)"
    assert len(rows) == 1 + 31            # THESIS1's RUN1: 30 steps of 0.01 s
    assert len((folder / "III-set1-run2.csv").read_text().splitlines()) == 1 + 301


@aio
async def test_switch_15_writes_plots_traces_and_report(tmp_path):
    # 300 RUN2 steps instead of THESIS1's 5000: plotext takes half a minute over those
    models = [m.with_values(run2={"steps": 300}) if m.name == "III" else m for m in _models()]
    app = _app(models, outdir=tmp_path / "out")
    async with _running(app, (100, 30)) as pilot:
        await pilot.press("1", "5", "enter")
        await _settle(app, pilot)
        assert _value_shown(app, "15") == "yes"
    names = sorted(p.name for p in _latest(tmp_path / "out").iterdir())
    assert RUN_FILES <= set(names)
    report = (_latest(tmp_path / "out") / "thesis1-report.txt").read_text()
    assert " 3-CLEARANCE BETWEEN HOUSING AND JOURNAL BEARING : 0.0009 m" in report
    assert " 15-PLOTTER OUTPUT : yes" in report             # the run written is the edited one


@aio
async def test_each_w_writes_one_consistent_set(tmp_path):
    models = [m.with_values(run2={"steps": 300}) for m in _models()]
    app = _app(models, outdir=tmp_path / "out", name="I")
    async with _running(app, (100, 30)) as pilot:
        await pilot.press("w")
        await _settle(app, pilot)
        first = _latest(tmp_path / "out")
        assert (first / "I-set1-run1.csv").exists()
        app.screen.open_model("III")
        await _settle(app, pilot)
        await pilot.press("w")
        await _settle(app, pilot)
    assert _latest(tmp_path / "out") != first and (first / "I-set1-run1.csv").exists()
    names = {p.name for p in _latest(tmp_path / "out").iterdir() if not p.name.startswith(".")}
    assert not any(n.startswith("I-") for n in names)       # model I's files: its own set
    assert RUN_FILES <= names
    report = (_latest(tmp_path / "out") / "thesis1-report.txt").read_text()
    assert " 3-CLEARANCE BETWEEN HOUSING AND JOURNAL BEARING : 0.0009 m" in report   # III
    assert "0.000126" not in report                                                  # not I
