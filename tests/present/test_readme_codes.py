"""The README's JSON section lists every finding code that has words (a program reading the
JSON looks the codes up there), and no code that has none."""

from __future__ import annotations

import re
from pathlib import Path

from thesis1.present.findings import registered_codes

README = Path(__file__).resolve().parents[2] / "README.md"


def _table_codes() -> set[str]:
    text = README.read_text(encoding="utf-8")
    table = text.split("### The finding codes", 1)[1].split("\n## ", 1)[0]
    codes = set()
    for line in table.splitlines():
        cells = line.split("|")
        if len(cells) > 3 and "`" in cells[2]:
            codes |= set(re.findall(r"`([^`]+)`", cells[2]))
    return codes


def test_every_worded_code_is_in_the_readmes_table_and_only_those():
    listed = _table_codes()
    assert {"blocks-merged", "method-not-applicable", "output-splits-a-pair",
            "model-refused"} <= listed
    assert registered_codes() - listed == set()
    assert listed - registered_codes() == set()
