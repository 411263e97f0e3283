"""File stems: cut to 120 bytes at a character boundary, whatever the name's length."""

from __future__ import annotations

from thesis1.present.names import MAX_STEM_BYTES, slug


def test_a_very_long_name_is_cut_at_a_character_boundary():
    assert slug("a" * 600_000) == "a" * MAX_STEM_BYTES
    s = slug("é" * 600_000)                     # 2 bytes each: 60 of them fit
    assert s == "é" * 60 and len(s.encode()) == 120
    s = slug("a" + "中" * 100)                   # 1 + 3·39 = 118 bytes: a 40th does not fit
    assert s == "a" + "中" * 39
    assert slug("x" * 119 + "-" + "y") == "x" * 119      # no trailing "-" after the cut
