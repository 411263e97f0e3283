"""Reading findings in tests: their (stage, code) pairs (tests assert codes and values; the
words are asserted once, in tests/present/test_findings.py)."""

from __future__ import annotations


def codes(items) -> list[tuple[str, str]]:
    """(stage, code) of each finding."""
    return [(f.stage, f.code) for f in items]
