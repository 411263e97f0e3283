"""The figures of chapter 4 (``thesis1 figures``), and the figure files of plotter output.

Every figure of §4.1 with the thesis's own caption (its list of figures):

* Fig. 4.1.1 — the eigenvalues of Models I–IV, one s-plane per model (EIGEN);
* Figs. 4.1.2–4.1.9 — the free responses (RUN1) of Models I–IV, x and y directions;
* Figs. 4.1.10–4.1.13 — Model III's closed loop (RUN2), x and y directions, first and second
  desired pole sets;
* after them, not figures of the thesis: FREQ's Bode plots of Model III, open against closed
  loop, for each pole set (``fig-freq-III-set1``; with its unbalance response when the model
  has ``unbalance``), drawn by :mod:`thesis1.present.bode`.

Each is written as plotext text (``.txt``) and HTML (``.html``) always, and as SVG and PNG when
matplotlib is installed (``pip install 'thesis1[figures]'``).  A direction's figure has two
panels, its displacement and its velocity, over the default window of
:func:`thesis1.present.plots.default_window` (the title names it: "0–12 s of 500 s"); the
run's warnings (e.g. RUN1's coarse sampling of a 141 rad/s mode) are printed under the
caption.  Nothing here computes: the figures draw the :class:`~thesis1.stages.Run` results
:func:`thesis1.analysis.chapter4.chapter4_runs` made (the caller runs the engine).
"""

from __future__ import annotations

import contextlib
import html as _html
import io
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, Callable, Sequence

from ..analysis.chapter4 import CHAPTER4_MODELS, Chapter4Runs, FigureError
from ..poles import SPlane
from . import plots
from .findings import stopped_text, warning_lines
from .stage_sections import coe_verdict

__all__ = ["Figure", "SPlanePanel", "ResponsePanel", "CAPTIONS", "FigureError",
           "chapter4_figures", "figure_text", "figure_html", "figure_svg", "figure_png",
           "matplotlib_available", "figure_kinds", "response_figure_writers", "index_html",
           "CHAPTER4_MODELS"]

#: The thesis's captions (its list of figures), by number.
CAPTIONS: dict[str, str] = {
    "4.1.1": "Eigenvalues of selected models.",
    "4.1.2": "Free response of Model I in the x-direction",
    "4.1.3": "Free response of Model I in the y-direction",
    "4.1.4": "Free response of Model II in the x-direction",
    "4.1.5": "Free response of Model II in the y-direction",
    "4.1.6": "Free response of Model III in the x-direction",
    "4.1.7": "Free response of Model III in the y-direction",
    "4.1.8": "Free response of Model IV in the x-direction",
    "4.1.9": "Free response of Model IV in the y-direction",
    "4.1.10": "Closed - loop response of Model III in the x-direction respect to the desired "
              "first set of eigenvalues.",
    "4.1.11": "Closed - loop response of Model III in the y-direction respect to the desired "
              "first set of eigenvalues.",
    "4.1.12": "Closed - loop response of Model III in the x-direction respect to the desired "
              "second set of eigenvalues.",
    "4.1.13": "Closed - loop response of Model III in the y-direction respect to the desired "
              "second set of eigenvalues.",
}

@dataclass(frozen=True)
class SPlanePanel:
    """One s-plane of a figure."""

    title: str
    value: SPlane


@dataclass(frozen=True)
class ResponsePanel:
    """One direction of a response: its states (indices) and the panels drawn."""

    title: str
    response: Any
    states: tuple[int, ...]
    names: tuple[str, ...] = ("displacement", "velocity")


@dataclass(frozen=True)
class Figure:
    """A numbered figure: its caption, what it draws, and the notes printed under it."""

    number: str
    caption: str
    panels: tuple[SPlanePanel | ResponsePanel, ...]
    notes: tuple[str, ...] = field(default_factory=tuple)
    #: False when a run it draws failed a check or stopped before the stage drawn.
    ok: bool = True

    @property
    def stem(self) -> str:
        """The files' name without suffix: ``fig-4.1.10``."""
        return f"fig-{self.number}"

    @property
    def heading(self) -> str:
        """``Figure 4.1.1  Eigenvalues of selected models.`` (the caption alone unnumbered)."""
        return f"Figure {self.number}  {self.caption}" if self.number else self.caption


# -- which figures ----------------------------------------------------------------------------

def _direction(run, direction: str) -> tuple[int, ...]:
    return tuple(i for i, d in enumerate(run.system.directions) if d == direction)


def chapter4_figures(runs: Chapter4Runs) -> list[Figure]:
    """Figs. 4.1.1–4.1.13 from the runs of Models I–IV (and III's second pole set) that
    :func:`thesis1.analysis.chapter4.chapter4_runs` made: the figures draw them, nothing more."""
    chosen = [r.model for r in runs.first]
    first_runs = list(runs.first)
    figures: list[Figure] = []
    planes, notes = [], []
    for m, r in zip(chosen, first_runs):
        if "EIGEN" in r:
            planes.append(SPlanePanel(f"MODEL {m.name}", SPlane.of(r["EIGEN"].eigenvalues)))
        else:
            notes.append(f"model {m.name}: not drawn: {stopped_text(r.error)}")
    figures.append(Figure("4.1.1", CAPTIONS["4.1.1"], tuple(planes), tuple(notes),
                          ok=not notes))
    number = 2
    for m, r in zip(chosen, first_runs):
        for direction in ("x", "y"):
            figures.append(_response_figure(f"4.1.{number}", r, "RUN1", direction))
            number += 1
    second = runs.second
    for r in (first_runs[2], second):
        for direction in ("x", "y"):
            figures.append(_response_figure(f"4.1.{number}", r, "RUN2", direction))
            number += 1
    figures += [_freq_figure(r) for r in (first_runs[2], second)]     # FREQ (§3.2.4)
    return figures


def _freq_figure(run) -> Figure:
    """Model III's frequency response (and unbalance response, when the model gives one),
    open against closed loop: not a figure of the thesis, numbered after its model."""
    from .bode import FreqPanel

    number = f"freq-{run.model.name}-set{run.pole_set}"
    caption = (f"Frequency response of Model {run.model.name}, open and closed loop "
               f"(desired set {run.pole_set}; §3.2.4)")
    if "FREQ" not in run:
        return Figure(number, caption, (), (f"not drawn: FREQ was not reached "
                                            f"({stopped_text(run.error)})",), ok=False)
    title = f"FREQ — model {run.model.name}, pole set {run.pole_set}"
    return Figure(number, caption, (FreqPanel(title, run["FREQ"]),),
                  warning_lines("FREQ", run["FREQ"].warnings))


def _response_figure(number: str, run, stage: str, direction: str) -> Figure:
    caption = CAPTIONS[number]
    if stage not in run:
        return Figure(number, caption, (), (f"not drawn: {stage} was not reached "
                                            f"({stopped_text(run.error)})",), ok=False)
    states = _direction(run, direction)
    resp = run[stage]
    what = "free response" if stage == "RUN1" else \
        f"closed-loop response, pole set {run.pole_set}"
    title = f"{stage} — model {run.model.name}, {direction}-direction, {what}"
    notes = warning_lines(stage, resp.warnings)
    ok = True
    if stage == "RUN2" and "COE" in run and run["COE"].status != "ok":
        notes = (f"COE: {coe_verdict(run['COE'])}",) + notes
        ok = run["COE"].ok
    return Figure(number, caption, (ResponsePanel(title, resp, states),), notes, ok=ok)


# -- plotext: text and HTML -------------------------------------------------------------------

def _panel_text(panel, width: int, mono: bool) -> str:
    from .bode import FreqPanel, freq_panel_text

    if isinstance(panel, FreqPanel):
        return freq_panel_text(panel, width, mono)
    if isinstance(panel, SPlanePanel):
        draw = plots.splane_figure if mono else plots.splane_ansi
        return draw(panel.value, width=width, height=18, title=panel.title)
    draw = plots.response_figure if mono else plots.response_ansi
    return draw(panel.response, width=width, title=panel.title, states=panel.states,
                names=panel.names)


def _notes_text(fig: Figure) -> str:
    return "".join(f"\n note: {n}" for n in fig.notes)


def figure_text(fig: Figure, width: int = 100) -> str:
    """The figure as plain text: its panels, then "Figure N  caption" and its notes."""
    body = "\n\n".join(_panel_text(p, width, True) for p in fig.panels)
    return f"{body}\n\n {fig.heading}{_notes_text(fig)}\n"


def figure_html(fig: Figure, width: int = 100) -> str:
    """The figure as an HTML page, in colour, with its caption and notes."""
    body = "\n\n".join(_panel_text(p, width, False) for p in fig.panels)
    page = plots.html_page(fig.heading, body, fig.heading)
    if fig.notes:
        extra = "".join(f"<p class=\"note\">note: {_html.escape(n)}</p>\n" for n in fig.notes)
        page = page.replace("</body></html>", extra + "</body></html>")
    return page


# -- matplotlib: SVG and PNG ------------------------------------------------------------------

def matplotlib_available() -> bool:
    """Whether matplotlib can be imported (the ``figures`` extra)."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return False
    return True


def figure_kinds() -> tuple[str, ...]:
    """The file kinds a figure is written as here: txt and html, and svg and png with
    matplotlib."""
    return ("txt", "html") + (("svg", "png") if matplotlib_available() else ())


_MPL_COLORS = {"red": "tab:red", "blue": "tab:blue", "green": "tab:green",
               "orange": "tab:orange", "magenta": "tab:pink", "cyan": "tab:cyan",
               "yellow": "tab:olive", "white": "tab:gray", "gray": "0.5"}
_MPL_MARKERS = {plots.OPEN_MARKER: "x", plots.DESIRED_MARKER: "o",
                plots.ACHIEVED_MARKER: "+", plots.ON_DESIRED_MARKER: "+"}


def _mpl_figure(fig: Figure):
    """A matplotlib Figure (no pyplot: no global state, no GUI backend)."""
    from matplotlib.figure import Figure as MplFigure

    from .bode import FreqPanel, mpl_freq_figure

    if fig.panels and isinstance(fig.panels[0], FreqPanel):
        return mpl_freq_figure(fig.panels[0], fig.heading + "".join(f"\nnote: {n}"
                                                                    for n in fig.notes))
    rows: list[tuple[Any, Any]] = []             # (panel, what) per axes
    for p in fig.panels:
        if isinstance(p, SPlanePanel):
            rows.append((p, None))
        else:
            rows += [(p, name) for name in p.names]
    splanes = [p for p, _ in rows if isinstance(p, SPlanePanel)]
    if splanes and len(splanes) == len(rows) and len(splanes) > 1:
        ncols = 2
        nrows = math.ceil(len(rows) / 2)
        mf = MplFigure(figsize=(10, 3.6 * nrows + 0.8), layout="constrained")
    else:
        ncols, nrows = 1, len(rows)
        mf = MplFigure(figsize=(9, 2.8 * max(1, nrows) + 0.8), layout="constrained")
    axes = mf.subplots(max(1, nrows), ncols, squeeze=False).ravel()
    for ax in axes[len(rows):]:
        ax.set_visible(False)
    for ax, (p, name) in zip(axes, rows):
        if isinstance(p, SPlanePanel):
            _mpl_splane(ax, p)
        else:
            _mpl_response(ax, p, name, first=name == p.names[0], last=name == p.names[-1])
    text = fig.heading + "".join(f"\nnote: {n}" for n in fig.notes)
    mf.supxlabel(text, fontsize=9, wrap=True)
    return mf


def _mpl_splane(ax, panel: SPlanePanel) -> None:
    groups = plots.pole_groups(panel.value)
    for g in groups:
        if g.points:
            ax.scatter([z.real for z in g.points], [z.imag for z in g.points],
                       marker=_MPL_MARKERS[g.marker], color=_MPL_COLORS[g.color],
                       s=60 if g.marker != plots.DESIRED_MARKER else 80,
                       facecolors="none" if g.marker == plots.DESIRED_MARKER else None,
                       label=g.label, zorder=3)
    ax.axhline(0, color="0.6", lw=0.8)
    ax.axvline(0, color="0.6", lw=0.8)
    box = plots.splane_boxes(groups)[0][1]
    ax.set_xlim(box[0], box[1])
    ax.set_ylim(box[2], box[3])
    ax.set_xlabel("Re s (1/s)")
    ax.set_ylabel("Im s (rad/s)")
    ax.set_title(panel.title, fontsize=10)
    ax.grid(True, lw=0.3)
    ax.legend(loc="lower left", bbox_to_anchor=(0, 1.08), ncol=3, frameon=False, fontsize=8)


def _mpl_response(ax, panel: ResponsePanel, name: str, first: bool, last: bool) -> None:
    import numpy as np

    resp = panel.response
    window = plots.default_window(resp)
    rows, quantity, unit = plots.panel_traces(resp, name, panel.states)
    factor, label = plots.panel_scale(resp, rows, window, unit)
    idx = plots.visible_samples(resp, window)
    t = np.asarray(resp.t, dtype=float)[idx]
    for tr in rows:
        ax.plot(t, np.asarray(tr.values, dtype=float)[idx] * factor, lw=1.2,
                color=_MPL_COLORS.get(tr.color, None), label=tr.label)
    ax.axhline(0, color="0.7", lw=0.6)
    if window[1] > window[0]:
        ax.set_xlim(*window)
    ax.set_ylabel(f"{quantity} ({label})" if label else quantity)
    ax.grid(True, lw=0.3)
    ax.legend(loc="lower left", bbox_to_anchor=(1.0, 0.0), frameon=False, fontsize=8)
    if first:
        ax.set_title(f"{panel.title}, {plots.window_text(resp, window)}", fontsize=10)
    if last:
        ax.set_xlabel("time (s)")


def figure_svg(fig: Figure) -> str:
    """The figure as SVG (matplotlib; ImportError without it)."""
    return _svg(_mpl_figure(fig))


def figure_png(fig: Figure, dpi: int = 110) -> bytes:
    """The figure as PNG (matplotlib; ImportError without it)."""
    return _png(_mpl_figure(fig), dpi)


def _svg(mf) -> str:
    import matplotlib

    with matplotlib.rc_context({"svg.hashsalt": "thesis1", "svg.fonttype": "none"}):
        buf = io.StringIO()
        mf.savefig(buf, format="svg", metadata={"Date": None})
    return buf.getvalue()


def _png(mf, dpi: int = 110) -> bytes:
    buf = io.BytesIO()
    mf.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()


def _matplotlib_makers(fig: Figure) -> dict[str, Callable[[], bytes]]:
    """The SVG and the PNG of ``fig`` (``svg``/``png`` → its bytes) from one matplotlib
    figure, built when the first is asked for and laid out once: its constrained layout — most
    of a save's time, the extents of every tick label — runs at the first save and the second
    save keeps those positions (``set_layout_engine("none")``).  The figure is let go once
    both are made."""
    held: dict[str, Any] = {}

    def made(render: Callable[[Any], Any], kind: str) -> Any:
        mf = held.get("figure")
        if mf is None:
            mf = held["figure"] = _mpl_figure(fig)
        out = render(mf)
        held.setdefault("made", set()).add(kind)
        if held["made"] >= {"svg", "png"}:
            held.clear()
        else:
            mf.set_layout_engine("none")
        return out

    return {"svg": lambda: made(_svg, "svg").encode("utf-8"),
            "png": lambda: made(_png, "png")}


def figure_files(fig: Figure, kinds: Sequence[str] | None = None
                 ) -> list[tuple[str, Callable[[IO[bytes]], None]]]:
    """(file name, write(binary file)) of each kind of the figure (default
    :func:`figure_kinds`)."""
    kinds = figure_kinds() if kinds is None else kinds
    makers: dict[str, Callable[[], bytes]] = {
        "txt": lambda: figure_text(fig).encode("utf-8"),
        "html": lambda: figure_html(fig).encode("utf-8"),
        **_matplotlib_makers(fig),
    }
    return [(f"{fig.stem}.{k}", lambda f, make=makers[k]: f.write(make())) for k in kinds]


def index_html(figures: Sequence[Figure], kinds: Sequence[str]) -> str:
    """A page listing every figure with its caption and links to its files."""
    items = []
    for fig in figures:
        links = " ".join(f'<a href="{fig.stem}.{k}">{k}</a>' for k in kinds)
        img = f'<br><img src="{fig.stem}.svg" alt="{_html.escape(fig.heading)}" width="720">' \
            if "svg" in kinds else ""
        notes = "".join(f"<br><small>note: {_html.escape(n)}</small>" for n in fig.notes)
        items.append(f"<li><b>Figure {fig.number}</b> {_html.escape(fig.caption)} "
                     f"[{links}]{notes}{img}</li>")
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>thesis1: the figures of chapter 4</title></head><body>\n"
            "<h1>The figures of chapter 4</h1>\n<ul>\n" + "\n".join(items) +
            "\n</ul>\n</body></html>\n")


# -- plotter output (INTER 15) ----------------------------------------------------------------

def response_figure_writers(run, stage: str, stem: str, title: str, width: int = 120
                            ) -> list[tuple[str, Callable[[IO[bytes]], None]]]:
    """(file name, write(binary file)) of one RUN1/RUN2 plot of plotter output: ``stem.txt``
    and ``stem.html`` always, ``stem.svg`` and ``stem.png`` with matplotlib — the kinds
    ``thesis1 figures`` writes.  Every panel of the response (displacement, velocity,
    effort …), over the default window."""
    resp = run[stage]
    names = tuple(plots.panels(resp))
    fig = Figure("", title, (ResponsePanel(title, resp, tuple(range(len(resp.state_labels))),
                                           names),), warning_lines(stage, resp.warnings))
    out: list[tuple[str, Callable[[IO[bytes]], None]]] = [
        (f"{stem}.txt", lambda f: f.write((plots.response_figure(
            resp, width=width, title=title) + "\n").encode("utf-8"))),
        (f"{stem}.html", lambda f: f.write(plots.response_html(
            resp, width=width, title=title).encode("utf-8"))),
    ]
    if matplotlib_available():
        made = _matplotlib_makers(fig)
        out.append((f"{stem}.svg", lambda f: f.write(made["svg"]())))
        out.append((f"{stem}.png", lambda f: f.write(made["png"]())))
    return out


#: What an earlier version's killed ``thesis1 figures`` left (io.temp_beside's names).
_OLD_TEMP = re.compile(r"\.(fig-.+|index\.html)\.[0-9a-f]{12}\.tmp\Z")


def write_figures(figures: Sequence[Figure], outdir: str | Path,
                  kinds: Sequence[str] | None = None,
                  advance: Callable[[int], None] | None = None) -> list[Path]:
    """Write every figure (and ``index.html``) into ``outdir``, each file whole (a temporary
    file, then a rename); first remove what a killed earlier write left there.  ``advance(1)``
    is called as each file is written (a progress bar).  Returns the paths written."""
    from ..io import atomic_write
    from ..output_set import remove_leftovers, temp_name

    kinds = figure_kinds() if kinds is None else tuple(kinds)
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    remove_leftovers(out)
    for e in os.scandir(out):
        if _OLD_TEMP.match(e.name) and e.is_file(follow_symlinks=False):
            with contextlib.suppress(OSError):
                os.unlink(e.path)
    written = []
    for fig in figures:
        for name, write in figure_files(fig, kinds):
            buf = io.BytesIO()
            write(buf)
            atomic_write(out / name, buf.getvalue(), temp_name=temp_name)
            written.append(out / name)
            if advance is not None:
                advance(1)
    atomic_write(out / "index.html", index_html(figures, kinds).encode("utf-8"),
                 temp_name=temp_name)
    written.append(out / "index.html")
    if advance is not None:
        advance(1)
    return written
