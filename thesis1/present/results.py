"""One dispatch from a result's type to what the presenters show of it.

A stage or analysis result holds numbers, arrays and its findings (:class:`thesis1.findings.Finding`) only.
What a reader sees of it is made here, by type: :func:`sections` (the blocks under the
Fortran's headings, each a :class:`Section`, for the text listing and the app), :func:`summary`
(one line: what the stage found) and :func:`to_json` (plain data for the JSON document).  A new
result type registers its three presenters in a module of ``thesis1/present/``::

    @sections.register
    def _(result: Freq) -> list[Section]: ...

and that module is imported by ``thesis1/present/__init__.py`` (so that every presenter is
registered before any is used).  The text listing, the JSON writer and the app all call these,
never a method of the result; a type without presenters is a :class:`TypeError` (there is no
fallback: a new result type cannot be shown half-way).

The per-stage presenters: :mod:`thesis1.present.stage_sections` (sections and summaries) and
:mod:`thesis1.present.stage_json` (JSON).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from functools import singledispatch
from typing import Any

from .findings import stopped_text

__all__ = ["Section", "Kind", "Role", "sections", "summary", "to_json", "stage_summary",
           "NoPresenter"]


class Kind(StrEnum):
    """What a section's value is, so a presenter knows how to draw it."""

    MATRIX = "matrix"              # 2-D array
    EIGENVALUES = "eigenvalues"    # complex list, THESIS1's EIGENVALUE NO / RE / IM table
    MODES = "modes"                # list of eigen.Mode
    TRACE = "trace"                # a run1.Response
    CRATE = "crate"                # canonical.Crate
    COEFFICIENTS = "coefficients"  # the damping coefficients, name → number
    SPLANE = "splane"              # poles.SPlane: open-loop, desired and achieved poles
    TEXT = "text"                  # a sentence


class Role(StrEnum):
    """What a section means to the reader: the app colours and the text report marks by it."""

    CONTENT = "content"            # numbers under a Fortran heading
    VERDICT = "verdict"            # a check's answer (COE); ``Section.ok`` says passed or not
    WARNING = "warning"            # digits lost, overflow, coarse sampling …
    NOTE = "note"                  # what the method wants the user to know


@dataclass(frozen=True)
class Section:
    """One printed block of a stage: the Fortran heading and what is under it."""

    heading: str
    value: Any
    kind: Kind = Kind.MATRIX
    role: Role = Role.CONTENT
    ok: bool | None = None

    @classmethod
    def warning(cls, text: str) -> "Section":
        return cls("WARNING", text, Kind.TEXT, Role.WARNING)

    @classmethod
    def note(cls, text: str) -> "Section":
        return cls("NOTE", text, Kind.TEXT, Role.NOTE)


class NoPresenter(TypeError):
    """A result type nobody registered a presenter for."""


def _missing(what: str, result: Any) -> NoPresenter:
    return NoPresenter(f"no {what} presenter is registered for {type(result).__name__} "
                       f"(register one in thesis1/present/, see thesis1.present.results)")


@singledispatch
def sections(result: Any) -> list[Section]:
    """The printed blocks of ``result``, in order, each a heading and what is under it."""
    raise _missing("sections", result)


@singledispatch
def summary(result: Any) -> str:
    """One line saying what the stage found."""
    raise _missing("summary", result)


@singledispatch
def to_json(result: Any) -> dict[str, Any]:
    """``result`` as plain data (numbers, lists, strings) for the JSON document."""
    raise _missing("to_json", result)


def stage_summary(run: Any, stage: str) -> str:
    """One line saying what ``stage`` of ``run`` (a :class:`thesis1.stages.Run`) found, or why
    it was not reached (not escaped: the caller passes it through ``printable``)."""
    if stage in run.skipped:
        return f"{stage}: not run (the model asks for no observer)" if stage == "OBS" \
            else f"{stage}: not run"
    if stage not in run:
        return f"{stage}: not reached" + (f" ({stopped_text(run.error)})" if run.error else "")
    return summary(run[stage])
