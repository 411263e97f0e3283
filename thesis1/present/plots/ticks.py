"""Numbers for axes: round upper bounds, ticks on a 1-2-5 grid, and the SI prefix (or power of
ten) that brings a panel into 1 … 1000.  Layout only: nothing here computes a result."""

from __future__ import annotations

import math

__all__ = ["nice_up", "nice_ticks", "axis_ticks", "tick_cells", "scaled_unit"]

_NICE = (1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0)


def nice_up(x: float) -> float:
    """The smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10^k that is ≥ ``x`` (> 0)."""
    k = math.floor(math.log10(x))
    for m in _NICE:
        v = m * 10.0 ** k
        if v >= x * (1 - 1e-12):
            return float(f"{v:.12g}")
    return 10.0 ** (k + 1)                                 # pragma: no cover


def _step(span: float, count: int) -> float:
    """A 1-2-5 step giving at most about ``count`` intervals over ``span``."""
    raw = span / max(1, count)
    k = math.floor(math.log10(raw))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * 10.0 ** k >= raw * (1 - 1e-12):
            return m * 10.0 ** k
    return 10.0 ** (k + 1)                                 # pragma: no cover


def _decimals(step: float) -> int:
    """The decimals that write every multiple of ``step`` exactly (0.25 → 2, 500 → 0)."""
    for d in range(0, 16):
        if abs(round(step, d) - step) <= 1e-9 * step:
            return d
    return 16                                              # pragma: no cover


def _grid(lo: float, hi: float, step: float) -> tuple[list[float], list[str]]:
    first = math.ceil(lo / step - 1e-9)
    last = math.floor(hi / step + 1e-9)
    decimals = _decimals(step)
    ticks, labels = [], []
    for i in range(first, last + 1):
        v = i * step
        ticks.append(v)
        text = f"{v:.{decimals}f}"
        labels.append("0" if float(text) == 0 else text)
    return ticks, labels


def nice_ticks(lo: float, hi: float, count: int) -> tuple[list[float], list[str]]:
    """Ticks on a 1-2-5 grid within [lo, hi] (about ``count`` of them) and their labels,
    written with just the decimals the step needs (``0.5``, ``1``, ``-20``)."""
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return [], []
    return _grid(lo, hi, _step(hi - lo, count))


def tick_cells(ticks: list[float], lo: float, hi: float, room: int) -> list[int]:
    """The cell (row or column, 0 … ``room`` − 1) of each tick, as plotext places a tick:
    ⌊½ + (room − 1)(v − lo)/(hi − lo)⌋."""
    return [math.floor(round(0.5 + (room - 1) * (v - lo) / (hi - lo), 8)) for v in ticks]


def _fits(ticks: list[float], lo: float, hi: float, room: int) -> bool:
    cells = tick_cells(ticks, lo, hi, room)
    return len(set(cells)) == len(cells) and all(0 <= c < room for c in cells)


def axis_ticks(lo: float, hi: float, count: int, room: int) -> tuple[list[float], list[str]]:
    """:func:`nice_ticks` for an axis of ``room`` cells (the rows of a panel; for an x axis,
    slots a label wide): about ``count`` ticks, and at least two whenever ``room`` ≥ 2, never
    two in one cell (:func:`tick_cells`) — plotext would print one label over the other.

    When the 1-2-5 step asked for leaves a single tick (0 on a symmetric axis: ±158 with 3
    asked for gets a step of 200) or crowds two into a cell, the coarsest step that gives two
    or more in cells of their own is taken: first on the 1-2-5 grid (200 → 100 → 50 …), else
    on 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10^k.  (−339 … 366 on 3 rows: 500 leaves 0
    alone; 200 gives −200, 0, 200 in rows 0, 1, 2.)"""
    ticks, labels = nice_ticks(lo, hi, count)
    if room < 2 or not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return ticks, labels
    if len(ticks) >= 2 and _fits(ticks, lo, hi, room):
        return ticks, labels
    span = hi - lo
    top = math.floor(math.log10(span))
    bottom = math.floor(math.log10(span / room)) - 1
    for mantissas in ((10.0, 5.0, 2.0, 1.0), tuple(reversed(_NICE))):
        for k in range(top, bottom - 1, -1):
            for m in mantissas:
                step = float(f"{m * 10.0 ** k:.12g}")
                if step > span:
                    continue
                grid, names = _grid(lo, hi, step)
                if len(grid) >= 2 and _fits(grid, lo, hi, room):
                    return grid, names
    return (ticks, labels) if len(ticks) < 2 else (ticks[:1], labels[:1])


_SI_UNITS = {"m", "m/s", "m/s²", "N", "N·m", "Nm", "s", "rad", "rad/s", "kg", "V", "A", "Pa",
             "W", "Hz"}
_PREFIX = {-12: "p", -9: "n", -6: "µ", -3: "m", 0: "", 3: "k", 6: "M", 9: "G"}
_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def scaled_unit(unit: str, peak: float) -> tuple[float, str]:
    """(factor, label) that bring a panel whose largest |value| is ``peak`` (with the axis's
    10 % pad) into 1 … 1000: an SI prefix for an SI unit (``m`` at 3e-4 → 1e6, ``µm``), a
    power of ten otherwise or beyond pico … giga (``×10⁻³``, ``×10⁻⁴⁸ m``).  ``label`` is the
    unit as the axis shows it ('' for a bare number)."""
    unit = unit if unit not in ("-", None) else ""
    if not (math.isfinite(peak) and peak > 0):
        return 1.0, unit
    exp = int(math.floor(math.log10(1.1 * peak) / 3.0) * 3)    # 1.1: the axis is padded
    if exp == 0:
        return 1.0, unit
    if unit in _SI_UNITS and exp in _PREFIX:
        return 10.0 ** -exp, _PREFIX[exp] + unit
    power = f"×10{str(exp).translate(_SUPERSCRIPT)}"
    return 10.0 ** -exp, f"{power} {unit}".strip()
