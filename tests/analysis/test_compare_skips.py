"""A comparison's methods not run, each a Stopped with its code and figures (no bare sentence):
the models file's refusal of a method, a choice of p = rank C poles that would split a pair, a
variant the models file's checks refuse, and their JSON objects."""

from __future__ import annotations

import json

import numpy as np

from thesis1.analysis.compare import compare, model_refused
from thesis1.findings import Stopped
from thesis1.model import ModelError
from thesis1.present.compare import comparison_json, comparison_text
from thesis1.present.findings import finding_line, finding_text

from tests.thesis_data import system_model


def test_output_feedback_is_skipped_when_p_poles_would_split_a_pair():
    """z'' = u with y = z: p = rank C = 1, and the poles −1 ± 1j are one pair — no single
    pole can be given to u = k₀ y without splitting it."""
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    poles = [complex(-1, 1), complex(-1, -1)]
    model = system_model(A, B, poles, C=[[1.0, 0.0]])
    c = compare(model, methods=("luenberger", "output"))
    why = c.skipped["output"]
    assert isinstance(why, Stopped)
    assert (why.stage, why.code, why["p"]) == ("MODEL", "output-splits-a-pair", 1)
    assert why["poles"] == tuple(poles)
    assert [r.method for r in c.rows] == ["luenberger", "luenberger"]
    text = comparison_text(c)
    assert f"    output: {finding_line(why)}" in text.splitlines()
    doc = json.loads(json.dumps(comparison_json(c)))
    assert doc["skipped"]["output"] == {"stage": "MODEL", "code": "output-splits-a-pair",
                                        "message": finding_text(why)}


def test_a_method_the_models_file_refuses_is_skipped_with_its_figures():
    """ackermann on two inputs: the models file's own check, as data (m and the poles)."""
    A = np.diag([-1.0, -2.0])
    B = np.eye(2)
    model = system_model(A, B, [-3.0, -4.0])
    c = compare(model, methods=("ackermann", "direct"))
    why = c.skipped["ackermann"]
    assert (why.stage, why.code, why["method"], why["m"]) == \
        ("MODEL", "method-not-applicable", "ackermann", 2)
    assert why["poles"] == (-3 + 0j, -4 + 0j)
    assert [r.method for r in c.rows] == ["direct"]


def test_a_model_error_becomes_a_model_refused_stop():
    e = ModelError("output: needs the output matrix C", field="method", model="s")
    s = model_refused(e)
    assert (s.stage, s.code, s["field"], s["reason"]) == \
        ("MODEL", "model-refused", "method", "output: needs the output matrix C")
