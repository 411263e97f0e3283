"""Issue 20 item 7: RUN1/RUN2's sample tables list the window the plots show (not 500 s of
``-190.83e-222``); the whole record stays in the JSON and the CSV."""

from __future__ import annotations

import io
import math
from dataclasses import replace

import numpy as np
import pytest

from thesis1.present.files import write_trace_csv
from thesis1.present.plots import default_window, window_text
from thesis1.present.results import sections, to_json
from thesis1.present.tables import LISTING, ordinal, screen, shown_samples, trace_lines
from thesis1.present.text import run_text
from thesis1.stages import run


def _rows(lines):
    return [x for x in lines[1:] if not x.startswith(" (") and not x.startswith("  all")
            and not x.startswith(" peak")]


def test_run2_of_model_iii_lists_only_the_window_shown(models):
    resp = run(models["III"])["RUN2"]                   # 5001 samples of 0.1 s: 0–500 s
    lo, hi = default_window(resp)
    # the closed loop's slowest pole is −1 (−1 ± 0.5j): 2 % settling 4/1 = 4 s, so the plots
    # show a few settling times, far less than the 500 s record
    assert resp.settling_time == pytest.approx(4.0)
    assert lo == 0.0 and 4.0 < hi < 50.0
    lines = trace_lines(resp, LISTING)
    times = [float(x[:8]) for x in _rows(lines)]
    assert times[0] == 0.0 and times[-1] == pytest.approx(hi)
    assert all(lo <= t <= hi + 1e-9 for t in times)
    inside = int(np.count_nonzero(resp.t <= hi + 1e-9))
    stride = math.ceil((inside - 1) / 50)
    assert len(times) == len(range(0, inside, stride)) + (0 if (inside - 1) % stride == 0 else 1)
    assert (f" (t = {window_text(resp, (lo, hi))}: every {ordinal(stride)} of its {inside} "
            f"samples shown;") in lines
    assert "  all 5001 samples are in the JSON and CSV output)" in lines
    # nothing of the decayed tail (|x| ~ 1e-222 at 500 s) is listed
    values = [abs(float(v)) for x in _rows(lines) for v in x.split()[1:]]
    assert min(v for v in values if v) > 1e-12


def test_the_whole_record_stays_in_the_json_and_the_csv(models):
    resp = run(models["III"])["RUN2"]
    assert len(to_json(resp)["t"]) == 5001 and to_json(resp)["x"].shape == (5001, 4)
    buf = io.BytesIO()
    write_trace_csv(resp, buf)
    assert buf.getvalue().decode().count("\n") == 1 + 5001


def test_the_screen_table_lists_the_same_window(models):
    resp = run(models["III"])["RUN2"]
    lo, hi = default_window(resp)
    lines = trace_lines(resp, screen(70))
    times = [float(x.split()[0]) for x in lines[1:-1]]
    assert times[0] == 0.0 and times[-1] == pytest.approx(hi) and len(times) <= 13
    inside = int(np.count_nonzero(resp.t <= hi + 1e-9))
    assert lines[-1].startswith(f" (t = {window_text(resp, (lo, hi))}: every ")
    assert lines[-1].endswith(f"of its {inside} samples; `w` writes all 5001 as CSV)")


def test_a_window_given_is_the_window_listed(models):
    resp = run(models["III"])["RUN2"]
    lines = trace_lines(resp, replace(LISTING, window=(2.0, 3.0)))
    times = [float(x[:8]) for x in _rows(lines)]
    assert times == pytest.approx(np.arange(20, 31) / 10)      # all 11 samples in 2–3 s
    assert " (t = 2–3 s of 500 s: all 11 of its samples shown;" in lines


def test_a_record_shorter_than_the_window_is_listed_whole(models):
    resp = run(models["III"])["RUN1"]                    # 31 samples, 0.3 s
    assert shown_samples(resp)[3] is True
    lines = trace_lines(resp, LISTING)
    assert len(_rows(lines)) == 31 and not any("every" in x or "t = " in x for x in lines)


def test_the_listing_of_every_bundled_model_lists_windows_only(models):
    """Each RUN1/RUN2 table of the text listing stops at the end of its plot's window."""
    for m in models.values():
        r = run(m)
        text = run_text(r, plots=False)
        for stage in ("RUN1", "RUN2"):
            if stage not in r:
                continue
            resp = r[stage]
            _, hi = default_window(resp)
            trace = next(s for s in sections(resp) if s.kind == "trace").value
            times = [float(x[:8]) for x in _rows(trace_lines(trace, LISTING))]
            assert max(times) <= hi + 1e-9 + 5e-4, (m.name, stage)      # %8.3f rounding
            assert f"{times[-1]:8.3f}" in text
