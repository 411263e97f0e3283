"""The comparison's stars (issue 20, item 7): never on a method whose RUN2 overflowed, and the
settling stated per state (each against its own peak)."""

from __future__ import annotations

import math
from dataclasses import replace

from thesis1.analysis.compare import compare
from thesis1.present.compare import comparison_json, comparison_text


def test_an_overflowed_run2_is_never_starred(models):
    """Model II's direct design used to overflow RUN2; RUN2's Schur-basis propagation (an
    ill-conditioned e^(A dt)) now follows it, so the overflow is made here: the same row with
    its response marked overflowed, as ``_row`` marks it when the trajectory overflows."""
    c = compare(models["II"])
    direct = next(r for r in c.rows if r.label == "direct")
    # its ‖K‖ is the smallest of all: an overflowed direct would win that column
    assert direct.norm_K < min(r.norm_K for r in c.rows if r is not direct and r.competes)
    gone = replace(direct, overflowed=True, settling_time=math.inf,
                   settling_per_state=(math.nan,) * 4)
    c = replace(c, rows=tuple(gone if r is direct else r for r in c.rows))
    assert not any(c.is_best(gone, col) for col in ("norm_K", "max_pole_error", "kappa_V",
                                                    "u_peak", "settling_time"))
    assert c.best["norm_K"] != "direct"
    line = next(ln for ln in comparison_text(c).splitlines() if ln.startswith("  direct "))
    assert "*" not in line
    assert "RUN2 overflowed (never starred): direct" in comparison_text(c)
    jd = next(r for r in comparison_json(c)["rows"] if r["method"] == "direct")
    assert jd["overflowed"] is True and jd["settling_per_state"] == [None] * 4


def test_an_unstable_loop_is_never_starred(models):
    """III-sensors' output feedback places 2 of 4 poles; the other pair lands in Re s > 0
    (COE says so): it is listed but never best — here against THESIS1's method alone (both
    desired forms), so an unstable row would win a column all the more easily."""
    c = compare(models["III-sensors"], methods=("luenberger", "output"))
    assert [r.label for r in c.rows] == ["luenberger", "luenberger (blocks)", "output"]
    out = next(r for r in c.rows if r.label == "output")
    assert not out.stable
    assert not any(c.is_best(out, col) for col in ("norm_K", "max_pole_error", "kappa_V",
                                                   "u_peak", "settling_time"))


def test_settling_is_per_state(models):
    c = compare(models["III"])
    for r in c.rows:
        if not r.overflowed:
            assert len(r.settling_per_state) == 4
            assert r.settling_time == max(r.settling_per_state)
    assert "each state within 2 % of its own peak" in comparison_text(c)
