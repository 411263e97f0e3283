"""The app's stage panel draws a section by its kind and colours it by its role — never by
its heading — with the tables of thesis1.present.tables."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("textual")

from textual.widgets import Static  # noqa: E402

from thesis1 import load_models, run  # noqa: E402
from thesis1.app.matrix_view import MatrixView  # noqa: E402
from thesis1.app.stage_view import StageView, verdict_class  # noqa: E402
from thesis1.present.format import fit_decimals  # noqa: E402
from thesis1.present.tables import eigenvalue_lines, screen  # noqa: E402
from thesis1.present.results import Kind, Role, Section, sections, summary  # noqa: E402
from tests.thesis_data import MODELS_TOML  # noqa: E402


class Result:
    """A result type of the test's own, with its presenters registered below (as a new stage's
    would be in thesis1/present/)."""

    def __init__(self, sections, ok=True):
        self.shown, self.ok = sections, ok


@sections.register
def _(result: Result):
    return result.shown


@summary.register
def _(result: Result):
    return "GAIN: a summary"


class FakeRun:
    """What StageView reads of a Run: one stage, its summary, no error."""

    error = None
    skipped = ()

    def __init__(self, result):
        self.result = result

    def __contains__(self, stage):
        return stage == "GAIN"

    def __getitem__(self, stage):
        return self.result


def _widgets(sections, ok=True, numerical=True):
    view = StageView()
    view.numerical, view.graphical = numerical, False
    return view.widgets_for(FakeRun(Result(sections, ok)), "GAIN")


def _texts(widgets):
    return [(sorted(w.classes), str(w.content)) for w in widgets if isinstance(w, Static)]


def test_a_warning_is_told_by_its_role_not_its_heading():
    widgets = _widgets([Section("WARNING", "only a note", Kind.TEXT, Role.NOTE),
                        Section("DIGITS LOST", "a warning", Kind.TEXT, Role.WARNING)])
    assert _texts(widgets) == [(["summary"], "GAIN: a summary"),
                               (["heading"], "*** WARNING ***"), (["note"], "only a note"),
                               (["heading"], "*** DIGITS LOST ***"), (["warning"], "a warning")]


def test_a_verdict_comes_first_in_place_of_the_summary():
    passed = Section("ANY HEADING", "all poles placed", Kind.TEXT, Role.VERDICT, ok=True)
    assert _texts(_widgets([Section("K", np.eye(2)), passed]))[0] == \
        (["-ok", "verdict"], "all poles placed")
    lost = Section("Q", "4 digits", Kind.TEXT, Role.VERDICT, ok=False)
    assert verdict_class(lost, Result([], ok=True)) == "verdict -warn"
    assert verdict_class(lost, Result([], ok=False)) == "verdict -bad"
    failed = _texts(_widgets([lost], ok=False))
    assert failed == [(["-bad", "verdict"], "4 digits")]       # as written, not upper-cased


def test_numerical_output_off_keeps_verdicts_warnings_and_notes():
    sections = [Section("K", np.eye(2)), Section("E", [1 + 2j], Kind.EIGENVALUES),
                Section("N", "a note", Kind.TEXT, Role.NOTE),
                Section("W", "a warning", Kind.TEXT, Role.WARNING)]
    widgets = _widgets(sections, numerical=False)
    assert not any(isinstance(w, MatrixView) for w in widgets)
    assert [t for _, t in _texts(widgets)] == ["GAIN: a summary", "*** N ***", "a note",
                                               "*** W ***", "a warning"]


def test_tables_are_the_shared_ones():
    values = [complex(-0.109197, 141.421314), complex(-0.109197, -141.421314)]
    widgets = _widgets([Section("EIGEN SOLUTION", values, Kind.EIGENVALUES)])
    table = [t for cls, t in _texts(widgets) if cls == ["table"]]
    assert table == ["\n".join(eigenvalue_lines(values, screen(20)))]


def test_the_matrices_of_a_panel_share_one_precision():
    r = run(load_models(MODELS_TOML)[2])                    # Model III
    view = StageView()
    widgets = view.widgets_for(r, "ABMAT")
    mats = [w for w in widgets if isinstance(w, MatrixView)]
    assert [m.matrix.shape for m in mats] == [(4, 4), (4, 2)]
    width = 50
    A, B = r["ABMAT"].A, r["ABMAT"].B
    assert fit_decimals(B, width) > fit_decimals(A, width)  # alone, B would get more
    d = fit_decimals(A, width)
    assert mats[0].decimals(width) == mats[1].decimals(width) == d
    assert mats[1].lines(width)[1].split() == [f"{0.04 * 1e3:.{d}f}e-03", "0"]
