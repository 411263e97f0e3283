"""Two palette commands on the current design: the closed-loop sweep of one bearing parameter
with K held (:func:`thesis1.analysis.sweep.closed_loop_sweep`, in a worker thread, shown in a
:class:`SweepScreen`), and the export of the design (:mod:`thesis1.present.export`: a .mat, a
python-control script, the run's JSON) into the app's output folder, also in a worker.

The app computes nothing itself: the sweep is the analysis layer's, the files'
bytes the presenters'; this module only starts the workers and shows what they return.
"""

from __future__ import annotations

from functools import partial
from pathlib import Path
from typing import Any, Callable, Iterator

from ..printable import printable
from .compare_screen import CompareScreen

__all__ = ["SweepScreen", "design_commands", "start_closed_loop_sweep", "export_design",
           "sweep_values_of", "SWEEP_SPAN", "SWEEP_STEPS", "EXPORT_SUFFIX", "export_path"]

#: The sweep runs from (1 − SPAN) to (1 + SPAN) times the model's own value ...
SWEEP_SPAN = 0.5
#: ... in this many values (the stable range's ends are bisected between them).
SWEEP_STEPS = 201
EXPORT_SUFFIX = {"mat": ".mat", "python": ".py", "json": ".json"}
_EXPORT_HELP = {"mat": "A, B, C, K (and L), the poles, the units as a MATLAB file",
                "python": "a numpy + python-control script printing the closed-loop poles",
                "json": "the run's JSON document"}


class SweepScreen(CompareScreen):
    """The closed-loop sweep's sentences (K, the stable range, its ends) and its figure (the
    closed loop's Re λ against the parameter, the open loop's beside it); escape closes."""


def sweep_values_of(model: Any, key: str):
    """The values swept: :data:`SWEEP_STEPS` from (1 ∓ :data:`SWEEP_SPAN`) × the model's."""
    from ..analysis.sweep import sweep_values

    nominal = float(getattr(model.rotor, key))
    return sweep_values((1 - SWEEP_SPAN) * nominal, (1 + SWEEP_SPAN) * nominal, SWEEP_STEPS)


def start_closed_loop_sweep(screen: Any, key: str) -> None:
    """Sweep INTER parameter ``key`` of the screen's model with its K held (a worker); the
    result opens a :class:`SweepScreen`, a failure is a notice."""
    app = screen.app
    model, pole_set = screen.model, screen.pole_set
    if getattr(model, "rotor", None) is None:
        app.notice("the closed-loop sweep is for a rotor (a bearing parameter)",
                   severity="warning")
        return
    values = sweep_values_of(model, key)

    def work() -> None:
        from ..analysis.sweep import closed_loop_sweep
        from ..model import with_system
        from ..present.plots import uncolorize
        from ..present.sweep import closed_loop_figure, closed_loop_lines

        with_system(model)
        try:
            result = closed_loop_sweep(model, key, values, pole_set)
            text = "\n".join(closed_loop_lines(result)) + "\n\n" + uncolorize(
                closed_loop_figure(result, width=100, height=22))
        except (ValueError, ArithmeticError) as e:
            app.call_from_thread(app.notice, f"closed-loop sweep: {e}", title="sweep",
                                 severity="error")
            return
        title = (f"Closed-loop sweep — model {printable(model.name)}, pole set {pole_set}: "
                 f"{key} from {values[0]:.6g} to {values[-1]:.6g}, K held")
        app.call_from_thread(app.push_screen, SweepScreen(title, text))

    app.notice(f"sweeping {key} with K held…")
    app.run_worker(work, thread=True, exclusive=False, group="sweep", exit_on_error=False)


def export_path(app: Any, model: Any, pole_set: int, to: str) -> Path:
    """Where the export goes: ``<output folder>/<model>-set<N>-design<suffix>``."""
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in model.name) or "model"
    return Path(app.outdir) / f"{safe}-set{pole_set}-design{EXPORT_SUFFIX[to]}"


def export_design(screen: Any, to: str = "python") -> None:
    """Write the screen's current design in format ``to`` into the output folder (a worker);
    the notice says where, or why not."""
    app = screen.app
    r = screen.run_result
    if r is None or "COE" not in r:
        why = "the stages are still being computed" if r is None else \
            (r.error or "the run stopped before COE")
        app.notice(f"no design to export: {why}", severity="warning")
        return
    path = export_path(app, screen.model, r.pole_set, to)

    def work() -> None:
        from ..io import atomic_write
        from ..present.export import ExportError, export_bytes

        try:
            data = export_bytes(r, to, str(app.path))
            path.parent.mkdir(parents=True, exist_ok=True)
            atomic_write(path, data)
        except (OSError, ExportError) as e:
            app.call_from_thread(app.notice, f"not exported: {getattr(e, 'strerror', None) or e}",
                                 title="export", severity="error")
            return
        app.call_from_thread(app.notice, f"exported the design ({to}) to {path}", timeout=6)

    app.run_worker(work, thread=True, exclusive=False, group="outputs", exit_on_error=False)


def design_commands(screen: Any) -> Iterator[tuple[str, Callable[[], Any], str]]:
    """The palette's commands of this module: export in each format, the closed-loop sweep of
    each bearing parameter (rotors only)."""
    from ..model import INTER_PARAMETERS

    for to in EXPORT_SUFFIX:
        yield (f"export design: {to}", partial(export_design, screen, to),
               _EXPORT_HELP[to] + " (x: python), into the output folder")
    if getattr(screen.model, "rotor", None) is not None:
        for number, key, label, _ in INTER_PARAMETERS:
            yield (f"closed-loop sweep: {number} {label}",
                   partial(start_closed_loop_sweep, screen, key),
                   f"{key} ±{SWEEP_SPAN:.0%} with K held: the closed-loop eigenvalues and "
                   f"the stable range")
