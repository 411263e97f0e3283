"""Reading findings in tests: their (stage, code) pairs, and — for the sentences not yet
converted (coe.py, obs.py, freq.py, placement/ until their branches merge) — their words."""

from __future__ import annotations

from thesis1.findings import as_finding
from thesis1.present.findings import finding_text


def codes(items) -> list[tuple[str, str]]:
    """(stage, code) of each finding."""
    return [(f.stage, f.code) for f in items]


def texts(items, stage: str = "") -> list[str]:
    """Each finding's words after its stage ("COE: …"); a legacy sentence through the shim
    (TRANSITION: for the unconverted stages' tests; remove with the shim)."""
    return [finding_text(as_finding(stage, f), with_stage=True) for f in items]
