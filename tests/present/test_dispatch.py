"""The one dispatch from a result's type to its presenters (thesis1.present.results): every
result type the pipeline can return has its sections, summary and JSON registered; a type
without presenters fails loudly; results carry no presentation methods of their own."""

from __future__ import annotations

import dataclasses
import types
import typing

import pytest

from thesis1.analysis.measures import SpeedComparison, SpeedRow
from thesis1.placement.direct import QChoice
from thesis1.placement.result import Placement
from thesis1.present.results import (NoPresenter, Section, sections, stage_summary, summary,
                                     to_json)
from thesis1.stages import PIPELINE, STAGE_NAMES, run
from thesis1.stages.eigen import Mode
from thesis1.stages.run2 import Measures, SpecRow
from thesis1.step_info import SignalMeasures


def _returned_types(fn) -> list[type]:
    """The result classes a stage function is annotated to return (``Obs | None`` → Obs)."""
    hint = typing.get_type_hints(fn)["return"]
    args = typing.get_args(hint) or (hint,)
    return [a for a in args if a is not type(None)]


PIPELINE_TYPES = sorted({t for _, fn in PIPELINE for t in _returned_types(fn)},
                        key=lambda t: t.__name__)
#: What the results hold and the JSON writes inside them, and the analysis results.
NESTED_TYPES = [Mode, Measures, SignalMeasures, SpecRow, Placement, QChoice, SpeedRow,
                SpeedComparison]


def test_the_pipeline_is_annotated_with_its_result_types():
    names = {t.__name__ for t in PIPELINE_TYPES}
    assert len(PIPELINE) == len(STAGE_NAMES) == 14
    assert {"Abmat", "Eigen", "Response", "Com", "Tmat", "Atra", "Seig", "Deig", "Gain", "Obs",
            "Coe", "ClosedLoopResponse", "Freq", "Margins"} == names


@pytest.mark.parametrize("result_type", PIPELINE_TYPES, ids=lambda t: t.__name__)
def test_every_result_type_of_the_pipeline_has_its_three_presenters(result_type):
    for presenter in (sections, summary, to_json):
        registered = presenter.dispatch(result_type)
        assert registered is not presenter.dispatch(object), (presenter.__name__, result_type)


@pytest.mark.parametrize("result_type", NESTED_TYPES, ids=lambda t: t.__name__)
def test_every_nested_and_analysis_result_has_its_json(result_type):
    assert to_json.dispatch(result_type) is not to_json.dispatch(object)


#: The str a result may hold: names and labels — identifiers, units, a method's, a state's or a
#: signal's name, a status or a stability verdict's name — never a sentence.
NAME_FIELDS = {"name", "method", "convention", "form", "status", "stability", "label", "unit",
               "quantity", "signal", "direction", "selection", "model", "param", "objective",
               "grid", "rounding_method"}


def _is_text(hint) -> bool:
    """``str``, ``str | None`` or ``ClassVar[str]`` — a value that is one string (a tuple of
    names such as ``state_labels: tuple[str, ...]`` is labels, not text)."""
    if hint is str:
        return True
    origin = typing.get_origin(hint)
    return origin in (typing.Union, typing.ClassVar, types.UnionType) and \
        any(_is_text(a) for a in typing.get_args(hint))


def _str_members(result_type) -> list[str]:
    """The fields (ClassVars included) and properties of ``result_type`` and its bases that
    are, or return, one str."""
    out = [name for name, hint in typing.get_type_hints(result_type).items() if _is_text(hint)]
    for cls in result_type.__mro__:
        for name, member in vars(cls).items():
            if isinstance(member, property) and \
                    _is_text(typing.get_type_hints(member.fget).get("return")):
                out.append(name)
    return sorted(set(out))


@pytest.mark.parametrize("result_type", PIPELINE_TYPES + NESTED_TYPES, ids=lambda t: t.__name__)
def test_results_are_data_their_only_words_are_names(result_type):
    """Issue 24 §1.2: a result's str fields and properties are names and labels only (its
    words — verdicts, headings, notes — are the presenters'); no presentation method."""
    assert dataclasses.is_dataclass(result_type)
    text = [n for n in _str_members(result_type)
            if n not in NAME_FIELDS]
    assert text == []
    for name in ("sections", "summary", "to_json", "text", "table", "verdict_text"):
        assert not hasattr(result_type, name), (result_type.__name__, name)


def test_the_str_check_sees_a_sentence_field():
    @dataclasses.dataclass(frozen=True)
    class Told:
        name: str
        heading: str

        @property
        def verdict(self) -> str:
            return "said"

    assert _str_members(Told) == ["heading", "name", "verdict"]


def test_a_type_without_presenters_fails_loudly():
    @dataclasses.dataclass(frozen=True)
    class Freq:                                         # a new stage nobody registered
        omega: float

    for presenter, what in ((sections, "sections"), (summary, "summary"),
                            (to_json, "to_json")):
        with pytest.raises(NoPresenter) as e:
            presenter(Freq(1.0))
        assert str(e.value) == (f"no {what} presenter is registered for Freq (register one in "
                                f"thesis1/present/, see thesis1.present.results)")


def test_every_stage_of_every_bundled_run_is_presented(models):
    """Each stage of each bundled model and pole set: sections (typed), a summary naming the
    stage, and JSON data; OBS only where the model asks for an observer."""
    seen = set()
    for m in models.values():
        for k in range(len(m.pole_sets)):
            r = run(m, k + 1)
            for name in r.stage_names:
                result = r[name]
                seen.add(type(result))
                secs = sections(result)
                assert secs and all(isinstance(s, Section) for s in secs)
                assert summary(result).startswith(f"{name}: ")
                assert stage_summary(r, name) == summary(result)
                assert isinstance(to_json(result), dict)
    assert seen == set(PIPELINE_TYPES)


def test_stage_summary_says_why_a_stage_is_missing(models):
    r = run(models["III"])
    assert stage_summary(r, "OBS") == "OBS: not run (the model asks for no observer)"
    stopped = run(models["III"], until="GAIN")
    assert stage_summary(stopped, "COE") == "COE: not reached"
