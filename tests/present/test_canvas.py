"""The app's braille canvas (thesis1.present.canvas): dots where a hand derivation puts them,
and the same figure plotext draws for the batch (plotext is the reference)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from thesis1.present import plots
from thesis1.present.canvas import BRAILLE_BASE, Canvas
from thesis1.stages import run

ANSI = re.compile(r"\x1b\[[0-9;]*m")


def _canvas_cells(text: str) -> list[str]:
    """The rows inside the frame (between ┌…┐ and └…┘), without the y labels and │."""
    lines = text.split("\n")
    top = next(i for i, line in enumerate(lines) if "┌" in line)
    bottom = next(i for i, line in enumerate(lines) if "└" in line)
    left = lines[top].index("┌")
    return [line[left + 1: left + 1 + len(lines[top]) - left - 2] for line in lines[top + 1:bottom]]


def _dots(cell: str) -> int:
    return ord(cell) - BRAILLE_BASE if BRAILLE_BASE <= ord(cell) < BRAILLE_BASE + 256 else 0


def test_a_diagonal_puts_its_first_and_last_dots_in_the_corners():
    c = Canvas(14, 6)                 # no ticks: margin 0, canvas 12 × 3 cells, 24 × 12 dots
    c.plot([0.0, 1.0], [0.0, 1.0])
    c.xlim(0.0, 1.0)
    c.ylim(0.0, 1.0)
    cells = _canvas_cells(c.build())
    assert [len(r) for r in cells] == [12, 12, 12]
    # (0, 0) is dot column 0 of the bottom dot row (row 11): cell (2, 0), dot (3, 0) = 0x40
    assert _dots(cells[2][0]) & 0x40
    # (1, 1) is dot column 23, dot row 0: cell (0, 11), dot (0, 1) = 0x08
    assert _dots(cells[0][11]) & 0x08
    # 24 dot columns, one dot each (the longer axis is sampled once per dot)
    assert sum(bin(_dots(ch)).count("1") for row in cells for ch in row) == 24
    # and the line rises: every cell row holds dots, the bottom ones to the left
    first_col = [min(i for i, ch in enumerate(row) if _dots(ch)) for row in cells]
    assert first_col == sorted(first_col, reverse=True)


def test_hline_vline_ticks_and_labels():
    c = Canvas(30, 10)
    c.hline(0.0, "gray")
    c.vline(0.0, "gray")
    c.xlim(-1.0, 1.0)
    c.ylim(-1.0, 1.0)
    c.yticks([-1.0, 0.0, 1.0], ["-1", "0", "1"])
    c.xticks([-1.0, 0.0, 1.0], ["-1", "0", "1"])
    c.xlabel("Re s")
    lines = c.build().split("\n")
    assert len(lines) == 10 and all(len(line) == 30 for line in lines)
    # the frame: 2 margin columns ("-1"), then │; the zero lines cross at ┼
    assert lines[0].startswith("  ┌") and lines[0].endswith("┐")
    zero = next(line for line in lines if "┼" in line and "├" in line)
    assert zero.startswith(" 0├") and zero.endswith("┤")
    assert lines[1].startswith(" 1┤") and lines[-4].startswith("-1┤")
    assert lines[-3].count("┬") + lines[-3].count("┼") == 3
    assert lines[-2].split() == ["-1", "0", "1"]
    assert lines[-1].strip() == "Re s"


def test_non_finite_values_break_a_trace_and_far_points_are_clipped():
    c = Canvas(24, 8)
    c.plot([0, 1, 2, 3, 4], [0.0, 1.0, np.nan, 1.0, 1e300])
    c.xlim(0, 4)
    c.ylim(0, 1)
    text = c.build()
    cells = _canvas_cells(text)
    # nothing drawn between x = 1 and x = 3 below the top row (the NaN leaves a gap)
    width = len(cells[0])
    gap = slice(int(width * 0.3), int(width * 0.7))
    assert not any(_dots(ch) for row in cells[1:] for ch in row[gap])
    assert len(text.split("\n")) == 8


def test_runs_carry_the_colour_of_the_last_trace_in_a_cell():
    c = Canvas(20, 6)
    c.plot([0, 1], [0.5, 0.5], color="red")
    c.plot([0, 1], [0.5, 0.5], color="blue")
    c.xlim(0, 1)
    c.ylim(0, 1)
    colours = {col for row in c.rows() for _, col in row}
    assert "blue" in colours and "red" not in colours
    assert all(sum(len(t) for t, _ in row) == 20 for row in c.rows())


@pytest.mark.parametrize("panel", ["displacement", "velocity", "effort"])
def test_the_canvas_draws_the_panel_plotext_draws(models, panel):
    """The app's panel and the batch's (plotext) of Model III's RUN2 at the app's size: the same
    frame, y tick rows, x tick columns and labels, and the traces in the same cells."""
    import plotext as plt

    resp = run(models["III"])["RUN2"]
    w, h = 70, 10
    c = Canvas()
    c.plotsize(w, h)
    plots.draw_panel(c, resp, panel, width=w, height=h, xlabel=True)
    with plots._PLOTEXT_LOCK:
        plots._reset(plt, w, h)
        plots.draw_panel(plt, resp, panel, width=w, height=h, xlabel=True)
        ref = ANSI.sub("", plt.build()).rstrip("\n")
        plt.clf()
    mine = c.build()
    lines_m, lines_r = mine.split("\n"), ref.split("\n")
    assert len(lines_m) == len(lines_r) == h
    assert [len(x) for x in lines_m] == [len(x) for x in lines_r]
    tick_rows = [i for i, line in enumerate(lines_r) if re.match(r"^\s*\S+[┤├]", line)]
    assert [i for i, line in enumerate(lines_m) if re.match(r"^\s*\S+[┤├]", line)] == tick_rows
    bottom_r = next(line for line in lines_r if "└" in line)
    bottom_m = next(line for line in lines_m if "└" in line)
    ticks_r = [i for i, ch in enumerate(bottom_r) if ch == "┬"]
    ticks_m = [i for i, ch in enumerate(bottom_m) if ch == "┬"]
    assert len(ticks_m) == len(ticks_r)
    assert all(abs(a - b) <= 1 for a, b in zip(ticks_m, ticks_r))
    label_row = lines_r.index(bottom_r) + 1
    assert lines_m[label_row].split() == lines_r[label_row].split()
    drawn_r = {(i, j) for i, row in enumerate(_canvas_cells(ref)) for j, ch in enumerate(row)
               if _dots(ch)}
    drawn_m = {(i, j) for i, row in enumerate(_canvas_cells(mine)) for j, ch in enumerate(row)
               if _dots(ch)}
    assert len(drawn_m & drawn_r) / len(drawn_m | drawn_r) > 0.8
