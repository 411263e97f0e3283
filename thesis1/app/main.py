"""The thesis1 app: THESIS1's INTER menu on the left, its stages on the right.

THESIS1 (Appendix III) asked for the fifteen INTER parameters, listed them, let the user change
any by its number, and then went through ABMAT, EIGEN, RUN1, COM, TMAT, ATRA, SEIG, DEIG, GAIN,
COE and RUN2, printing each stage's matrices.  The app keeps that shape: the menu is always on
screen, a number picks a parameter, enter edits it, and every accepted edit runs all the stages
again — in a worker thread, through :func:`thesis1.stages.run` — while the user stays on the
stage they were reading.  The app itself computes nothing.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Sequence

from rich.text import Text
from textual import on, work
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import Screen
from textual.widgets import Footer, OptionList, Static
from textual.worker import get_current_worker

from ..models import Model, ModelError
from ..stages import STAGE_NAMES, Run, run as run_stages
from .confirm_quit import ConfirmQuit
from .compare_screen import CompareScreen
from .edit_line import EditLine
from .help_screen import HelpScreen
from .inter import apply_edit, menu_rows
from .inter_menu import InterMenu
from .model_picker import ModelPicker
from .save_dialog import SaveDialog
from .stage_bar import StageBar
from .stage_view import StageView

__all__ = ["Thesis1App", "InterScreen", "KEYS"]

#: The keys, for the help screen (the footer shows the bindings themselves).
KEYS = (
    ("n  →", "next stage"),
    ("p  ←", "previous stage"),
    ("r", "run all stages again"),
    ("↑ ↓  or  1–15", "select a parameter (type 1 then 3 for 13)"),
    ("enter  e", "edit the parameter (13–15: switch it)"),
    ("escape", "give up an edit"),
    ("[  ]", "previous / next pole set of the model"),
    ("m", "pick another model of the file"),
    ("s", "save the parameters to the TOML file (or a new one)"),
    ("w", "write the report, traces and plots to the output folder"),
    ("c", "compare the pole-placement methods on this model"),
    ("?", "this help"),
    ("q", "quit (asks first when there are unsaved edits)"),
)

INTRO = ("INTER 1–8 are the bearing (a general system lists A, B instead), 9–12 the desired "
         "poles a ± bj, c, d (or the whole list), 13 numerical output (the matrices), "
         "14 graphical output (the plots), 15 plotter output (writes plots, traces and the "
         "report to the output folder).")

DIGIT_WINDOW = 1.0   # seconds in which "1" then "3" means 13


class InterScreen(Screen):
    """The main screen.  Holds which model, pole set and stage are shown, and the last run."""

    HORIZONTAL_BREAKPOINTS = [(0, "-narrow"), (110, "-wide")]
    VERTICAL_BREAKPOINTS = [(0, "-short"), (36, "-tall")]

    BINDINGS = [
        Binding("n,right", "step(1)", "next", key_display="n"),
        Binding("p,left", "step(-1)", "prev", key_display="p"),
        Binding("r", "run", "run"),
        Binding("e", "edit", "edit"),
        Binding("m", "pick_model", "model"),
        Binding("left_square_bracket", "pole_set(-1)", "pole set", show=False),
        Binding("right_square_bracket", "pole_set(1)", "pole set", show=False),
        Binding("s", "save", "save"),
        Binding("w", "write", "write"),
        Binding("c", "compare", "compare"),
        Binding("question_mark", "help", "help", key_display="?"),
        Binding("q", "request_quit", "quit"),
    ] + [Binding(str(d), f"digit({d})", show=False) for d in range(10)]

    def __init__(self) -> None:
        super().__init__()
        self.stage_index = 0
        self.run_result: Run | None = None
        self.busy = False
        self._generation = 0
        self._digits = ("", 0.0)
        self._comparing = False
        self.runs_shown = 0           # how many runs have been drawn (tests, benchmark)

    # -- layout ----------------------------------------------------------------------------

    def compose(self) -> ComposeResult:
        yield StageBar(id="stage-bar")
        with Horizontal(id="body"):
            with Vertical(id="left"):
                yield Static(id="menu-title", markup=False)
                yield InterMenu(id="menu")
                yield Static(id="detail", markup=False)
                yield EditLine(id="edit")
            with Vertical(id="right"):
                yield Static(id="stage-title", markup=False)
                yield StageView(id="stage")
        yield Footer(compact=True)

    def on_mount(self) -> None:
        self.refresh_menu()
        self.query_one(InterMenu).focus()
        self.compute()

    # -- state -----------------------------------------------------------------------------

    @property
    def model(self) -> Model:
        return self.app.current_model

    @property
    def pole_set(self) -> int:
        return self.app.pole_set

    @property
    def stage(self) -> str:
        return STAGE_NAMES[self.stage_index]

    def refresh_menu(self, keep: int | None = None) -> None:
        menu = self.query_one(InterMenu)
        menu.show_rows(menu_rows(self.model, self.pole_set), keep)
        self._title_menu()
        self._show_detail()

    def _title_menu(self) -> None:
        m = self.model
        t = Text(no_wrap=True, overflow="ellipsis")
        t.append(" INTER ", style="bold reverse")
        t.append(f" {m.name}", style="bold")
        if self.app.is_edited(m.name):
            t.append(" ● edited", style="bold yellow")
        if len(m.pole_sets) > 1:
            t.append(f" · set {self.pole_set}/{len(m.pole_sets)}")
        self.query_one("#menu-title", Static).update(t)

    def _show_detail(self) -> None:
        row = self.query_one(InterMenu).current_row
        detail = self.query_one("#detail", Static)
        if row is None:
            detail.update("")
            return
        unit = f" {row.unit}" if row.unit and row.unit != "-" else ""
        t = Text()
        t.append(f"{row.key}-{row.label}", style="bold")
        t.append(f" = {row.value}{unit}")
        if row.kind == "plotter":
            t.append(f"\nwrites to {self.app.outdir_label}", style="italic")
        hint = "enter: switch" if row.is_toggle else "enter: edit"
        t.append(f"  ({hint})", style="dim")
        detail.update(t)

    def redraw(self) -> None:
        """The stage bar, title and panel for the current stage of the current run."""
        r = self.run_result
        failed = None
        if r is not None and r.error:
            failed = r.error.split(":", 1)[0]
        reached = frozenset(r.stages) if r is not None else frozenset()
        self.query_one(StageBar).show(self.stage_index, reached, failed, self.busy)
        title = Text(no_wrap=True, overflow="ellipsis")
        title.append(f" {self.stage} ", style="bold reverse")
        if r is not None and self.stage in r:
            title.append(f" {r[self.stage].title}")
        if r is not None and len(self.model.pole_sets) > 1:
            title.append(f"  · {r.label}", style="dim")
        self.query_one("#stage-title", Static).update(title)
        self.query_one(StageView).show(r, self.stage, self.model.numerical_output,
                                       self.model.graphical_output)

    # -- the engine, in a worker -----------------------------------------------------------

    def compute(self) -> None:
        """Run all stages on the current model and pole set (never blocks the screen)."""
        self._generation += 1
        self.busy = True
        self.query_one(StageBar).show(self.stage_index,
                                      frozenset(self.run_result.stages)
                                      if self.run_result else frozenset(), None, True)
        self._run_worker(self.model, self.pole_set, self._generation)

    @work(thread=True, exclusive=True, group="engine")
    def _run_worker(self, model: Model, pole_set: int, generation: int) -> None:
        try:
            result: Run | Exception = run_stages(model, pole_set)
        except Exception as e:  # the engine promises not to raise; never crash if it does
            result = e
        if get_current_worker().is_cancelled:
            return
        self.app.call_from_thread(self._computed, result, generation)

    def _computed(self, result: Run | Exception, generation: int) -> None:
        if generation != self._generation:
            return                  # a newer edit is being computed
        self.busy = False
        if isinstance(result, Exception):
            self.run_result = None
            self.notify(f"{type(result).__name__}: {result}", title="engine error",
                        severity="error", timeout=8)
            self.redraw()
            return
        self.run_result = result
        self.runs_shown += 1
        self.redraw()
        if result.error:
            self.notify(result.error, title=f"model {result.label}: stopped",
                        severity="error", timeout=8)
        for w in result.warnings:
            self.notify(w, title=f"model {result.label}", severity="warning", timeout=8)
        if self.model.plotter_output:
            self.app.write_outputs(result, "plotter output")

    # -- actions ---------------------------------------------------------------------------

    def action_step(self, delta: int) -> None:
        self.stage_index = (self.stage_index + delta) % len(STAGE_NAMES)
        self.redraw()

    def action_run(self) -> None:
        self.compute()

    def action_digit(self, d: int) -> None:
        last, when = self._digits
        now = time.monotonic()
        number = d
        if last == "1" and now - when < DIGIT_WINDOW and d <= 5:
            number = 10 + d
        self._digits = (str(d), now)
        if number == 0:
            return
        menu = self.query_one(InterMenu)
        if not menu.select_number(number):
            self.notify(f"model {self.model.name} has no parameter {number}",
                        severity="warning", timeout=3)
            return
        menu.focus()

    def action_edit(self) -> None:
        row = self.query_one(InterMenu).current_row
        if row is None:
            return
        if row.is_toggle:
            self._accept(row, "")
            return
        self.query_one("#detail", Static).display = False
        self.query_one(EditLine).start(row, row.unit if row.unit != "-" else "")

    @on(OptionList.OptionSelected, "#menu")
    def _menu_selected(self, event: OptionList.OptionSelected) -> None:
        event.stop()
        self.action_edit()

    @on(OptionList.OptionHighlighted, "#menu")
    def _menu_highlighted(self, event: OptionList.OptionHighlighted) -> None:
        self._show_detail()

    @on(EditLine.Submitted)
    def _edit_submitted(self, event: EditLine.Submitted) -> None:
        self._accept(event.row, event.text)

    @on(EditLine.Cancelled)
    def _edit_cancelled(self) -> None:
        self._end_edit()

    def _end_edit(self) -> None:
        self.query_one(EditLine).stop()
        self.query_one("#detail", Static).display = True
        self.query_one(InterMenu).focus()

    def _accept(self, row, text: str) -> None:
        """Apply an edit through the engine's validation; refuse it in place when bad."""
        model = self.model
        try:
            new = apply_edit(model, self.pole_set, row, text)
        except ModelError as e:
            edit = self.query_one(EditLine)
            if edit.active:
                edit.refuse(str(e))
            else:
                self.notify(str(e), title="refused", severity="error")
            return
        self._end_edit()
        if new == model:
            return
        self.app.replace_model(new)
        keep = self.query_one(InterMenu).highlighted
        self.refresh_menu(keep)
        if row.kind in ("switch",):
            self.redraw()           # 13/14 only change what is shown
        elif row.kind == "plotter":
            self.redraw()
            if new.plotter_output and self.run_result is not None:
                self.app.write_outputs(self.run_result, "plotter output")
        else:
            self.compute()

    def action_pole_set(self, delta: int) -> None:
        count = len(self.model.pole_sets)
        if count == 1:
            self.notify(f"model {self.model.name} has one pole set", timeout=3)
            return
        self.app.pole_set = (self.pole_set - 1 + delta) % count + 1
        self.refresh_menu()
        self.compute()

    def action_pick_model(self) -> None:
        def picked(name: str | None) -> None:
            if name and name != self.model.name:
                self.app.select_model(name)
                self.refresh_menu(0)
                self.run_result = None
                self.compute()
                self.redraw()

        self.app.push_screen(ModelPicker(self.app.model_list(), self.model.name,
                                         self.app.edited_names()), picked)

    def action_save(self) -> None:
        def chosen(target: str | None) -> None:
            if target:
                self.app.save(target)
                self._title_menu()

        self.app.push_screen(SaveDialog(self.app.path), chosen)

    def action_write(self) -> None:
        if self.run_result is None:
            self.notify("nothing to write yet: the stages are still being computed",
                        severity="warning")
            return
        self.app.write_outputs(self.run_result, "report")

    def action_compare(self) -> None:
        # A thread worker cannot be cancelled: while one comparison runs, another `c` waits.
        if self._comparing:
            self.notify("still comparing the methods…", timeout=2)
            return
        self._comparing = True
        self.notify("comparing the methods…", timeout=2)
        self._compare_worker(self.model, self.pole_set)

    @work(thread=True, exclusive=True, group="compare")
    def _compare_worker(self, model: Model, pole_set: int) -> None:
        try:
            self._compare(model, pole_set)
        finally:
            self._comparing = False

    def _compare(self, model: Model, pole_set: int) -> None:
        try:
            from ..analysis.compare import compare
            from ..present.compare import comparison_text
        except ImportError:
            compare = None
        if compare is None or not callable(compare):
            self.app.call_from_thread(self.notify, "method comparison is not available",
                                      severity="warning")
            return
        try:
            text = comparison_text(compare(model, pole_set))
        except Exception as e:
            self.app.call_from_thread(self.notify, f"{type(e).__name__}: {e}",
                                      title="comparison failed", severity="error")
            return
        title = f"Comparison of methods — model {model.name}, pole set {pole_set}"
        self.app.call_from_thread(self.app.push_screen, CompareScreen(title, text))

    def action_help(self) -> None:
        self.app.push_screen(HelpScreen(KEYS, INTRO))

    def action_request_quit(self) -> None:
        edited = self.app.edited_names()
        if not edited:
            self.app.exit()
            return

        def answered(choice: str | None) -> None:
            if choice == "quit":
                self.app.exit()
            elif choice == "save":
                if self.app.save(self.app.path):
                    self.app.exit()

        self.app.push_screen(ConfirmQuit(sorted(edited)), answered)


class Thesis1App(App):
    """``Thesis1App(path, models, model_name=None)``: the app on the models of ``path``."""

    CSS_PATH = "thesis1.tcss"
    TITLE = "thesis1"
    ENABLE_COMMAND_PALETTE = False

    def __init__(self, path: str, models: Sequence[Model], model_name: str | None = None,
                 outdir: str | Path = "thesis1-out") -> None:
        super().__init__()
        if not models:
            raise ValueError("no models to show")
        self.path = str(path)
        self.models: dict[str, Model] = {m.name: m for m in models}
        self.saved: dict[str, Model] = dict(self.models)
        self.model_name = model_name if model_name in self.models else models[0].name
        self.pole_sets: dict[str, int] = {}
        self.outdir = Path(outdir)

    def get_default_screen(self) -> Screen:
        return InterScreen()

    # -- the models ------------------------------------------------------------------------

    @property
    def current_model(self) -> Model:
        return self.models[self.model_name]

    @property
    def pole_set(self) -> int:
        return self.pole_sets.get(self.model_name, 1)

    @pole_set.setter
    def pole_set(self, value: int) -> None:
        self.pole_sets[self.model_name] = value

    def model_list(self) -> list[Model]:
        return list(self.models.values())

    def select_model(self, name: str) -> None:
        self.model_name = name

    def replace_model(self, model: Model) -> None:
        self.models[model.name] = model

    def is_edited(self, name: str) -> bool:
        return self.models[name] != self.saved[name]

    def edited_names(self) -> set[str]:
        return {n for n in self.models if self.is_edited(n)}

    # -- files -----------------------------------------------------------------------------

    @property
    def outdir_label(self) -> str:
        p = self.outdir
        try:
            p = p.resolve().relative_to(Path.cwd().resolve())
            return f"./{p}/"
        except ValueError:
            return f"{p}/"

    def save(self, target: str) -> bool:
        """Save every model (only edited tables change) to ``target``; notify the outcome."""
        from ..store import save_models

        edited = sorted(self.edited_names())
        try:
            written = save_models(self.path, self.model_list(), target)
        except ModelError as e:
            self.notify(str(e), title="not saved", severity="error", timeout=10)
            return False
        self.path = str(written)
        self.saved = dict(self.models)
        what = f"model(s) {', '.join(edited)}" if edited else "no edits"
        self.notify(f"saved {what} to {written}", title="saved", timeout=5)
        return True

    def write_outputs(self, run: Run, why: str) -> None:
        self._write_worker(run, why)

    @work(thread=True, exclusive=False, group="outputs")
    def _write_worker(self, run: Run, why: str) -> None:
        from ..present.files import write_outputs

        try:
            written = write_outputs([run], self.outdir, source=self.path,
                                    plots=True if why == "plotter output" else None)
        except OSError as e:
            self.call_from_thread(self.notify, f"{self.outdir_label}: cannot write: "
                                  f"{e.strerror or e}", title=why, severity="error")
            return
        self.call_from_thread(self.notify, f"wrote {len(written)} files to "
                              f"{self.outdir_label}", title=why, timeout=6)

    # -- quitting --------------------------------------------------------------------------

    async def action_quit(self) -> None:
        """ctrl+q asks first too, when there are unsaved edits."""
        screen = self.screen_stack[0] if self.screen_stack else None
        if isinstance(screen, InterScreen) and self.screen is screen:
            screen.action_request_quit()
        else:
            self.exit()
