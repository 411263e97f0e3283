"""Findings as data: what a stage found (a warning, a note, a failed check) or why a run stopped.

The engine never writes sentences.  A stage returns :class:`Finding` objects — its stage name,
a stable ``code``, a :class:`Severity` and the figures the finding speaks of — and a stage that
cannot go on raises :class:`~thesis1.stages.base.StageError` carrying a :class:`Stopped`.  The
words are the presenters' alone (:mod:`thesis1.present.findings`, one function per code); the
JSON writes each finding as ``{stage, code, severity, message, values}``.  Nothing reads a
message to decide anything: readers test ``code``, ``stage`` and ``values``.

>>> f = Finding("COM", "ill-conditioned-P", Severity.WARNING, {"cond": 3.2e9, "digits": 9})
>>> f.code, f.severity.value, f["digits"]
('ill-conditioned-P', 'warning', 9)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, Mapping

__all__ = ["Severity", "Finding", "Stopped"]


class Severity(StrEnum):
    """How much a finding matters: a note informs, a warning asks for care, failed fails."""

    NOTE = "note"
    WARNING = "warning"
    FAILED = "failed"


@dataclass(frozen=True)
class Finding:
    """One thing a stage found, as data.

    ``values`` holds numbers (floats, ints, complex, tuples of them), names (str identifiers
    such as a method or a state label) and booleans — never a sentence.
    """

    stage: str
    code: str
    severity: Severity = Severity.WARNING
    values: Mapping[str, Any] = field(default_factory=dict)

    def __getitem__(self, key: str) -> Any:
        return self.values[key]

    def get(self, key: str, default: Any = None) -> Any:
        return self.values.get(key, default)


@dataclass(frozen=True)
class Stopped:
    """Why a run stopped: the stage that could not go on, a stable code and its figures."""

    stage: str
    code: str
    values: Mapping[str, Any] = field(default_factory=dict)

    def __getitem__(self, key: str) -> Any:
        return self.values[key]
