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

from typing import Iterable, Iterator, Sequence

from ..findings import Finding
from ..model import INTER_PARAMETERS
from ..stages import STAGE_NAMES, Run
from .findings import finding_text
from .format import pole_text, printable
from .results import Kind, Section, sections
from .results import stage_summary as _stage_summary
from .tables import LISTING, section_lines

__all__ = ["RULE", "format_section", "run_text", "iter_text", "text_report", "stage_summary"]

RULE = "-" * 52


def format_section(section: Section, plots: bool = False) -> str:
    """One section as THESIS1 printed it: the heading between rules, then the values (an
    s-plane drawn when ``plots``, else its poles listed)."""
    head = f"        {RULE}\n        ***  {printable(section.heading)}  ***\n        {RULE}"
    if plots and section.kind == Kind.SPLANE:
        from .plots import splane_figure

        return head + "\n" + splane_figure(section.value, width=100, height=20)
    return head + "\n" + "\n".join(section_lines(section, LISTING))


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


def run_text(run: Run, plots: bool | None = None) -> str:
    """The listing of one run: parameters, then every stage under the Fortran headings.

    ``plots``: draw RUN1/RUN2 (None: as the model's graphical output, INTER 14, says).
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
                out.append(format_section(section, draw))
        else:
            out.append(" " + stage_summary(run, stage))
        if draw and stage in ("RUN1", "RUN2"):
            from .plots import response_figure

            out.append(response_figure(run[stage], width=100, height=28,
                                       title=printable(f"{stage} — model {run.label}")))
        if draw and stage == "FREQ":
            from .bode import bode_text

            out.append(bode_text(run[stage], width=100,
                                 title=printable(f"FREQ — model {run.label}")))
        out.append("")
    if run.error:
        out.append(f" STOPPED: {printable(run.error)}")
    out.append(f" RESULT: {'ok' if run.ok else 'FAILED'}" +
               ("" if not run.warnings else " — " + " | ".join(printable(
                   finding_text(w, with_stage=True) if isinstance(w, Finding) else w)
                   for w in run.warnings)))
    return "\n".join(out) + "\n"


def iter_text(runs: Iterable[Run], plots: bool | None = None) -> Iterator[str]:
    """The listing run by run (to write it out without holding all of it)."""
    for i, r in enumerate(runs):
        yield ("\n" if i else "") + run_text(r, plots)


def text_report(runs: Sequence[Run], plots: bool | None = None) -> str:
    """All runs as text, one after the other."""
    return "".join(iter_text(runs, plots))
