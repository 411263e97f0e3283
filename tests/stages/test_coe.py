"""COE: the closed loop A + B K checked against the requested poles — what the eigenvalues say, the
thesis's cases placed to 1e-9, the verdicts."""

from __future__ import annotations

import numpy as np

from thesis1.stages import run
from thesis1.present.stage_sections import coe_verdict
from tests.thesis_data import system_model


def test_coe_reports_what_the_eigenvalues_say_and_blocks_do_better(case):
    A, B, poles, r = case
    eig = np.linalg.eigvals(A + B @ r["GAIN"].K)
    worst = max(min(abs(eig - p)) / abs(p) for p in poles)   # nearest: a lower bound
    coe = r["COE"]
    if coe.high_precision:
        # eig's double-precision figure was above 1e-9, so COE judged by the closed loop's
        # eigenvalues in 34 digits: eig's own figure is kept beside it, and bounds it
        assert coe.eig_error >= worst * (1 - 1e-9)
        assert coe.max_pole_error <= coe.eig_error * (1 + 1e-9)
    else:
        assert coe.max_pole_error >= worst * (1 - 1e-9)
    assert (r["COE"].status == "ok") == (r["COE"].max_pole_error <= 1e-9)
    blocks = run(system_model(A, B, poles, desired_form="blocks"))
    assert blocks["COE"].max_pole_error <= max(r["COE"].max_pole_error, 1e-12)


def test_every_bundled_case_places_its_poles(models):
    for model in models.values():
        for k in range(len(model.pole_sets)):
            r = run(model, k + 1)
            assert r.ok and r.error is None, r.label
            coe = r["COE"]
            assert coe.max_pole_error < 1e-9, (r.label, coe.max_pole_error)
            # Independently of COE: each desired pole is an eigenvalue of A + B K to 1e-9.
            Acl = r["ABMAT"].A + r["ABMAT"].B @ r["GAIN"].K
            ev = np.linalg.eigvals(Acl)
            for p in model.pole_sets[k]:
                assert np.min(np.abs(ev - p)) / abs(p) < 1e-9, (r.label, p)
            assert coe.status == "ok" and "match the desired ones" in coe_verdict(coe)
