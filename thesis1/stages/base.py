"""What every stage shares: the :class:`Context` it reads, the typed :class:`Section` it returns
for the presenters, and :class:`StageError`."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from types import MappingProxyType
from typing import Any, Mapping, TypeVar

import numpy as np

from ..poles import correct_digits
from ..system import System

__all__ = ["Context", "Section", "Kind", "Role", "StageError", "as_lists", "PoleCheck"]


class StageError(RuntimeError):
    """A stage cannot go on (e.g. B̂ singular); the run stops there with this message."""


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


R = TypeVar("R")


@dataclass(frozen=True)
class Context:
    """What a stage sees: the model, its System, the desired poles, and the earlier results.

    ``ctx.get(Com)`` returns COM's result typed (an IDE can follow it); ``ctx["COM"]`` is the
    same by name.
    """

    model: Any
    system: System
    poles: tuple[complex, ...]
    pole_set: int = 1
    results: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))

    def __getitem__(self, stage: str) -> Any:
        return self.results[stage]

    def __contains__(self, stage: str) -> bool:
        return stage in self.results

    def get(self, result_type: type[R]) -> R:
        """The result of the stage whose result class is ``result_type``."""
        return self.results[result_type.name]  # type: ignore[attr-defined]

    def with_result(self, result: Any) -> "Context":
        return Context(self.model, self.system, self.poles, self.pole_set,
                       MappingProxyType({**self.results, result.name: result}))


def as_lists(a: np.ndarray | None) -> list | None:
    """A matrix as JSON's lists of rows (None stays None)."""
    return None if a is None else np.asarray(a, dtype=float).tolist()


class PoleCheck:
    """What a stage that checks placed poles (COE for A + B K, OBS for A − L C) has besides
    its ``status`` ("ok", "warning" or "failed") and ``max_pole_error``."""

    status: str
    max_pole_error: float

    @property
    def ok(self) -> bool:
        """The check did not fail (a warning still counts as passed)."""
        return self.status != "failed"

    @property
    def digits(self) -> int:
        """Correct significant digits of the worst placed pole (16 at most)."""
        return correct_digits(self.max_pole_error)
