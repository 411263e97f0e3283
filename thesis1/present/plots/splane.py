"""The s-plane (the thesis's Fig. 4.1.1): open-loop eigenvalues ``x``, desired poles ``o``,
achieved closed-loop poles ``+`` (``⊕`` where an achieved pole sits on its desired one), with a
second, zoomed plane when the desired poles would crowd into a corner of the first.
:func:`draw_splane` draws one plane on a plotext figure (:func:`.figure.new_figure`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from .figure import Sketch, drawn_text
from .html import html_page
from .response import legend_line
from .ticks import axis_ticks

__all__ = ["PoleGroup", "pole_groups", "Box", "splane_boxes", "draw_splane", "Marks",
           "splane_marks", "splane_figure",
           "splane_ansi", "splane_html", "OPEN_MARKER", "DESIRED_MARKER", "ACHIEVED_MARKER",
           "ON_DESIRED_MARKER"]

@dataclass(frozen=True)
class PoleGroup:
    """Points of one kind on the s-plane: a legend label, a marker and a colour."""

    label: str
    points: tuple[complex, ...]
    marker: str
    color: str


#: Markers of the s-plane: a pole is an x, as in any root-locus plot.
OPEN_MARKER, DESIRED_MARKER, ACHIEVED_MARKER, ON_DESIRED_MARKER = "x", "o", "+", "⊕"


def pole_groups(value) -> list[PoleGroup]:
    """The groups of an :class:`~thesis1.poles.SPlane`: open loop ``x``, desired ``o``,
    achieved ``+`` (each may be empty)."""
    return [PoleGroup("open loop", tuple(value.open_loop), OPEN_MARKER, "red"),
            PoleGroup("desired", tuple(value.desired), DESIRED_MARKER, "green"),
            PoleGroup("achieved", tuple(value.achieved), ACHIEVED_MARKER, "blue")]


Box = tuple[float, float, float, float]          # re_lo, re_hi, im_lo, im_hi


def _box(points: Sequence[complex]) -> Box:
    """A box holding ``points`` and the origin (the imaginary axis stays in view)."""
    re = [p.real for p in points if math.isfinite(p.real)] + [0.0]
    im = [abs(p.imag) for p in points if math.isfinite(p.imag)] + [0.0]
    lo, hi = min(re), max(re)
    span = hi - lo
    top = max(im)
    if span == 0:
        span = top or 1.0
    if top == 0:
        top = 0.25 * span
    pad = 0.08 * span
    return lo - pad, hi + pad, -1.12 * top, 1.12 * top


def splane_boxes(groups: Sequence[PoleGroup]) -> list[tuple[str, Box]]:
    """The planes drawn: the whole one, and a zoom on the desired and achieved poles when on
    the whole plane they would fill less than an eighth of its width or height."""
    every = [complex(p) for g in groups for p in g.points]
    full = _box(every)
    out = [("", full)]
    focus = [complex(p) for g in groups if g.marker in (DESIRED_MARKER, ACHIEVED_MARKER)
             for p in g.points]
    if focus and len(focus) < len(every):
        zoom = _box(focus)
        if (zoom[1] - zoom[0]) < (full[1] - full[0]) / 8 or \
                (zoom[3] - zoom[2]) < (full[3] - full[2]) / 8:
            out.append(("near the desired poles", zoom))
    return out


def _inside(p: complex, box: Box) -> bool:
    return box[0] <= p.real <= box[1] and box[2] <= p.imag <= box[3]


@dataclass(frozen=True)
class Marks:
    """What one plane shows of a kind of point: a legend label, a colour, a marker, the
    points."""

    label: str
    color: str
    marker: str
    points: tuple[complex, ...]


def splane_marks(groups: Sequence[PoleGroup], box: Box, width: int, height: int
                 ) -> list[Marks]:
    """The points of ``groups`` inside ``box`` as a plane ``width`` × ``height`` shows them:
    an achieved pole whose desired one falls in the same character cell becomes one ``⊕``
    (the last group of marks); empty kinds are left out."""
    cols = max(10, width - 10)
    rows = max(4, height - 4)
    cell_re = (box[1] - box[0]) / cols
    cell_im = (box[3] - box[2]) / rows
    desired = [complex(p) for g in groups if g.marker == DESIRED_MARKER for p in g.points
               if _inside(complex(p), box)]
    achieved = [complex(p) for g in groups if g.marker == ACHIEVED_MARKER for p in g.points
                if _inside(complex(p), box)]

    def same_cell(a: complex, b: complex) -> bool:
        return abs(a.real - b.real) < cell_re / 2 and abs(a.imag - b.imag) < cell_im / 2

    on_desired = [a for a in achieved if any(same_cell(a, d) for d in desired)]
    alone = {DESIRED_MARKER: [d for d in desired if not any(same_cell(a, d) for a in achieved)],
             ACHIEVED_MARKER: [a for a in achieved if a not in on_desired]}
    out = []
    for g in groups:
        pts = alone.get(g.marker, [complex(p) for p in g.points if _inside(complex(p), box)])
        if pts:
            out.append(Marks(g.label, g.color, g.marker, tuple(pts)))
    if on_desired:
        out.append(Marks("achieved on desired", "blue", ON_DESIRED_MARKER, tuple(on_desired)))
    return out


def draw_splane(plt, groups: Sequence[PoleGroup], box: Box, width: int, height: int,
                title: str | None = None) -> list[tuple[str, str, str]]:
    """Draw ``groups`` on the s-plane ``box`` (Re s across, Im s up) with the imaginary and
    real axes on a plotext figure ``plt`` (``width`` × ``height``), and return the legend
    entries (label, colour, marker) of what was drawn (:func:`splane_marks`).

    An achieved pole whose desired one falls in the same character cell is drawn once, as
    ``⊕``.
    """
    rows = max(4, height - 4)
    marks = splane_marks(groups, box, width, height)
    plt.vline(0.0, "gray")
    plt.hline(0.0, "gray")
    for m in marks:
        plt.scatter([p.real for p in m.points], [p.imag for p in m.points], marker=m.marker,
                    color=m.color)
    plt.xlim(box[0], box[1])
    plt.ylim(box[2], box[3])
    xt, xl = axis_ticks(box[0], box[1], max(2, width // 12), max(2, width // 6))
    yt, yl = axis_ticks(box[2], box[3], max(2, rows // 3), max(2, rows // 2))
    if xt:
        plt.xticks(xt, xl)
    if yt:
        plt.yticks(yt, yl)
    plt.xlabel("Re s (1/s)")
    if title:
        plt.title(title)
    return [(m.label, m.color, m.marker) for m in marks]


def _splane_parts(groups: Sequence[PoleGroup], width: int, height: int, title: str | None,
                  mono: bool) -> list[str]:
    out = [f" {title}" if title else ""]
    for sub, box in splane_boxes(groups):
        fig = Sketch(width, height)
        drawn = draw_splane(fig, groups, box, width, height)
        label = "Im s (rad/s)" + (f", {sub}" if sub else "")
        out.append(legend_line(label, drawn, mono))
        out.append(fig.build())
    return out if title else out[1:]


def _text(groups, width, height, title, mono: bool) -> str:
    return drawn_text(lambda: _splane_parts(groups, width, height, title, mono), mono)


def splane_figure(value, width: int = 100, height: int = 20, title: str | None = None,
                  groups: Sequence[PoleGroup] | None = None) -> str:
    """The s-plane of a :class:`~thesis1.poles.SPlane` (or of ``groups``) as plain text:
    open-loop eigenvalues ``x``, desired poles ``o``, achieved poles ``+`` (``⊕`` on their
    desired one), a legend line above each plane, and a zoomed plane near the desired poles
    when they would crowd the whole one."""
    groups = list(groups) if groups is not None else pole_groups(value)
    return _text(groups, width, height, title, True)


def splane_ansi(value, width: int = 100, height: int = 20, title: str | None = None,
                groups: Sequence[PoleGroup] | None = None) -> str:
    """:func:`splane_figure` in colour (ANSI codes)."""
    groups = list(groups) if groups is not None else pole_groups(value)
    return _text(groups, width, height, title, False)


def splane_html(value, width: int = 100, height: int = 20, title: str | None = None,
                groups: Sequence[PoleGroup] | None = None, caption: str | None = None) -> str:
    """:func:`splane_figure` as an HTML page, in colour."""
    return html_page(title or "s-plane", splane_ansi(value, width, height, title, groups),
                     caption)
