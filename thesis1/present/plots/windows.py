"""The time window a response is drawn over: by default from the response's own settling (the
samples themselves, not the poles), capped at the record; the user's window cut to the record;
the window named in a title ("0–12 s of 500 s").

Nothing here computes a result: the window is layout.  The present helper uses
:func:`default_window` and :func:`visible_samples` for the sample tables, so a table lists the
samples the figure shows.
"""

from __future__ import annotations

from typing import Iterator

import numpy as np

from ...step_info import SETTLING_BAND, settling_time
from .ticks import nice_up

__all__ = ["default_window", "response_settling", "window_text", "clamp_window",
           "visible_samples", "WINDOW_SETTLING_TIMES", "SETTLING_BAND"]

#: The default window is this many times the response's own settling time (rounded up to a
#: round number, capped at the record): the settling and a calm stretch after it.
WINDOW_SETTLING_TIMES = 1.5


def _groups(response) -> Iterator[np.ndarray]:
    """The traces that share a panel (samples × traces): the states of each unit, the inputs,
    the outputs, the estimation error of each unit."""
    n = len(response.t)
    units = list(getattr(response, "state_units", ()) or ())
    for values, by_unit in ((response.x, True), (getattr(response, "u", None), False),
                            (getattr(response, "y", None), False),
                            (getattr(response, "estimation_error", None), True)):
        if values is None:
            continue
        v = np.asarray(values, dtype=float).reshape(n, -1)
        if by_unit and len(units) == v.shape[1]:
            for unit in dict.fromkeys(units):
                cols = [i for i, u in enumerate(units) if u == unit]
                step = cols[1] - cols[0] if len(cols) > 1 else 1
                if cols == list(range(cols[0], cols[-1] + 1, step)):   # a view, not a copy
                    yield v[:, cols[0]:cols[-1] + 1:step]
                else:
                    yield v[:, cols]
        else:
            yield v


#: Rows of a record handled at once by :func:`_excursion` (its temporaries stay this small).
_BLOCK_ROWS = 1 << 16


def _excursion(v: np.ndarray) -> tuple[np.ndarray, float] | None:
    """Each sample's largest |v − v_end| across the traces of ``v`` (samples × traces) and the
    largest |v|, worked out a block of rows at a time, so that a 10⁷-sample record costs one
    column of temporaries, not a copy of itself; None when a sample is not finite."""
    end = v[-1]
    d = np.empty(len(v))
    scale = 0.0
    for i in range(0, len(v), _BLOCK_ROWS):
        rows = v[i:i + _BLOCK_ROWS]
        if not np.all(np.isfinite(rows)):
            return None
        np.abs(rows - end).max(axis=1, out=d[i:i + _BLOCK_ROWS])
        scale = max(scale, float(np.abs(rows).max()))
    return d, scale


def response_settling(response) -> float | None:
    """How long the response takes to settle, read from its samples: the time from its first
    sample to the first sample after which every trace stays within
    :data:`~thesis1.step_info.SETTLING_BAND` (2 %) of its panel's largest excursion from its
    final value (:func:`thesis1.step_info.settling_time`, at a sample; traces sharing a panel —
    the displacements, the velocities, the inputs … — share one band).

    0 when nothing moves; None when a sample is not finite (an overflowed record).  A response
    still moving at the end of its record settles at its last sample (its final value is then
    no rest: the window becomes the whole record)."""
    t = np.asarray(response.t, dtype=float)
    if len(t) < 2:
        return 0.0
    last = float(t[0])
    for v in _groups(response):
        if v.size == 0:
            continue
        excursion = _excursion(v)
        if excursion is None:
            return None
        d, scale = excursion
        peak = float(d.max())
        if peak <= 1e-12 * scale or peak == 0.0:      # constant, up to round-off
            continue
        settled = settling_time(t, d, SETTLING_BAND * peak, interpolate=False)
        last = max(last, min(settled, float(t[-1])))   # still moving: the whole record
    return last - float(t[0])


def default_window(response) -> tuple[float, float]:
    """The time window a response is drawn over by default: from its first sample to
    :data:`WINDOW_SETTLING_TIMES` × :func:`response_settling` (rounded up to a 1-1.2-1.5-2-2.5-3-
    4-5-6-8 number), at least 8 samples, capped at the record.  When nothing moves or a
    sample is not finite: the whole record."""
    t = np.asarray(response.t, dtype=float)
    if not len(t):
        return 0.0, 0.0
    start, end = float(t[0]), float(t[-1])
    settle = response_settling(response)
    if settle is None or settle <= 0 or end <= start:
        return start, end
    dt = (end - start) / max(1, len(t) - 1)
    return start, min(end, start + nice_up(max(WINDOW_SETTLING_TIMES * settle, 8 * dt)))


def _g(v: float) -> str:
    return f"{v:.3g}" if abs(v) < 1e5 else f"{v:.4g}"


def window_text(response, window: tuple[float, float]) -> str:
    """``0–12 s of 500 s``, or ``0–0.3 s, the whole record``."""
    t = np.asarray(response.t, dtype=float)
    end = float(t[-1]) if len(t) else 0.0
    start = float(t[0]) if len(t) else 0.0
    lo, hi = window
    if lo <= start + 1e-12 * max(1.0, abs(end)) and hi >= end * (1 - 1e-12):
        return f"{_g(start)}–{_g(end)} s, the whole record"
    return f"{_g(lo)}–{_g(hi)} s of {_g(end - start)} s"


def clamp_window(response, window: tuple[float, float] | None) -> tuple[float, float]:
    """``window`` cut to the record (None: :func:`default_window`; a window outside the
    record: the whole record)."""
    t = np.asarray(response.t, dtype=float)
    if window is None or not len(t):
        return default_window(response)
    start, end = float(t[0]), float(t[-1])
    lo, hi = max(start, float(window[0])), min(end, float(window[1]))
    return (start, end) if hi <= lo else (lo, hi)


def visible_samples(response, window: tuple[float, float]) -> np.ndarray:
    """The indices of the samples inside ``window`` (its ends included)."""
    t = np.asarray(response.t, dtype=float)
    lo, hi = window
    tol = 1e-9 * max(1.0, abs(hi))
    return np.flatnonzero((t >= lo - tol) & (t <= hi + tol))
