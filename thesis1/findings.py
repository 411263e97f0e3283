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

__all__ = ["Severity", "Finding", "Stopped", "LEGACY", "legacy", "as_finding", "as_findings"]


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


# --- TRANSITION SHIM: remove when every stage emits Findings (coe.py, obs.py, freq.py, placement/*
# still put sentences in .warnings/.notes while their branches are open).  The one place a
# sentence becomes a Finding; its words (the sentence itself) are in present/findings.py. ------

#: The code of a sentence not yet converted to a Finding (transition only).
LEGACY = "legacy-text"


def legacy(stage: str, text: str, severity: Severity = Severity.WARNING) -> Finding:
    """TRANSITION SHIM (remove at the merge): a legacy sentence as a Finding of code
    :data:`LEGACY`, its ``"STAGE: "`` prefix dropped (the stage is a field now)."""
    head = f"{stage}: "
    return Finding(stage, LEGACY, severity,
                   {"text": text[len(head):] if text.startswith(head) else text})


def as_finding(stage: str, item: "Finding | str",
               severity: Severity = Severity.WARNING) -> Finding:
    """``item`` itself when it is a Finding, else :func:`legacy` of it (transition shim)."""
    return item if isinstance(item, Finding) else legacy(stage, item, severity)


def as_findings(stage: str, items, severity: Severity = Severity.WARNING) -> tuple[Finding, ...]:
    """:func:`as_finding` of each of ``items`` (transition shim)."""
    return tuple(as_finding(stage, i, severity) for i in items or ())
