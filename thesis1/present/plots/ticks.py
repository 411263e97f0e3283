"""Numbers for axes: round upper bounds, ticks on a 1-2-5 grid, and the SI prefix (or power of
ten) that brings a panel into 1 … 1000.  Layout only: nothing here computes a result."""

from __future__ import annotations

import math

__all__ = ["nice_up", "nice_ticks", "axis_ticks", "scaled_unit"]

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


def _grid(lo: float, hi: float, step: float) -> tuple[list[float], list[str]]:
    first = math.ceil(lo / step - 1e-9)
    last = math.floor(hi / step + 1e-9)
    decimals = max(0, -math.floor(math.log10(step) + 1e-12))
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


def axis_ticks(lo: float, hi: float, count: int, room: int) -> tuple[list[float], list[str]]:
    """:func:`nice_ticks` for an axis ``room`` characters (rows or columns) long: about
    ``count`` ticks, and at least two whenever ``room`` ≥ 2, no two in one character.

    A 1-2-5 step can leave a single tick (0 on a symmetric axis, ±158 with 3 asked for gets a
    step of 200); the step is then halved in 1-2-5 order (200 → 100 → 50 …) until two ticks
    fit, never finer than one tick per character of ``room``."""
    ticks, labels = nice_ticks(lo, hi, count)
    if len(ticks) >= 2 or room < 2 or not (math.isfinite(lo) and math.isfinite(hi)) \
            or hi <= lo:
        return ticks, labels
    span = hi - lo
    step = _step(span, max(1, count))
    while True:
        mant = round(step / 10.0 ** math.floor(math.log10(step)), 6)
        step = step / 2.5 if mant == 5.0 else step / 2.0        # 5 → 2 → 1 → 0.5 …
        if step < span / room * (1 - 1e-9):                     # finer than a character
            break
        ticks, labels = _grid(lo, hi, step)
        if len(ticks) >= 2:
            return ticks, labels
    return ticks, labels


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
