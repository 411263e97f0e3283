"""thesis1.printable: text from a file never reaches the terminal as control sequences."""

import pytest

from thesis1.printable import printable


@pytest.mark.parametrize("raw, shown", [
    ("evil\x1b]0;pwned\x07", "evil\\x1b]0;pwned\\x07"),                 # OSC 0: the title
    ("\x1b]52;c;cHduZWQ=\x07", "\\x1b]52;c;cHduZWQ=\\x07"),               # OSC 52: the clipboard
    ("\x1b[31mred\x1b[0m", "\\x1b[31mred\\x1b[0m"),                      # CSI: colours
    ("\x9b2J", "\\x9b2J"),                                               # C1 CSI, one byte
    ("k\nthesis1: forged line", "k\\nthesis1: forged line"),             # a forged line
    ("tab\there\r", "tab\\there\\r"),
    ("\x00\x7f", "\\x00\\x7f"),
    ("abc\u202edcb", "abc\\u202edcb"),                                   # right-to-left override
    ("plain ±0.5 µm, Ω", "plain ±0.5 µm, Ω"),
])
def test_control_characters_are_shown_escaped(raw, shown):
    assert printable(raw) == shown


def test_newlines_can_be_kept_for_a_description_and_nothing_else():
    assert printable("one\ntwo\x1b[2J", keep_newlines=True) == "one\ntwo\\x1b[2J"


def test_a_safe_string_is_returned_as_it_is():
    s = "Model III"
    assert printable(s) is s


@pytest.mark.parametrize("raw, shown", [
    ("a\u061cb", "a\\u061cb"),          # Arabic letter mark (a bidi control, category Cf)
    ("soft\u00adhyphen", "soft\\xadhyphen"),
    ("f\u2061x", "f\\u2061x"),          # function application, invisible
    ("tag\U000e0001", "tag\\U000e0001"),
    ("a\u2029b", "a\\u2029b"),          # paragraph separator
])
def test_every_format_character_is_escaped(raw, shown):
    assert printable(raw) == shown


def test_the_presenters_use_the_same_function():
    from thesis1.present import format

    assert format.printable is printable
