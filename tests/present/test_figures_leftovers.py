"""``thesis1 figures`` (issue 28 §4): progress while it draws, and what a killed one left
removed by the next (its own temporary files only)."""

from __future__ import annotations

import os
import subprocess

import pytest

from thesis1.cli import main
from thesis1.cli import progress as progress_module
from thesis1.output_set import _host
from thesis1.present import figures as present_figures


@pytest.fixture
def text_only(monkeypatch):
    """The figures as text and HTML only (matplotlib's SVG and PNG take minutes here)."""
    monkeypatch.setattr(present_figures, "figure_kinds", lambda: ("txt", "html"))


def test_what_a_killed_figures_left_is_removed_by_the_next(tmp_path, text_only):
    """A file is written whole into a ``.thesis1-tmp-<pid>-…`` beside it, then renamed; a
    kill in between leaves that file (here: a process that is gone), the next run removes it,
    and an earlier version's ``.fig-….tmp``; nothing of the user's."""
    out = tmp_path / "figs"
    out.mkdir()
    gone = subprocess.Popen(["true"])
    gone.wait()
    left = out / f".thesis1-tmp-{gone.pid}-{'ab' * 6}-{_host()}"
    left.write_bytes(b"half a figure")
    live = subprocess.Popen(["sleep", "60"])
    try:
        busy = out / f".thesis1-tmp-{live.pid}-{'cd' * 6}-{_host()}"     # another writer's
        busy.write_bytes(b"being written")
        old = out / ".fig-4.1.1.txt.0123456789ab.tmp"              # an earlier version's
        old.write_text("half")
        mine = out / ".fig-notes.txt"                               # the user's: kept
        mine.write_text("mine\n")
        assert main(["figures", "--out", str(out)]) in (0, 1)
        names = set(os.listdir(out))
        assert left.name not in names and old.name not in names
        assert busy.name in names and mine.read_text() == "mine\n"
        assert "index.html" in names and "fig-4.1.13.txt" in names
    finally:
        live.kill()
        live.wait()


def test_figures_shows_progress_on_a_terminal(tmp_path, monkeypatch, text_only):
    monkeypatch.setattr(progress_module, "_is_terminal", lambda stream: True)
    seen = []
    real = progress_module._Bar.advance

    def advance(self, k=1):
        seen.append((self.completed + k, self.total))
        real(self, k)

    monkeypatch.setattr(progress_module._Bar, "advance", advance)
    assert main(["figures", "--out", str(tmp_path / "f")]) in (0, 1)
    files = os.listdir(tmp_path / "f")
    # one step a file written, the index last: 15 figures × (txt, html) + index.html
    assert len(files) == 15 * 2 + 1
    assert seen == [(k, len(files)) for k in range(1, len(files) + 1)]
