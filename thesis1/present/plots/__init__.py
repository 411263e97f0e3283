"""The figures: RUN1/RUN2 responses and the s-plane, drawn by one set of functions
(:func:`draw_panel`, :func:`draw_splane`) on plotext figures — one figure object per panel
(:func:`new_figure`), for the app's live panels as for what is written (the batch text report,
the files of plotter output, ``thesis1 figures`` as text and HTML).  matplotlib draws the SVG and
PNG files (:mod:`thesis1.present.figures`) from the same windows, scales and ticks.

Every public name is importable from here; the modules have one job each:

=================  ===========================================================================
:mod:`.ticks`      1-2-5 ticks, at least two per axis; SI prefixes and powers of ten
:mod:`.windows`    the default time window (from the response's own settling), clipping, titles
:mod:`.panels`     which traces share a panel, legends, scales; :func:`draw_panel`
:mod:`.figure`     :func:`new_figure`, the one adapter to plotext's figure class (and why);
                   :class:`Sketch`, a panel's calls built to the same text with less work
:mod:`.response`   a response's panels stacked: plain text, ANSI, HTML
:mod:`.splane`     the s-plane: pole groups, the zoomed plane, :func:`draw_splane`
:mod:`.html`       ANSI → plain text and → HTML through rich; plotext's colours for legends
=================  ===========================================================================

What the plots promise:

* **the time window shows what moves**: by default 1.5 × the response's own 2 % settling
  (read from its samples), capped at the record, and named in the title ("0–12 s of 500 s");
  the whole record stays in the JSON, the CSV and the tables;
* **the legend never covers data**: it is a line of its own above the canvas;
* **axes carry units and readable ticks**: each panel is scaled to an SI prefix (µm, mm/s, kN)
  or, without a unit, to a power of ten (×10⁻³), at least two y ticks on a 1-2-5 grid;
* **the s-plane** (the thesis's Fig. 4.1.1): open-loop eigenvalues ``x``, desired poles ``o``,
  achieved closed-loop poles ``+`` (``⊕`` where an achieved pole sits on its desired one).

Nothing here computes a result: the window, the scale and the ticks are layout.
"""

from __future__ import annotations

from .figure import (PLOTEXT_FAILURES, Sketch, drawn_text, figure_text, forget_built,
                     line_dots, line_points, new_figure, not_drawn)
from .html import ansi_to_html, colored, html_page, legend_style, uncolorize
from .panels import (COLORS, LEGEND_SAMPLE, MONO_MARKERS, draw_panel, legend_entries,
                     panel_label, panel_scale, panel_traces, panels, plot_rows, thin_indices)
from .response import (PANEL_HEIGHT, legend_line, response_ansi, response_figure,
                       response_html)
from .splane import (ACHIEVED_MARKER, DESIRED_MARKER, ON_DESIRED_MARKER, OPEN_MARKER, Box,
                     Marks, PoleGroup, draw_splane, pole_groups, splane_ansi, splane_boxes,
                     splane_figure, splane_html, splane_marks)
from .ticks import axis_ticks, nice_ticks, nice_up, scaled_unit, tick_cells
from .windows import (SETTLING_BAND, WINDOW_SETTLING_TIMES, clamp_window, default_window,
                      response_settling, visible_samples, window_text)

__all__ = ["new_figure", "figure_text", "drawn_text", "not_drawn", "PLOTEXT_FAILURES",
           "Sketch", "line_points", "line_dots", "forget_built",
           "ansi_to_html", "colored", "html_page", "legend_style", "uncolorize",
           "COLORS", "LEGEND_SAMPLE", "MONO_MARKERS", "draw_panel", "legend_entries",
           "panel_label", "panel_scale", "panel_traces", "panels", "plot_rows", "thin_indices",
           "PANEL_HEIGHT", "legend_line", "response_ansi", "response_figure", "response_html",
           "ACHIEVED_MARKER", "DESIRED_MARKER", "ON_DESIRED_MARKER", "OPEN_MARKER", "Box",
           "Marks", "PoleGroup", "splane_marks", "draw_splane", "pole_groups", "splane_ansi", "splane_boxes",
           "splane_figure", "splane_html",
           "axis_ticks", "tick_cells", "nice_ticks", "nice_up", "scaled_unit",
           "SETTLING_BAND", "WINDOW_SETTLING_TIMES", "clamp_window", "default_window",
           "response_settling", "visible_samples", "window_text"]
