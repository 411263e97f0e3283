"""The app in a real terminal (tmux): keys sent in one ``send-keys`` — one burst, as a paste
without bracketed paste or ssh delivers them — are applied in order to the row chosen
(issue 23 §1); the app ends when its terminal goes away while it draws."""

from __future__ import annotations

import re
import shlex
import sys
from pathlib import Path

import pytest

from tests.pilot_helpers import Tmux, copy_models

THESIS1 = Path(sys.executable).with_name("thesis1")


@pytest.fixture
def term(tmp_path):
    path = copy_models(tmp_path)
    t = Tmux(f"{shlex.quote(str(THESIS1))} {path.name} --model III", tmp_path)
    try:
        t.wait_for(lambda s: "ABMAT" in s and "CLEARANCE" in s and "computing" not in s,
                   what="the app's first run")
        yield t
    finally:
        t.close()


def row_value(screen: str, number: int) -> str | None:
    """The value on the menu row of INTER parameter ``number`` (``3 CLEARANCE… 0.0009 m``)."""
    m = re.search(rf"^ *{number} [A-Z][^▕]*? (\S+) +\S+ *▕", screen, re.M)
    return m.group(1) if m else None


def editing(screen: str) -> bool:
    return "ENTER THE" in screen


def test_a_burst_after_enter_reaches_the_edit_line(term):
    term.send("3")
    term.wait_for(lambda s: "3-CLEARANCE" in s, what="row 3 highlighted")
    term.send("Enter", "C-u", "0.000", "3", "Enter")
    screen = term.wait_for(lambda s: not editing(s) and row_value(s, 3) != "0.0009",
                           what="the clearance committed")
    assert row_value(screen, 3) == "0.0003"


def test_backspace_then_digits_in_one_send_keys(term):
    term.send("6", "Enter", "BSpace", "600001", "Enter")
    screen = term.wait_for(lambda s: not editing(s) and row_value(s, 6) != "500000",
                           what="the stiffness committed")
    assert row_value(screen, 6) == "600001"


#: How many times the terminal is taken away: the hang it checks for came about one time in
#: two (the kill had to land while the app drew what an edit brought).
HANGUPS = 3


def test_the_app_ends_when_its_terminal_goes_while_it_draws(tmp_path):
    """The tmux server killed while the app draws what an edit brought (the kernel hangs the
    terminal up: SIGHUP and SIGCONT): the app ends — ``Tmux.close`` fails the test, and kills
    it, when it outlives its terminal by 10 s — and the edit, not saved, is written
    nowhere."""
    path = copy_models(tmp_path)
    before = path.read_bytes()
    for attempt in range(HANGUPS):
        t = Tmux(f"{shlex.quote(str(THESIS1))} {path.name} --model III", tmp_path)
        try:
            t.wait_for(lambda s: "ABMAT" in s and "CLEARANCE" in s and "computing" not in s,
                       what="the app's first run")
            t.send("6", "Enter", "BSpace", "600001", "Enter")
        finally:
            t.close()
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.toml"]
