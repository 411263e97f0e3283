"""The one error of the placement methods, and the notes they make (Findings of GAIN)."""

from __future__ import annotations

from typing import Any

from ..findings import Finding, Severity

__all__ = ["PlacementError", "note"]


def note(code: str, **values: Any) -> Finding:
    """A placement method's note: a GAIN :class:`~thesis1.findings.Finding` of severity NOTE
    (its words are in :mod:`thesis1.present.findings`, GAIN's block)."""
    return Finding("GAIN", code, Severity.NOTE, values)


def _complexes(zs) -> tuple[complex, ...]:
    return tuple(complex(z) for z in zs)


class PlacementError(ValueError):
    """A method cannot place these poles on this system: ``code`` and ``values`` (its figures)
    for GAIN's :class:`~thesis1.findings.Stopped` (worded in :mod:`thesis1.present.findings`);
    ``str(e)`` is the one line a caller of :func:`thesis1.placement.place` sees.  Without a
    code it is ``placement-failed`` with the line as its ``reason`` (the checks of the
    arguments, which a validated model never reaches, and the libraries' own messages)."""

    def __init__(self, message: str, code: str = "placement-failed", **values: Any) -> None:
        super().__init__(message)
        self.code = code
        self.values = values if code != "placement-failed" else {"reason": message, **values}
