"""The main screen: THESIS1's INTER menu on the left, its stages on the right.

THESIS1 (Appendix III) asked for the fifteen INTER parameters, listed them, let the user change
any by its number, and then went through ABMAT, EIGEN, RUN1, COM, TMAT, ATRA, SEIG, DEIG, GAIN,
COE and RUN2, printing each stage's matrices.  The screen keeps that shape: the menu is always on
screen, a number picks a parameter, enter edits it, and every accepted edit runs all the stages
again — in a worker, through :mod:`thesis1.app.engine` — while the user stays on the stage they
were reading.  Below INTER's fifteen, the menu lists what THESIS1 fixed in its code and a models
file may set: the placement method, DEIG's desired form, the RUN1/RUN2 settings, C, the
observer, the specifications.

What the session holds (the models, their saved copies, undo and redo, pole sets, paths, the
highlighted row) is :class:`thesis1.app.session.Session`, a plain object the App and the screen
share.  The screen shows it through reactive attributes that its widgets bind (``data_bind``):
``subject`` (the model and pole set shown: its watcher starts the engine), ``run_result``,
``problems``, ``stage``, ``busy``, the menu's ``rows`` and ``heading``.  The widgets each do one
job and draw themselves: :class:`~thesis1.app.menu_panel.MenuPanel` (the menu, the detail, the
edit line), :class:`~thesis1.app.stage_panel.StagePanel` (the stage shown, its banner), the
stage bar.  Keys are Textual's bindings, routed by the focus, each finished before the next is
read (:meth:`InterScreen.take_input`).

The screen computes nothing on the event loop: an edit is validated in a worker (the keys after
it wait for the answer), the engine's results come back as their workers' results
(``Worker.StateChanged``, one handler) and are shown as they are; what failed or warned marks
its stage in the stage bar and stays in a banner until the next run.  A run that takes long
(robust's Tits–Yang, a large system) runs in a child process that ``q``, ``ctrl+q`` or a new
edit ends at once; the stage bar shows how long it has been computing.  What the screen says
goes to the App's notices; a save it asks of the App with its own callback, which the App calls
when the save ends — the App never reaches into the screen.
"""

from __future__ import annotations

import dataclasses
import threading
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Sequence

from textual import events, on, work
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal
from textual.reactive import var
from textual.screen import Screen
from textual.widgets import Footer
from textual.worker import (
    Worker,
    WorkerCancelled,
    WorkerFailed,
    WorkerState,
    get_current_worker,
)

from ..model import Model, ModelError, bundled_models_path
from ..printable import printable
from ..stage_order import STAGE_NAMES, stage_names
from .banner import Problem, run_problems, stage_marks
from .commands import InterCommands
from .edit_line import EditLine
from .edits import apply_edit
from .engine import EngineJob, compared, in_process, run_engine, warm_up
from .inter_menu import InterMenu, minimal_width, natural_width
from .menu_panel import Heading, MenuPanel
from .menu_rows import MenuRow, RowKind, change_text, menu_rows
from .messages import StageSelected, WriteFailed, Written
from .session import RowId, Session, copy_name, is_bundled, row_id, shown_path
from .stage_bar import StageBar
from .stage_panel import Shown, StagePanel
from .stage_view import StageView
from .time_keys import TIME_BINDINGS, TimeAxisKeys
from .typed import typed_values

if TYPE_CHECKING:
    from ..stages import Run
    from .save_dialog import SaveDialog

__all__ = ["InterScreen", "menu_width"]

INTRO = ("INTER 1–8 are the bearing (a general system lists A, B instead), 9–12 the desired "
         "poles a ± bj, c, d (any of them also takes the whole list, or specifications such "
         "as overshoot = 0.1, settling_time = 4), 13 numerical output (the matrices), 14 "
         "graphical output (the plots), 15 plotter output (writes the report, traces and "
         "plots to the output folder after every run).  Below them: the placement method, "
         "DEIG's desired form, C, the observer and the RUN1/RUN2 settings (an empty value "
         "restores THESIS1's default).  ✗ in the stage bar: a check failed; !: a warning.  "
         "x exports the design; ctrl+p “Screenshot” (Textual's own) saves the screen as SVG.")

DIGIT_WINDOW = 1.0      # seconds in which "1" then "3" means 13
MIN_MENU = 31           # the menu's width in 80 columns: 49 left for a 4×4 matrix
#: After this many seconds of computing, the stage bar counts the seconds.
PROGRESS_AFTER = 1.0


def menu_width(total: int, natural: int, minimal: int = MIN_MENU) -> int:
    """The INTER menu's width in a ``total``-column terminal: what its labels need in full
    (``natural``), but never more than leaves the stage panel 60 % of the width (49 columns at
    least); never less than :data:`MIN_MENU` nor than ``minimal`` (every number whole, every
    label at least its shortest whole words)."""
    panel = max(49, -(-total * 3 // 5))
    return max(MIN_MENU, minimal, min(natural, total - panel))


class InterScreen(TimeAxisKeys, Screen):
    """The main screen: shows the app's :class:`Session` (see the module's docstring)."""

    COMMANDS = {InterCommands}

    BINDINGS = [
        Binding("n,right", "step(1)", "next", key_display="n", group=Binding.Group("stage"),
                tooltip="next stage (also when the stage panel has the keys)"),
        Binding("p,left", "step(-1)", "prev", key_display="p", group=Binding.Group("stage"),
                tooltip="previous stage"),
        Binding("e", "edit", "edit", show=False,
                tooltip="edit the highlighted parameter (enter too; 13–15: switch it)"),
        Binding("question_mark", "help", "help", key_display="?", tooltip="this help"),
        Binding("left_square_bracket", "pole_set(-1)", "pole set", key_display="[",
                group=Binding.Group("set"), tooltip="previous pole set of the model"),
        Binding("right_square_bracket", "pole_set(1)", "pole set", key_display="]",
                group=Binding.Group("set"), tooltip="next pole set of the model"),
        Binding("m", "pick_model", "model", tooltip="pick another model of the file"),
        Binding("s", "save", "save",
                tooltip="save the parameters to the models file (or a copy)"),
        Binding("w", "write", "write",
                tooltip="write the report, JSON, traces (CSV) and plots (text, HTML) to the "
                        "output folder"),
        Binding("c", "compare", "compare",
                tooltip="compare the placement methods on this model; apply one"),
        Binding("q", "request_quit", "quit",
                tooltip="quit (asks first when there are unsaved edits)"),
        Binding("r", "run", "run", show=False, tooltip="run all stages again"),
        Binding("u,ctrl+z", "undo", "undo", show=False, key_display="u",
                tooltip="undo the last edit of this model (again: the one before)"),
        Binding("U,ctrl+y", "redo", "redo", show=False, key_display="U",
                tooltip="redo the edit last undone"),
        Binding("x", "export_design('python')", "export", show=False,
                tooltip="export the design as a python-control script into the output folder "
                        "(the palette: .mat, JSON)"),
        Binding("y", "copy_gain('numpy')", "copy K", show=False,
                tooltip="copy GAIN's K as a NumPy literal (every digit; MATLAB: the palette)"),
        Binding("tab", "toggle_focus", "panel", show=False,
                tooltip="the keys to the stage panel (↑ ↓ PgUp PgDn scroll it) and back to "
                        "the menu"),
    ] + [Binding(str(d), f"digit({d})", "parameter", show=False, key_display="1–15",
                 tooltip="select parameter 1–15 by its INTER number (1 then 3: 13)")
         for d in range(10)] + TIME_BINDINGS        # RUN1/RUN2: zoom and pan the time axis

    #: The model and pole set shown; its watcher starts the engine on them.
    subject: var[tuple[Model, int] | None] = var(None, init=False)
    #: The last run of the engine on ``subject`` (None while computing the first).
    run_result: var[Run | None] = var(None, init=False, always_update=True)
    #: The stage shown (its name).  A ``var``, not a ``reactive``: its watcher redraws what
    #: shows it; a reactive would also repaint the whole screen on every change.
    stage: var[str] = var("ABMAT", init=False)
    #: The engine is computing a run for the latest edit (the stage bar shows it).
    busy: var[bool] = var(False, init=False)
    #: What the stage bar shows besides ``stage`` and ``busy`` (bound to it: data_bind).
    stage_names: var[tuple[str, ...]] = var(tuple, init=False)
    reached: var[frozenset[str]] = var(frozenset(), init=False)
    marks: var[dict[str, str]] = var(dict, init=False)
    stopped: var[bool] = var(False, init=False)
    progress: var[str] = var("", init=False)
    #: What failed or warned in the last run (the banner; the stage bar's marks).
    problems: var[tuple[Problem, ...]] = var(tuple, init=False)
    #: The model's pole sets and output switches, as the stage panel needs them.
    shown: var[Shown] = var(Shown, init=False)
    #: The menu of the model shown, and its title (bound to the menu panel).
    rows: var[tuple[MenuRow, ...]] = var(tuple, init=False)
    heading: var[Heading] = var(Heading, init=False)

    def __init__(self) -> None:
        super().__init__()
        #: The workers of the latest run and comparison: what another worker reports is stale.
        self.engine_worker: Worker | None = None
        self.compare_worker: Worker | None = None
        self.compare_of = ("", 1)               # the model and pole set being compared
        #: The engine's child processes (the latest is ``job``): ended by :meth:`stop_engine`.
        self.job: EngineJob | None = None
        self.jobs: list[EngineJob] = []
        self.digits = ("", 0.0)
        self.key_time: float | None = None      # the time of the key being handled
        self.busy_since = 0.0
        self.progress_timer: Any = None
        self.write_lock = threading.Lock()
        #: The validation in flight (its worker, and what to do with its answer): the keys
        #: that come meanwhile wait for it (:meth:`take_input`).
        self.validation: tuple[Worker, Callable[[Any], None]] | None = None

    # -- layout ----------------------------------------------------------------------------

    def compose(self) -> ComposeResult:
        yield StageBar(id="stage-bar").data_bind(
            InterScreen.stage, InterScreen.busy, InterScreen.reached, InterScreen.stopped,
            InterScreen.progress, names=InterScreen.stage_names, problems=InterScreen.marks)
        with Horizontal(id="body"):
            yield MenuPanel(id="left").data_bind(InterScreen.rows, InterScreen.heading)
            yield StagePanel(id="right").data_bind(InterScreen.stage, InterScreen.problems,
                                                   InterScreen.shown, run=InterScreen.run_result)
        yield Footer(compact=True, show_command_palette=False)

    @property
    def session(self) -> Session:
        return self.app.session

    @property
    def panel(self) -> MenuPanel:
        return self.query_one(MenuPanel)

    def on_mount(self) -> None:
        self.panel.outdir_label = self.session.outdir_label
        self.show_model(carry=None, run=False)      # the menu: in the first frame
        self.stage_names = self.names               # and the stage bar (no engine needed)
        self.set_focus(self.query_one(InterMenu))
        self.lay_out()
        # then the first run: the engine's processes readied and the engine imported after
        # the first frame is drawn, not before it
        self.call_after_refresh(self.first_run)
        if any(in_process(m) for m in self.session.model_list()):
            self.warm_up_worker()           # a long run of this file: its server ready

    def first_run(self) -> None:
        self.app.ready_engine()
        self.show_model()

    def on_resize(self) -> None:
        self.lay_out()

    def lay_out(self) -> None:
        """Share the width: the menu what its labels need, the stage panel the rest."""
        width = self.size.width or 80
        menu = self.query_one(InterMenu)
        left = menu_width(width, natural_width(menu.rows) + 2, minimal_width(menu.rows) + 2)
        self.panel.styles.width = left
        for rack in self.query("ToastRack"):        # Textual's toasts: over the menu
            rack.styles.width = left
        self.fit_menu_height()
        self.heading = self.heading_now()

    def fit_menu_height(self) -> None:
        """The menu as tall as its rows, leaving room under it for the detail or the edit."""
        height = (self.size.height or 24) - 2          # stage bar, footer
        reserve = 7 if self.panel.editing else 4
        self.query_one(InterMenu).styles.max_height = max(4, height - 1 - reserve)

    # -- state -----------------------------------------------------------------------------

    @property
    def model(self) -> Model:
        return self.session.model

    @property
    def pole_set(self) -> int:
        return self.session.pole_set

    @property
    def names(self) -> tuple[str, ...]:
        """The stages of the current model (OBS only when it asks for an observer)."""
        return stage_names(self.model)

    @property
    def stage_index(self) -> int:
        names = self.names
        return names.index(self.stage) if self.stage in names else 0

    def menu_rows(self) -> list[MenuRow]:
        return menu_rows(self.model, self.pole_set)

    def heading_now(self) -> Heading:
        s = self.session
        return Heading(self.model.name, s.file_label, s.is_edited(), self.pole_set,
                       len(self.model.pole_sets), self.size.width >= 100)

    def show_model(self, carry: RowId | None | str = "keep", run: bool = True) -> None:
        """The session's model changed (an edit, undo, a pole set, another model, a save):
        its menu and title — the one place they are refreshed — and a run when its values
        changed.  ``carry``: the row to highlight (by identity) — "keep" the one highlighted
        now, None the model's own last one; ``run``: False for the menu alone (the first
        frame)."""
        rows = tuple(self.menu_rows())
        self.rows = rows                    # bound: the menu panel shows them
        if carry != "keep":
            self.panel.select_row(self.session.highlighted_index(rows, carry))
        self.session.highlight(self.panel.current_row)
        self.heading = self.heading_now()
        if run:
            self.subject = (self.model, self.pole_set)

    # -- watchers ------------------------------------------------------------------------------

    def watch_subject(self, old: tuple[Model, int] | None,
                      new: tuple[Model, int] | None) -> None:
        if new is None:
            return
        model = new[0]
        self.stage_names = self.names
        self.shown = Shown(len(model.pole_sets), model.numerical_output,
                           model.graphical_output)
        if old is not None and old[1] == new[1] and old[0].name == model.name and \
                dataclasses.replace(old[0], numerical_output=model.numerical_output,
                                    graphical_output=model.graphical_output) == model:
            return                          # 13/14 change only what is shown
        self.compute()

    def watch_run_result(self, r: Run | None) -> None:
        self.reached = frozenset(r.stages) if r is not None else frozenset()
        self.stopped = bool(r is not None and r.error)

    def watch_problems(self, problems: tuple[Problem, ...]) -> None:
        self.marks = dict(stage_marks(problems))

    def watch_busy(self, busy: bool) -> None:
        if not busy:
            self.progress = ""
        if busy:
            self.busy_since = time.monotonic()
            if self.progress_timer is None:
                self.progress_timer = self.set_interval(0.5, self.show_progress)
        elif self.progress_timer is not None:
            self.progress_timer.stop()
            self.progress_timer = None

    def show_progress(self) -> None:
        """Work over a second: the stage bar says how long it has been computing."""
        took = time.monotonic() - self.busy_since
        if self.busy and took >= PROGRESS_AFTER:
            self.progress = f"{took:.0f} s"

    def keep_stage(self) -> None:
        """After a change of model: the same stage, or the one before it when the new model
        has no such stage (OBS)."""
        names = self.names
        if self.stage not in names:
            order = [s for s in STAGE_NAMES[: STAGE_NAMES.index(self.stage)] if s in names]
            self.stage = order[-1] if order else names[0]

    # -- the engine, in a worker -----------------------------------------------------------

    def compute(self) -> None:
        """Run all stages on the current model and pole set (never blocks the screen); a run
        still going is replaced (its worker cancelled, its process, if it has one, ended)."""
        self.busy = True
        self.engine_worker = self.engine_run(self.model, self.pole_set)

    @work(thread=True, group="engine", exit_on_error=False, description="the stages")
    def engine_run(self, model: Model, pole_set: int) -> tuple[str, Any] | None:
        """The stages on ``model``; a run that a newer one replaced stops (its process is
        ended) and returns None — it ends as a worker that succeeded, not one cancelled, so
        that whoever waits for the workers is not told of a cancellation that is routine."""
        worker = get_current_worker()
        return run_engine(model, pole_set,
                          lambda: worker.is_cancelled or worker is not self.engine_worker,
                          self._started)

    @work(thread=True, exclusive=True, group="compare", exit_on_error=False,
          description="the methods compared")
    def compare_run(self, model: Model, pole_set: int) -> tuple[str, Any] | None:
        worker = get_current_worker()
        return run_engine(model, pole_set, lambda: worker.is_cancelled, self._started,
                          func=compared)

    @work(thread=True, group="warm-up", exit_on_error=False, description="engine server")
    def warm_up_worker(self) -> None:
        warm_up()

    # -- validation, in a worker -------------------------------------------------------------

    def validate(self, make: Callable[[], Model], then: Callable[[Any], None]) -> None:
        """Validate off the event loop: ``make()`` (a new model, validated as a models file is:
        the System built, the crate search run) in a worker; ``then`` gets the model or the
        exception it raised.  Until the answer is in, the keys wait (:meth:`take_input`): a
        key typed after the enter that commits an edit goes where that edit's answer sends
        it (the edit line when refused, the menu when taken)."""
        self.validation = (self.validate_run(make), then)

    @work(thread=True, group="validate", exit_on_error=False, description="the edit validated")
    def validate_run(self, make: Callable[[], Model]) -> Any:
        try:
            return make()
        except Exception as e:  # noqa: BLE001 — the answer: shown, the app and edits stay
            return e

    async def validated(self) -> None:
        """The validation in flight answered and its answer applied (once: by the key that
        waits for it or by the worker's end, whichever comes first)."""
        pending = self.validation
        if pending is None:
            return
        worker, then = pending
        try:
            out = await worker.wait()
        except (WorkerFailed, WorkerCancelled) as e:
            out = e
        if self.validation is not pending:
            return
        self.validation = None
        then(out)

    def _started(self, job: EngineJob) -> None:
        """A worker's child process started (from the worker's thread)."""
        self.jobs = [j for j in self.jobs if j.process.is_alive()] + [job]
        self.job = job

    def stop_engine(self) -> None:
        """End a run (or a comparison) in progress now (quitting)."""
        self.workers.cancel_group(self, "engine")
        self.workers.cancel_group(self, "compare")
        for job in self.jobs:
            job.cancel()
        self.jobs.clear()

    @on(Worker.StateChanged)
    async def _worker_changed(self, event: Worker.StateChanged) -> None:
        """Every worker's end, in one place: a validation's answer applied, a result of the
        latest run or comparison shown, a stale one (a newer edit is computing) dropped."""
        worker, state = event.worker, event.state
        if self.validation is not None and worker is self.validation[0]:
            if worker.is_finished:
                await self.validated()
            return
        if state not in (WorkerState.SUCCESS, WorkerState.ERROR):
            if worker is self.compare_worker and state == WorkerState.CANCELLED:
                self.compare_worker = None
            return
        if state == WorkerState.SUCCESS:
            out = worker.result
        else:
            out = ("error", f"{type(worker.error).__name__}: {worker.error}")
        if worker is self.engine_worker:
            if out is not None:
                kind, value = out
                (self.computed if kind == "ok" else self.engine_failed)(value)
        elif worker is self.compare_worker:
            self.compare_worker = None
            if out is not None:
                self.compare_done(*out)

    def engine_failed(self, error: str) -> None:
        self.busy = False
        self.problems = (Problem("", "failed", f"engine error: {error}"),)
        self.notice(error, title="engine error", severity="error", timeout=8)
        self.run_result = None

    def computed(self, result: Run) -> None:
        self.busy = False
        self.problems = tuple(run_problems(result))
        self.run_result = result
        if self.model.plotter_output:
            self.write_outputs(result, "plotter output")

    # -- keys, in the order they came -------------------------------------------------------

    async def take_input(self, event: events.Key | events.Paste) -> bool:
        """A key (or a paste) handled now, before the next one is looked at; False: left to
        Textual's own routing (the priority keys: the palette, ctrl+q; keys no binding has).

        Textual forwards a key to the widget focused when the app reads it and runs its
        binding only once the key has bubbled back up, so in a burst a key could overtake
        the one before, or reach the menu after an enter that was opening the edit line (a
        clearance of 3 m committed where 0.0003 was typed).  Here each key does what it
        does — an edit of the text, an edit opened or committed, a binding's action — before
        the app reads the next: the keys after an enter reach the edit line it opened, the
        keys after the enter that commits reach the menu, and no key edits a row the user did
        not choose."""
        await self.validated()              # an edit's answer first: it decides where this goes
        try:
            return await self.take_key(event)
        finally:
            await self.validated()          # this key's own edit answered before the next

    async def take_key(self, event: events.Key | events.Paste) -> bool:
        if self.app.screen is not self or not self.is_mounted:
            return False
        if self.panel.editing:
            edit = self.panel.edit_line
            if isinstance(event, events.Paste):
                edit.input.apply_paste(event.text)
                return True
            outcome = await edit.take_key(event)
            if outcome == "submit" and edit.row is not None:
                self.accept(edit.row, edit.text)
            elif outcome == "cancel":
                self.end_edit()
            return outcome is not None
        if isinstance(event, events.Paste):
            return False
        self.key_time = event.time          # when it was typed: "1" then "3" is 13 by it
        if event.key == "enter" and isinstance(self.focused, InterMenu):
            self.action_edit()
            return True
        active = self.active_bindings.get(event.key)
        if active is None or active.binding.priority or not active.enabled:
            return False
        return await self.app.run_action(active.binding.action, active.node)

    # -- actions ---------------------------------------------------------------------------

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        """While a value is being edited, the keys are the edit line's (and the app's)."""
        if self.is_mounted and self.panel.editing and action not in ("help",):
            return False
        return True

    def action_step(self, delta: int) -> None:
        names = self.names
        self.stage = names[(self.stage_index + delta) % len(names)]

    def goto_stage(self, stage: str | int) -> None:
        """Show ``stage`` (a name, or an index into the model's stages)."""
        names = self.names
        if isinstance(stage, int):
            stage = names[stage % len(names)]
        if stage in names:
            self.stage = stage

    @on(StageSelected)
    def _stage_clicked(self, message: StageSelected) -> None:
        self.goto_stage(message.stage)

    def action_run(self) -> None:
        self.compute()

    def action_toggle_focus(self) -> None:
        menu, view = self.query_one(InterMenu), self.query_one(StageView)
        self.set_focus(menu if self.focused is view else view)

    def action_digit(self, d: int) -> None:
        last, when = self.digits
        # the time the key was typed (not when the app got to it: a loaded machine must not
        # turn "1 3" into 1 then 3)
        now = self.key_time if self.key_time is not None else time.monotonic()
        self.key_time = None
        number = d
        if last == "1" and now - when < DIGIT_WINDOW and d <= 5:
            number = 10 + d
        self.digits = (str(d), now)
        if number == 0:
            return
        menu = self.query_one(InterMenu)
        if not menu.select_number(number):
            self.notice(f"model {self.model.name} has no parameter {number}",
                            severity="warning")
            return
        self.set_focus(menu)

    def action_edit(self) -> None:
        row = self.panel.current_row
        if row is not None:
            self.edit_row(row)

    @on(MenuPanel.EditRequested)
    def _edit_requested(self, message: MenuPanel.EditRequested) -> None:
        if not self.panel.editing:
            self.edit_row(message.row)

    @on(MenuPanel.Highlighted)
    def _highlighted(self, message: MenuPanel.Highlighted) -> None:
        self.session.highlight(message.row)

    def edit_row(self, row: MenuRow) -> None:
        if row.is_toggle:
            self.accept(row, "")
            return
        extra = ""
        if row.kind == RowKind.CHOICE:
            extra = "one of: " + ", ".join(row.choices)
        elif row.is_pole and row.kind != RowKind.POLES:
            extra = "or the whole list, e.g. -2, -2, -2, -2"
        elif row.kind == RowKind.RUN:
            extra = "empty: THESIS1's default" if row.field.split(".")[1] != "reference" \
                else "empty: no reference step"
        self.panel.start_edit(row, extra)
        self.fit_menu_height()

    def edit_field(self, field: str, kind: str | None = None) -> None:
        """Highlight the row of ``field`` (and ``kind``) and edit it (the command palette)."""
        menu = self.query_one(InterMenu)
        for i, row in enumerate(menu.rows):
            if row.field == field and (kind is None or row.kind == kind):
                menu.select_row(i)
                self.set_focus(menu)
                self.edit_row(row)
                return

    def set_value(self, field: str, value: Any) -> None:
        """Set one model key (the method, the desired form) as an edit of its row would."""
        menu = self.query_one(InterMenu)
        if menu.select_field(field):
            self.accept(menu.current_row, str(value))
        else:
            self.notice(f"model {self.model.name} has no {field}", severity="warning")

    @on(EditLine.Submitted)
    def _edit_submitted(self, event: EditLine.Submitted) -> None:
        if self.panel.editing:
            self.accept(event.row, event.text)

    @on(EditLine.Cancelled)
    def _edit_cancelled(self) -> None:
        self.end_edit()

    def end_edit(self) -> None:
        self.panel.end_edit()
        self.fit_menu_height()

    def accept(self, row: MenuRow, text: str) -> None:
        """Apply an edit through the engine's validation (in a worker); refuse it in place
        when bad."""
        model, pole_set = self.model, self.pole_set

        def answered(new: Model | Exception) -> None:
            if self.model is not model:
                return                      # another model is shown now: not this edit's
            if isinstance(new, ModelError):
                self.panel.refuse(str(new))
                return
            if isinstance(new, Exception):  # never end the app (and lose edits) on one
                self.panel.refuse(f"unexpected error, the value is not taken: "
                                  f"{type(new).__name__}: {new}")
                return
            if self.panel.editing:
                self.end_edit()
            if new == model:
                return
            self.session.replace_model(new, typed_values(model, pole_set, row, text, new))
            self.show_model()

        self.validate(lambda: apply_edit(model, pole_set, row, text), answered)

    def action_pole_set(self, delta: int) -> None:
        if len(self.model.pole_sets) == 1:
            self.notice(f"model {self.model.name} has one pole set")
            return
        self.goto_pole_set(self.session.step_pole_set(delta))

    def goto_pole_set(self, k: int) -> None:
        self.session.pole_set = k
        self.show_model()

    def open_model(self, name: str) -> None:
        if name == self.model.name or name not in self.session.models:
            return
        carry = self.panel.current_row
        self.session.select_model(name)
        self.problems = ()
        self.keep_stage()
        self.run_result = None
        self.show_model(carry=row_id(carry) if carry is not None else None)
        self.lay_out()

    def action_pick_model(self) -> None:
        def picked(name: str | None) -> None:
            if name:
                self.open_model(name)

        from .model_picker import ModelPicker

        self.app.push_screen(ModelPicker(self.session.model_list(), self.model.name,
                                         self.session.edited_names()), picked)

    def save_dialog(self) -> SaveDialog:
        """Where to save: the models file itself, or a new copy of the bundled models."""
        from .save_dialog import SaveDialog

        path = self.session.path
        if is_bundled(path):
            return SaveDialog(path, shown_path(copy_name(Path.cwd())),
                              protected=bundled_models_path())
        return SaveDialog(path)

    def action_save(self) -> None:
        def chosen(target: str | None) -> None:
            if target:
                self.save(target)

        self.app.push_screen(self.save_dialog(), chosen)

    def action_write(self) -> None:
        if self.run_result is None:
            self.notice("nothing to write yet: the stages are still being computed",
                            severity="warning")
            return
        self.write_outputs(self.run_result, "write")

    def action_compare(self) -> None:
        if self.compare_worker is not None:
            self.notice("still comparing the methods…")
            return
        self.compare_of = (self.model.name, self.pole_set)
        self.compare_worker = self.compare_run(self.model, self.pole_set)
        self.notice("comparing the methods…")

    def compare_done(self, kind: str, value: Any) -> None:
        if kind == "error":
            self.notice(value, title="comparison", severity="error")
            return
        self.app.clear_notice()             # "comparing the methods…" is answered
        comparison, text = value
        name, pole_set = self.compare_of
        self.show_comparison(comparison, text, name, pole_set)

    def show_comparison(self, c: Any, text: str, name: str, pole_set: int) -> None:
        """The comparison of model ``name``: a dialog from which a method is applied."""
        choices = []
        for r in c.rows:
            values = {"method": r.method}
            form = getattr(r, "desired_form", None)
            if form is not None and hasattr(self.model, "desired_form"):
                values["desired_form"] = form
            choices.append((getattr(r, "label", r.method), values))
        model = self.model
        current = next((label for label, v in choices
                        if all(getattr(model, k, None) == x for k, x in v.items())), None)
        title = (f"Comparison of methods — model {printable(name)}, pole set "
                 f"{pole_set}")

        def chosen(values: dict | None) -> None:
            if not values:
                return
            if self.model.name != name:
                self.notice(f"the comparison was of model {name}: open it to "
                                f"apply {values['method']}", severity="warning")
                return
            self.apply_values(values)

        from .compare_screen import CompareScreen

        self.app.push_screen(CompareScreen(title, text, choices, current), chosen)

    def apply_values(self, values: dict[str, Any]) -> None:
        """Set model keys (a method and its desired form, from the comparison), validated as
        a models file is (in a worker); refused with the reason, in the detail under the
        menu."""
        model = self.model

        def answered(new: Model | Exception) -> None:
            if self.model is not model:
                return
            if isinstance(new, Exception):
                text = str(new) if isinstance(new, ModelError) else \
                    f"unexpected error: {type(new).__name__}: {new}"
                self.panel.refuse(text)
                self.notice(text, title="refused", severity="error")
                return
            if new == model:
                return
            self.session.replace_model(new)
            self.show_model()
            self.query_one(InterMenu).select_field("method")

        self.validate(lambda: model.with_values(**values), answered)

    # -- history -----------------------------------------------------------------------------

    def action_undo(self) -> None:
        self.history_step(self.session.undo, "undone", "nothing to undo")

    def action_redo(self) -> None:
        self.history_step(self.session.redo, "redone", "nothing to redo")

    def history_step(self, step, verb: str, nothing: str) -> None:
        name = self.model.name
        changed = step(name)
        if changed is None:
            self.notice(f"{nothing} on model {name}")
            return
        before, after = changed
        self.model_replaced()
        self.notice(f"{verb}: {change_text(before, after, self.pole_set)}")

    def model_replaced(self) -> None:
        """The current model was swapped whole (undo, redo, revert, a save that took theirs):
        its menu, a new run."""
        if self.panel.editing:
            self.end_edit()
        self.show_model()

    def action_revert(self) -> None:
        """The current model as the file has it (an edit like any other: `u` undoes it)."""
        name = Path(self.session.path).name
        changed = self.session.revert()
        if changed is None:
            self.notice(f"model {self.model.name} is as {name} has it")
            return
        before, saved = changed
        self.model_replaced()
        self.notice(f"reverted to {name}: {change_text(before, saved, self.pole_set)} "
                        f"(u undoes it)")

    # -- copying K -----------------------------------------------------------------------------

    def action_copy_gain(self, style: str = "numpy") -> None:
        """GAIN's K to the clipboard as source text that reads back exactly; in the lecture's
        sign (u = −K x) for a model that states it."""
        from ..present.findings import stopped_text
        from ..present.format import matrix_literal

        r = self.run_result
        gain = r["GAIN"] if r is not None and "GAIN" in r else None
        if gain is None:
            why = "the stages are still being computed" if r is None else \
                (stopped_text(r.error) if r.error is not None else
                 "the run stopped before GAIN")
            self.notice(f"no gain to copy: {why}", severity="warning")
            return
        lecture = self.model.convention == "lecture"
        K = gain.K_lecture if lecture else gain.K
        text = matrix_literal(K, style, "K")
        self.app.copy_to_clipboard(text)
        sign = "u = −K x" if lecture else "u = K x + v"
        lang = {"numpy": "NumPy", "matlab": "MATLAB"}[style]
        self.notice(f"copied K ({K.shape[0]}×{K.shape[1]}, {sign}) as {lang}: {text}",
                        timeout=8)

    def action_export_design(self, to: str = "python") -> None:
        """The current design into the output folder (thesis1.app.sweep_screen, a worker)."""
        from .sweep_screen import export_design

        export_design(self, to)

    def help_rows(self) -> list[tuple[str, str]]:
        """thesis1's keys: the main screen's, the edit line's and the app's own bindings."""
        from .help_screen import binding_rows

        return binding_rows(self.app, [self, self.query_one(EditLine), self.app])

    def action_help(self) -> None:
        from .help_screen import HelpScreen

        self.app.push_screen(HelpScreen(self.help_rows(), INTRO))

    def quit(self) -> None:
        """Quit: a computation still going is ended first (its process too)."""
        self.stop_engine()
        self.app.exit()

    def on_unmount(self) -> None:
        self.stop_engine()              # the app ends (a signal, ctrl+q over a dialog)

    # -- saving, writing ---------------------------------------------------------------------

    def save(self, target: str, then=None) -> None:
        """Save the edits to ``target`` (the App's save, in a worker); the models it changed
        shown again when it ends."""
        self.app.save(target, then, shown=self.saved_models_shown)

    def saved_models_shown(self, came: Sequence[str]) -> None:
        """A save ended (``came``: the models whose values came from the file): the menu shows
        them — but an edit the user is typing meanwhile stays open unless its model came in."""
        if self.session.model_name in came or not self.panel.editing:
            self.model_replaced()

    def write_outputs(self, run: Run, why: str) -> None:
        """Write the report, JSON, CSV traces and plots of ``run`` (in a worker)."""
        self.write_worker(run, why)

    @work(thread=True, exclusive=False, group="outputs")
    def write_worker(self, run: Run, why: str) -> None:
        from ..present.files import write_outputs

        session = self.session
        with self.write_lock:          # one set at a time into the folder
            try:
                written = write_outputs([run], session.outdir, source=session.path,
                                        plots=True)
            except OSError as e:
                self.post_message(WriteFailed(f"{session.outdir_label}: cannot write: "
                                              f"{e.strerror or e}", why))
                return
        self.post_message(Written(list(written), session.outdir, why))

    @on(Written)
    def _on_written(self, message: Written) -> None:
        kinds = sorted({p.suffix.lstrip(".") for p in message.paths})
        head = "plotter output: wrote" if message.why == "plotter output" else "wrote"
        self.notice(f"{head} {len(message.paths)} files ({', '.join(kinds)}) to "
                    f"{self.session.outdir_label}")

    @on(WriteFailed)
    def _on_write_failed(self, message: WriteFailed) -> None:
        self.notice(message.error, title=message.why, severity="error")

    def notice(self, text: str, **how: Any) -> None:
        """Say ``text`` in a notice: the App's one service to its screens (a toast over the
        menu; routine notices replace each other), the only call the screen makes up."""
        self.app.notice(text, **how)

    # -- quitting ----------------------------------------------------------------------------

    def action_request_quit(self) -> None:
        edited = self.session.edited_names()
        if not edited:
            self.quit()
            return

        def answered(choice: str | None) -> None:
            if choice == "quit":
                self.quit()
            elif choice == "save":
                self.action_save_then_quit()

        from .confirm_quit import ConfirmQuit

        self.app.push_screen(ConfirmQuit(sorted(edited)), answered)

    def action_save_then_quit(self) -> None:
        def then_quit(ok: bool) -> None:
            if ok:
                self.quit()

        if is_bundled(self.session.path):
            def chosen(target: str | None) -> None:
                if target:
                    self.save(target, then_quit)

            self.app.push_screen(self.save_dialog(), chosen)
        else:
            self.save(self.session.path, then_quit)
