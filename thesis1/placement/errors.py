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
    """A method cannot place these poles on this system; the message is one line."""
