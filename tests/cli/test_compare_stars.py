"""The comparison's stars (issue 20, item 7): never on a method whose RUN2 overflowed, and the
settling stated per state (each against its own peak) — Model II's direct design overflows."""

from __future__ import annotations

import math

from thesis1.analysis.compare import compare
from thesis1.present.compare import comparison_json, comparison_text


def test_an_overflowed_run2_is_never_starred(models):
    c = compare(models["II"])
    rows = {r.label: r for r in c.rows}
    direct = rows["direct"]
    assert direct.overflowed and math.isinf(direct.settling_time)
    assert not any(c.is_best(direct, col) for col in ("norm_K", "max_pole_error", "kappa_V",
                                                      "u_peak", "settling_time"))
    # its ‖K‖ is the smallest of all: before the fix it was starred
    assert direct.norm_K < min(r.norm_K for r in c.rows if r is not direct)
    assert c.best["norm_K"] != "direct"
    line = next(ln for ln in comparison_text(c).splitlines() if ln.startswith("  direct "))
    assert "*" not in line
    assert "RUN2 overflowed (never starred): direct" in comparison_text(c)
    j = comparison_json(c)
    jd = next(r for r in j["rows"] if r["method"] == "direct")
    assert jd["overflowed"] is True and jd["settling_per_state"] == [None] * 4


def test_settling_is_per_state(models):
    c = compare(models["III"])
    for r in c.rows:
        if not r.overflowed:
            assert len(r.settling_per_state) == 4
            assert r.settling_time == max(r.settling_per_state)
    assert "each state within 2 % of its own peak" in comparison_text(c)
