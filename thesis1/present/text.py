"""The text listing of runs: THESIS1's printout, stage by stage.

Each run starts with its model and the INTER parameters, then every stage under ``[NAME]`` with
its sections as the Fortran printed them — the heading between rules, matrices as E15.8 — or,
with numerical output off (INTER 13), the stage's one-line summary.  With graphical output on
(INTER 14) RUN1 and RUN2 are drawn with plotext.  The last line says ``RESULT: ok`` or
``RESULT: FAILED`` and the warnings.

Everything the user wrote (names, descriptions, labels) goes through
:func:`~thesis1.present.format.printable`: a model name cannot start a line of its own.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Iterator, Sequence

from ..model import INTER_PARAMETERS
from ..stages import STAGE_NAMES, Run
from .findings import finding_text, stopped_text
from .format import pole_text, printable
from .results import Kind, Section, sections
from .results import stage_summary as _stage_summary
from .tables import listing, section_lines

__all__ = ["RULE", "WIDTH", "fit_lines", "format_section", "run_text", "iter_text", "text_report",
           "stage_summary", "SummaryRow", "summary_row", "summary_text"]

RULE = "-" * 52
#: The columns a listing takes when nothing says otherwise (not a terminal, no --width).
WIDTH = 80


def format_section(section: Section, plots: bool = False, width: int = WIDTH) -> str:
    """One section as THESIS1 printed it: the heading between rules, then the values (an
    s-plane ``width`` columns wide drawn when ``plots``, else its poles listed)."""
    head = f"        {RULE}\n        ***  {printable(section.heading)}  ***\n        {RULE}"
    if plots and section.kind == Kind.SPLANE:
        from .plots import splane_figure

        return head + "\n" + splane_figure(section.value, width=width, height=20)
    return head + "\n" + "\n".join(section_lines(section, listing(width)))


def fit_lines(text: str, width: int = WIDTH) -> str:
    """``text`` with every line longer than ``width`` broken at spaces, each continuation
    indented four more than its line (a word longer than the room is cut: nothing is lost)."""
    import textwrap

    out = []
    for line in text.split("\n"):
        if len(line) <= width:
            out.append(line)
            continue
        lead = line[:len(line) - len(line.lstrip(" "))]
        if len(lead) > width // 2:
            lead = lead[:width // 2]
        out += textwrap.wrap(line.strip(" "), width=width, initial_indent=lead,
                             subsequent_indent=lead + "    ", break_on_hyphens=False,
                             drop_whitespace=True) or [line[:width]]
    return "\n".join(out)


def stage_summary(run: Run, stage: str) -> str:
    """One line saying what ``stage`` of ``run`` found (or why it was not reached)."""
    return printable(_stage_summary(run, stage))


def _parameters_block(model, poles) -> str:
    lines = []
    if model.is_rotor:
        r = model.rotor
        for num, key, label, unit in INTER_PARAMETERS:
            v = getattr(r, key)
            u = r.angle_unit if key == "attitude_angle" else unit
            lines.append(f" {num:2d}-{label} : {v:g} {u}".rstrip())
        if r.film != "pi":
            lines.append(f"    film: {r.film} (eq. 3.5)")
    else:
        lines.append(f" system: n = {model.n} states, m = {model.m} inputs"
                     + (f", {len(model.C)} outputs" if model.C is not None else ""))
    lines.append(f"  desired poles : {pole_text(poles)}")
    lines.append(f" 13-NUMERICAL OUTPUT : {'yes' if model.numerical_output else 'no'}")
    lines.append(f" 14-GRAPHICAL OUTPUT : {'yes' if model.graphical_output else 'no'}")
    lines.append(f" 15-PLOTTER OUTPUT : {'yes' if model.plotter_output else 'no'}")
    return "\n".join(lines)


def run_text(run: Run, plots: bool | None = None, width: int = WIDTH) -> str:
    """The listing of one run: parameters, then every stage under the Fortran headings.

    ``plots``: draw RUN1/RUN2 (None: as the model's graphical output, INTER 14, says);
    ``width``: the columns the plots take (the terminal's, ``thesis1 run --width``).
    """
    model = run.model
    bar = "=" * 78
    title = f" MODEL {printable(run.label)}" + (
        f" — {printable(model.description)}" if model.description else "")
    out = [bar, title, bar, _parameters_block(model, run.poles), ""]
    draw = model.graphical_output if plots is None else plots
    for stage in STAGE_NAMES:
        if stage not in run:           # not reached, or a stage this model does not have (OBS)
            continue
        out.append(f" [{stage}]")
        if model.numerical_output:
            for section in sections(run[stage]):
                out.append(format_section(section, draw, width))
        else:
            out.append(" " + stage_summary(run, stage))
        if draw and stage in ("RUN1", "RUN2"):
            from .plots import response_figure

            out.append(response_figure(run[stage], width=width, height=28,
                                       title=printable(f"{stage} — model {run.label}")))
        if draw and stage == "FREQ":
            from .bode import bode_text

            out.append(bode_text(run[stage], width=width,
                                 title=printable(f"FREQ — model {run.label}")))
        out.append("")
    if run.error:
        out.append(f" STOPPED: {printable(stopped_text(run.error))}")
    out.append(f" RESULT: {'ok' if run.ok else 'FAILED'}" +
               ("" if not run.warnings else " — " + " | ".join(
                   printable(finding_text(w, with_stage=True)) for w in run.warnings)))
    return fit_lines("\n".join(out), width) + "\n"


def iter_text(runs: Iterable[Run], plots: bool | None = None,
              width: int = WIDTH) -> Iterator[str]:
    """The listing run by run (to write it out without holding all of it)."""
    for i, r in enumerate(runs):
        yield ("\n" if i else "") + run_text(r, plots, width)


def text_report(runs: Sequence[Run], plots: bool | None = None, width: int = WIDTH) -> str:
    """All runs as text, one after the other."""
    return "".join(iter_text(runs, plots, width))


# -- the summary that ends ``thesis1 run`` -----------------------------------------------------

@dataclass(frozen=True)
class SummaryRow:
    """What the summary says of one run (kept after the run itself is let go)."""

    model: str
    pole_set: int
    method: str
    status: str                       # "ok", "FAILED", "stopped"
    worst_pole_error: float | None    # COE's largest relative pole error
    stability: str | None             # COE's verdict on A + B K


def summary_row(run: Run) -> SummaryRow:
    """The summary's row of ``run``."""
    coe = run["COE"] if "COE" in run else None
    gain = run["GAIN"] if "GAIN" in run else None
    verdict = getattr(coe, "closed_loop_stability", None) if coe is not None else None
    return SummaryRow(model=run.model.name, pole_set=run.pole_set,
                      method=getattr(gain, "method", None) or run.model.method or "",
                      status="stopped" if run.error else ("ok" if run.ok else "FAILED"),
                      worst_pole_error=None if coe is None else float(coe.max_pole_error),
                      stability=None if verdict is None else verdict.verdict)


_STABLE = {"asymptotically stable": "stable", "marginally stable": "marginal",
           "unstable": "UNSTABLE"}


def summary_text(rows: Sequence[SummaryRow], width: int = WIDTH) -> str:
    """The one-screen summary: a line per run (model, pole set, method, status, worst pole
    error, closed loop stable or not), the model names cut with "…" to fit ``width``."""
    failed = sum(r.status != "ok" for r in rows)
    head = (f" SUMMARY: {len(rows)} run{'s' if len(rows) != 1 else ''}, "
            f"{len(rows) - failed} ok" + (f", {failed} not" if failed else ""))
    cells = [(printable(r.model), str(r.pole_set), printable(r.method), r.status,
              "—" if r.worst_pole_error is None else f"{r.worst_pole_error:.1e}",
              "—" if r.stability is None else _STABLE.get(r.stability, r.stability))
             for r in rows]
    header = ("model", "set", "method", "status", "pole error", "closed loop")
    widths = [max([len(header[i])] + [len(c[i]) for c in cells]) for i in range(6)]
    room = width - 1 - sum(widths[1:]) - 2 * 5
    widths[0] = max(5, min(widths[0], room))

    def cut(text: str, w: int) -> str:
        return text if len(text) <= w else text[:w - 1] + "…"

    def line(c: Sequence[str]) -> str:
        parts = [cut(c[0], widths[0]).ljust(widths[0]), c[1].rjust(widths[1]),
                 cut(c[2], widths[2]).ljust(widths[2]), c[3].ljust(widths[3]),
                 c[4].rjust(widths[4]), c[5]]
        return (" " + "  ".join(parts)).rstrip()

    return fit_lines("\n".join([head, line(header)] + [line(c) for c in cells]), width) + "\n"
