"""The thesis1 app: THESIS1's INTER menu on the left, its stages on the right.

THESIS1 (Appendix III) asked for the fifteen INTER parameters, listed them, let the user change
any by its number, and then went through ABMAT, EIGEN, RUN1, COM, TMAT, ATRA, SEIG, DEIG, GAIN,
COE and RUN2, printing each stage's matrices.  The app keeps that shape: the menu is always on
screen, a number picks a parameter, enter edits it, and every accepted edit runs all the stages
again — in a worker thread, through :func:`thesis1.stages.run` — while the user stays on the
stage they were reading.  Below INTER's fifteen, the menu lists what THESIS1 fixed in its code
and a models file may set: the placement method, DEIG's desired form, the RUN1/RUN2 settings.

The app itself computes nothing: the engine's results come back from the worker as messages
(:mod:`thesis1.app.messages`) and are shown as they are; what failed or warned marks its stage
in the stage bar and stays in a banner until the next run.

Keys are handled in the order they arrive, even faster than the screen redraws (a paste, a
burst from tmux): :meth:`Thesis1App.on_event` hands each key of the main screen to
:meth:`InterScreen.key_now`, which applies it at once — a character to the edit line, enter to
the edit, a digit to the menu — instead of routing it to whichever widget has the focus by the
time the key's message is read.
"""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any, Sequence

from rich.text import Text
from textual import events, on, work
from textual.app import App, ComposeResult, SystemCommand
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.keys import _character_to_key
from textual.reactive import var
from textual.screen import Screen
from textual.widgets import Footer, OptionList, Static
from textual.widgets._toast import ToastRack

from ..model import Model, ModelError, bundled_models_path
from ..stages import STAGE_NAMES, Run, run as run_stages, stage_names
from .banner import Banner, Problem, run_problems, stage_marks
from .commands import InterCommands
from .compare_screen import CompareScreen
from .confirm_quit import ConfirmQuit
from .edit_line import EditLine
from .help_screen import HelpScreen, binding_rows
from .inter import MenuRow, apply_edit, change_text, menu_rows
from .inter_menu import InterMenu, minimal_width, natural_width
from .messages import (CompareFailed, Compared, Computed, EngineFailed, StageSelected,
                       WriteFailed, Written)
from .model_picker import ModelPicker
from .palette import Palette
from .save_dialog import SaveDialog
from .stage_bar import StageBar
from .stage_view import StageView
from .trace_plot import TIME_BINDINGS, TimeAxisKeys

__all__ = ["Thesis1App", "InterScreen", "menu_width"]

INTRO = ("INTER 1–8 are the bearing (a general system lists A, B instead), 9–12 the desired "
         "poles a ± bj, c, d (any of them also takes the whole list), 13 numerical output (the "
         "matrices), 14 graphical output (the plots), 15 plotter output (writes the report, "
         "traces and plots to the output folder after every run).  Below them: the placement "
         "method, DEIG's desired form and the RUN1/RUN2 settings (an empty value restores "
         "THESIS1's default).  ✗ in the stage bar: a check failed; !: a warning.")

DIGIT_WINDOW = 1.0      # seconds in which "1" then "3" means 13
#: An edit and the results it leads to are drawn as one frame when the engine answers within
#: this many seconds (the screen is not redrawn while the worker computes, so the two do not
#: compete for the interpreter); a slower run shows the edit and "computing…" after it.
HOLD = 0.2
#: How many earlier versions of each model `u` can go back to.
HISTORY = 200
MIN_MENU = 31           # the menu's width in 80 columns: 49 left for a 4×4 matrix
#: Keys the app itself handles first (quit, the command palette): never taken by the screen.
APP_KEYS = frozenset({"ctrl+q", "ctrl+c", "ctrl+p"})
#: Keys the menu takes when it has the focus (← → change the stage, not scroll the menu).
MENU_KEYS = frozenset({"up", "down", "home", "end", "pageup", "pagedown", "enter"})


def menu_width(total: int, natural: int, minimal: int = MIN_MENU) -> int:
    """The INTER menu's width in a ``total``-column terminal: what its labels need in full
    (``natural``), but never more than leaves the stage panel 60 % of the width (49 columns at
    least); never less than :data:`MIN_MENU` nor than ``minimal`` (every number whole, every
    label at least its shortest whole words)."""
    panel = max(49, -(-total * 3 // 5))
    return max(MIN_MENU, minimal, min(natural, total - panel))


def is_bundled(path: str | Path) -> bool:
    """Whether ``path`` is thesis1's own models file (the package's data/models.toml)."""
    try:
        return Path(path).resolve() == bundled_models_path().resolve()
    except OSError:
        return False


def copy_name(folder: Path, name: str = "models.toml") -> Path:
    """``folder/name``, or ``models-2.toml`` … when that exists: where a copy of the bundled
    models goes."""
    stem, suffix = Path(name).stem, Path(name).suffix
    candidate = folder / name
    k = 2
    while candidate.exists():
        candidate = folder / f"{stem}-{k}{suffix}"
        k += 1
    return candidate


def shown_path(path: str | Path) -> str:
    """A path as the app names it: relative to the current folder when inside it."""
    p = Path(path)
    try:
        rel = p.resolve().relative_to(Path.cwd().resolve())
        return f"./{rel}" if str(rel) != "." else "."
    except (ValueError, OSError):
        return str(p)


class InterScreen(TimeAxisKeys, Screen):
    """The main screen.  Holds which stage is shown and the last run; the model and its pole
    set are the app's."""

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
        Binding("y", "copy_gain('numpy')", "copy K", show=False,
                tooltip="copy GAIN's K as a NumPy literal (every digit; MATLAB: the palette)"),
        Binding("tab", "toggle_focus", "panel", show=False,
                tooltip="the keys to the stage panel (↑ ↓ PgUp PgDn scroll it) and back to "
                        "the menu"),
    ] + [Binding(str(d), f"digit({d})", "parameter", show=False, key_display="1–15",
                 tooltip="select parameter 1–15 by its INTER number (1 then 3: 13)")
         for d in range(10)] + TIME_BINDINGS        # RUN1/RUN2: zoom and pan the time axis

    #: The stage shown (its name).  A ``var``, not a ``reactive``: its watcher redraws what
    #: shows it; a reactive would also repaint the whole screen on every change.
    stage: var[str] = var("ABMAT", init=False)
    #: The engine is computing a run for the latest edit (the stage bar shows it).
    busy: var[bool] = var(False, init=False)

    def __init__(self) -> None:
        super().__init__()
        self.run_result: Run | None = None
        self.problems: list[Problem] = []
        self._generation = 0
        self._digits = ("", 0.0)
        self._comparing = False
        self._hold: Any = None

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
                yield Banner(id="banner")
                yield StageView(id="stage")
        yield Footer(compact=True, show_command_palette=False)

    def on_mount(self) -> None:
        self.refresh_menu()
        self.query_one(InterMenu).focus()
        self._lay_out()
        self.compute()

    def on_resize(self, event: events.Resize) -> None:
        self._lay_out()

    def _lay_out(self) -> None:
        """Share the width: the menu what its labels need, the stage panel the rest."""
        width = self.size.width or 80
        menu = self.query_one(InterMenu)
        left = menu_width(width, natural_width(menu.rows) + 2, minimal_width(menu.rows) + 2)
        self.query_one("#left").styles.width = left
        try:
            self.query_one(ToastRack).styles.width = left
        except Exception:       # the rack is Textual's; without it, toasts go where they go
            pass
        self._fit_menu_height()

    def _fit_menu_height(self) -> None:
        """The menu as tall as its rows, leaving room under it for the detail or the edit."""
        height = (self.size.height or 24) - 2          # stage bar, footer
        edit = self.query_one(EditLine)
        reserve = 7 if edit.active else 4
        self.query_one(InterMenu).styles.max_height = max(4, height - 1 - reserve)

    # -- state -----------------------------------------------------------------------------

    @property
    def model(self) -> Model:
        return self.app.current_model

    @property
    def pole_set(self) -> int:
        return self.app.pole_set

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

    def refresh_menu(self) -> None:
        menu = self.query_one(InterMenu)
        menu.show_rows(self.menu_rows())
        menu.scroll_to_highlight()
        self._title_menu()
        self._show_detail()

    def _title_menu(self) -> None:
        m = self.model
        t = Text(no_wrap=True, overflow="ellipsis")
        if self.size.width >= 100:
            t.append(" INTER ", style="bold reverse")
        t.append(f" {m.name}", style="bold")
        t.append(f" · {self.app.file_label}", style="italic")
        if self.app.is_edited(m.name):
            t.append(" ● edited", style="bold yellow")
        if len(m.pole_sets) > 1:
            t.append(f" · set {self.pole_set}/{len(m.pole_sets)}")
        self.query_one("#menu-title", Static).update(t)

    def _show_detail(self, refusal: str | None = None) -> None:
        row = self.query_one(InterMenu).current_row
        detail = self.query_one("#detail", Static)
        if row is None:
            detail.update("")
            return
        t = Text()
        t.append(f"{row.key}-" if row.key else "", style="bold")
        t.append(row.label, style="bold")
        t.append(f" = {row.value}")
        if row.shown_unit:
            t.append(f" {row.shown_unit}")
        if row.kind == "plotter":
            t.append(f"\nwrites to {self.app.outdir_label}", style="italic")
        if row.hint:
            t.append(f"\n{row.hint}", style="dim")
        hint = "enter: switch" if row.is_toggle else "enter: edit"
        t.append(f"  ({hint})", style="dim")
        if refusal:
            t.append(f"\nrefused: {refusal}", style="bold red")
        detail.update(t)

    def redraw(self) -> None:
        """The stage bar, title and panel for the current stage of the current run."""
        r = self.run_result
        reached = frozenset(r.stages) if r is not None else frozenset()
        self.query_one(StageBar).show(self.names, self.stage_index, reached,
                                      stage_marks(self.problems), self.busy,
                                      stopped=bool(r is not None and r.error))
        title = Text(no_wrap=True, overflow="ellipsis")
        title.append(f" {self.stage} ", style="bold reverse")
        if r is not None and self.stage in r:
            title.append(f" {r[self.stage].title}")
        if r is not None and len(self.model.pole_sets) > 1:
            title.append(f"  · {r.label}", style="dim")
        self.query_one("#stage-title", Static).update(title)
        self.query_one(StageView).show(r, self.stage, self.model.numerical_output,
                                       self.model.graphical_output)

    def watch_stage(self) -> None:
        self.redraw()

    def watch_busy(self, busy: bool) -> None:
        bar = self.query_one(StageBar)
        bar.show(bar.names, bar.index, bar.reached, bar.problems, busy, bar.stopped)

    def _keep_stage(self) -> None:
        """After a change of model: the same stage, or the one before it when the new model
        has no such stage (OBS)."""
        names = self.names
        if self.stage not in names:
            order = [s for s in STAGE_NAMES[: STAGE_NAMES.index(self.stage)] if s in names]
            self.stage = order[-1] if order else names[0]

    # -- the engine, in a worker -----------------------------------------------------------

    def _hold_screen(self) -> None:
        """Draw nothing until the results of this edit are in (at most :data:`HOLD` s)."""
        if self._hold is None:
            self.app._begin_batch()
            self._hold = self.set_timer(HOLD, self._release_screen)

    def _release_screen(self) -> None:
        if self._hold is not None:
            self._hold.stop()
            self._hold = None
            self.app._end_batch()

    def compute(self) -> None:
        """Run all stages on the current model and pole set (never blocks the screen)."""
        self._generation += 1
        self.busy = True
        self._run_worker(self.model, self.pole_set, self._generation)

    @work(thread=True, exclusive=True, group="engine")
    def _run_worker(self, model: Model, pole_set: int, generation: int) -> None:
        try:
            result = run_stages(model, pole_set)
        except Exception as e:  # the engine promises not to raise; never crash if it does
            self.post_message(EngineFailed(f"{type(e).__name__}: {e}", generation))
            return
        self.post_message(Computed(result, generation))

    @on(Computed)
    def _on_computed(self, message: Computed) -> None:
        self._computed(message.run, message.generation)

    @on(EngineFailed)
    def _on_engine_failed(self, message: EngineFailed) -> None:
        if message.generation != self._generation:
            return
        self.busy = False
        self.run_result = None
        self.problems = [Problem("", "failed", f"engine error: {message.error}")]
        self.query_one(Banner).show(self.problems)
        self.app.notice(message.error, title="engine error", severity="error", timeout=8)
        self.redraw()
        self._release_screen()

    def _computed(self, result: Run, generation: int) -> None:
        if generation != self._generation:
            return                  # a newer edit is being computed
        self.busy = False
        self.run_result = result
        problems = run_problems(result)
        if problems != self.problems:
            self.problems = problems
            self.query_one(Banner).show(problems)
        self.redraw()
        self._release_screen()
        if self.model.plotter_output:
            self.app.write_outputs(result, "plotter output")

    # -- keys, in the order they came --------------------------------------------------------

    async def key_now(self, event: events.Key) -> bool:
        """Apply one key at once; True when it was this screen's (else Textual routes it)."""
        key = event.key
        if key in APP_KEYS:
            return False
        edit = self.query_one(EditLine)
        if edit.active:
            if key == "enter":
                self._submit()
            elif key == "escape":
                self._cancel_edit()
            else:
                await edit.type_key(event)      # other keys do nothing while editing
            return True
        if not (len(key) == 1 and key.isdigit()):
            self._digits = ("", 0.0)
        menu = self.query_one(InterMenu)
        if (self.focused is menu or self.focused is None) and key in MENU_KEYS:
            if key == "enter":
                self.action_edit()
                return True
            for b in menu._bindings.key_to_bindings.get(key, ()):
                if b.action == "select":
                    self.action_edit()
                else:
                    await menu.run_action(b.action)
                return True
        for b in self._bindings.key_to_bindings.get(key, ()):
            await self.run_action(b.action)
            return True
        return False

    async def paste_now(self, text: str) -> bool:
        """A paste, as if its characters were typed (a newline is enter)."""
        for ch in text:
            if ch in "\r\n":
                event = events.Key("enter", "\r")
            elif ch.isprintable():
                event = events.Key(_character_to_key(ch), ch)
            else:
                continue
            await self.key_now(event)
        return True

    # -- actions ---------------------------------------------------------------------------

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
        (menu if self.focused is view else view).focus()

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
            self.app.notice(f"model {self.model.name} has no parameter {number}",
                            severity="warning")
            return
        menu.focus()

    def action_edit(self) -> None:
        row = self.query_one(InterMenu).current_row
        if row is None:
            return
        if row.is_toggle:
            self._accept(row, "")
            return
        extra = ""
        if row.kind == "choice":
            extra = "one of: " + ", ".join(row.choices)
        elif row.is_pole and row.kind != "poles":
            extra = "or the whole list, e.g. -2, -2, -2, -2"
        elif row.kind == "run":
            extra = "empty: THESIS1's default" if row.field.split(".")[1] != "reference" \
                else "empty: no reference step"
        self.query_one("#detail", Static).display = False
        self.query_one(EditLine).start(row, extra)
        self._fit_menu_height()
        self.query_one(InterMenu).scroll_to_highlight()

    def edit_field(self, field: str, kind: str | None = None) -> None:
        """Highlight the row of ``field`` (and ``kind``) and edit it (the command palette)."""
        menu = self.query_one(InterMenu)
        for i, row in enumerate(menu.rows):
            if row.field == field and (kind is None or row.kind == kind):
                menu.select_row(i)
                menu.focus()
                self.action_edit()
                return

    def set_value(self, field: str, value: Any) -> None:
        """Set one model key (the method, the desired form) as an edit of its row would."""
        menu = self.query_one(InterMenu)
        if menu.select_field(field):
            self._accept(menu.current_row, str(value))
        else:
            self.app.notice(f"model {self.model.name} has no {field}", severity="warning")

    def _submit(self) -> None:
        edit = self.query_one(EditLine)
        if edit.row is not None:
            self._accept(edit.row, edit.text)

    @on(EditLine.Submitted)
    def _edit_submitted(self, event: EditLine.Submitted) -> None:
        if self.query_one(EditLine).active:
            self._accept(event.row, event.text)

    @on(EditLine.Cancelled)
    def _edit_cancelled(self) -> None:
        self._end_edit()

    def _cancel_edit(self) -> None:
        self.query_one(EditLine).stop()
        self._end_edit()

    def _end_edit(self) -> None:
        self.query_one(EditLine).stop()
        self.query_one("#detail", Static).display = True
        self._fit_menu_height()
        self.query_one(InterMenu).focus()

    @on(OptionList.OptionSelected, "#menu")
    def _menu_selected(self, event: OptionList.OptionSelected) -> None:
        event.stop()                       # a click on a row: edit it
        self.action_edit()

    @on(OptionList.OptionHighlighted, "#menu")
    def _menu_highlighted(self, event: OptionList.OptionHighlighted) -> None:
        self._show_detail()

    def _accept(self, row: MenuRow, text: str) -> None:
        """Apply an edit through the engine's validation; refuse it in place when bad."""
        model = self.model
        try:
            new = apply_edit(model, self.pole_set, row, text)
        except ModelError as e:
            edit = self.query_one(EditLine)
            if edit.active:
                edit.refuse(str(e))
            else:
                self._show_detail(refusal=str(e))
            return
        if new != model and row.kind != "switch":
            self._hold_screen()             # the edit and its results in one frame
        if self.query_one(EditLine).active:
            self._end_edit()
        if new == model:
            return
        self.app.replace_model(new)
        self.refresh_menu()
        if row.kind == "switch":
            self.redraw()           # 13/14 only change what is shown
        else:                       # 15 too: the report written says 15 is on
            self.compute()

    def action_pole_set(self, delta: int) -> None:
        count = len(self.model.pole_sets)
        if count == 1:
            self.app.notice(f"model {self.model.name} has one pole set")
            return
        self.goto_pole_set((self.pole_set - 1 + delta) % count + 1)

    def goto_pole_set(self, k: int) -> None:
        self.app.pole_set = k
        self.refresh_menu()
        self.compute()

    def open_model(self, name: str) -> None:
        if name == self.model.name or name not in self.app.models:
            return
        self.app.select_model(name)
        self.run_result = None
        self.problems = []
        self.query_one(Banner).show([])
        self._keep_stage()
        self.refresh_menu()
        self._lay_out()
        self.compute()
        self.redraw()

    def action_pick_model(self) -> None:
        def picked(name: str | None) -> None:
            if name:
                self.open_model(name)

        self.app.push_screen(ModelPicker(self.app.model_list(), self.model.name,
                                         self.app.edited_names()), picked)

    def _save_dialog(self) -> SaveDialog:
        """Where to save: the models file itself, or a new copy of the bundled models."""
        path = self.app.path
        if is_bundled(path):
            return SaveDialog(path, shown_path(copy_name(Path.cwd())),
                              protected=bundled_models_path())
        return SaveDialog(path)

    def action_save(self) -> None:
        def chosen(target: str | None) -> None:
            if target:
                self.app.save(target)
                self._title_menu()

        self.app.push_screen(self._save_dialog(), chosen)

    def action_write(self) -> None:
        if self.run_result is None:
            self.app.notice("nothing to write yet: the stages are still being computed",
                            severity="warning")
            return
        self.app.write_outputs(self.run_result, "write")

    def action_compare(self) -> None:
        # A thread worker cannot be cancelled: while one comparison runs, another `c` waits.
        if self._comparing:
            self.app.notice("still comparing the methods…")
            return
        self._comparing = True
        self.app.notice("comparing the methods…")
        self._compare_worker(self.model, self.pole_set)

    @work(thread=True, exclusive=True, group="compare")
    def _compare_worker(self, model: Model, pole_set: int) -> None:
        try:
            try:
                from ..analysis.compare import compare
                from ..present.compare import comparison_text
            except ImportError:
                self.post_message(CompareFailed("method comparison is not available",
                                                "warning"))
                return
            try:
                comparison = compare(model, pole_set)
                text = comparison_text(comparison)
            except Exception as e:
                self.post_message(CompareFailed(f"{type(e).__name__}: {e}"))
                return
            self.post_message(Compared(comparison, text, model.name, pole_set))
        finally:
            self._comparing = False

    @on(CompareFailed)
    def _on_compare_failed(self, message: CompareFailed) -> None:
        self.app.notice(message.error, title="comparison", severity=message.severity)

    @on(Compared)
    def _on_compared(self, message: Compared) -> None:
        self.app.clear_notice()             # "comparing the methods…" is done
        c = message.comparison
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
        title = f"Comparison of methods — model {message.model}, pole set {message.pole_set}"

        def chosen(values: dict | None) -> None:
            if not values:
                return
            if self.model.name != message.model:
                self.app.notice(f"the comparison was of model {message.model}: open it to "
                                f"apply {values['method']}", severity="warning")
                return
            self.apply_values(values)

        self.app.push_screen(CompareScreen(title, message.text, choices, current), chosen)

    def apply_values(self, values: dict[str, Any]) -> bool:
        """Set model keys (a method and its desired form, from the comparison), validated as
        a models file is; refused with the reason, in the detail under the menu."""
        model = self.model
        try:
            new = model.with_values(**values)
        except ModelError as e:
            self._show_detail(refusal=str(e))
            self.app.notice(str(e), title="refused", severity="error")
            return False
        if new == model:
            return True
        self._hold_screen()
        self.app.replace_model(new)
        self.refresh_menu()
        self.query_one(InterMenu).select_field("method")
        self.compute()
        return True

    # -- history -----------------------------------------------------------------------------

    def action_undo(self) -> None:
        self._history_step(self.app.undo, "undone", "nothing to undo")

    def action_redo(self) -> None:
        self._history_step(self.app.redo, "redone", "nothing to redo")

    def _history_step(self, step, verb: str, nothing: str) -> None:
        name = self.model.name
        changed = step(name)
        if changed is None:
            self.app.notice(f"{nothing} on model {name}")
            return
        before, after = changed
        self._model_replaced()
        self.app.notice(f"{verb}: {change_text(before, after, self.pole_set)}")

    def _model_replaced(self) -> None:
        """The current model was swapped whole (undo, redo, revert): its menu, a new run."""
        count = len(self.model.pole_sets)
        if self.pole_set > count:
            self.app.pole_set = count
        if self.query_one(EditLine).active:
            self._end_edit()
        self._hold_screen()
        self.refresh_menu()
        self.compute()

    def action_revert(self) -> None:
        """The current model as the file has it (an edit like any other: `u` undoes it)."""
        name = self.model.name
        saved = self.app.saved[name]
        if saved == self.model:
            self.app.notice(f"model {name} is as {Path(self.app.path).name} has it")
            return
        before = self.model
        self.app.replace_model(saved)
        self._model_replaced()
        self.app.notice(f"reverted to {Path(self.app.path).name}: "
                        f"{change_text(before, saved, self.pole_set)} (u undoes it)")

    # -- copying K -----------------------------------------------------------------------------

    def action_copy_gain(self, style: str = "numpy") -> None:
        """GAIN's K to the clipboard as source text that reads back exactly; in the lecture's
        sign (u = −K x) for a model that states it."""
        from ..present.format import matrix_literal

        r = self.run_result
        gain = r["GAIN"] if r is not None and "GAIN" in r else None
        if gain is None:
            why = "the stages are still being computed" if r is None else \
                (r.error or "the run stopped before GAIN")
            self.app.notice(f"no gain to copy: {why}", severity="warning")
            return
        lecture = self.model.convention == "lecture"
        K = gain.K_lecture if lecture else gain.K
        text = matrix_literal(K, style, "K")
        self.app.copy_to_clipboard(text)
        sign = "u = −K x" if lecture else "u = K x + v"
        lang = {"numpy": "NumPy", "matlab": "MATLAB"}[style]
        self.app.notice(f"copied K ({K.shape[0]}×{K.shape[1]}, {sign}) as {lang}: {text}",
                        timeout=8)

    def help_rows(self) -> list[tuple[str, str]]:
        """The keys of the main screen, the edit line and the app, from their bindings."""
        return binding_rows(self.app, [self, self.query_one(EditLine), self.app])

    def action_help(self) -> None:
        self.app.push_screen(HelpScreen(self.help_rows(), INTRO))

    def action_request_quit(self) -> None:
        edited = self.app.edited_names()
        if not edited:
            self.app.exit()
            return

        def answered(choice: str | None) -> None:
            if choice == "quit":
                self.app.exit()
            elif choice == "save":
                self.action_save_then_quit()

        self.app.push_screen(ConfirmQuit(sorted(edited)), answered)

    def action_save_then_quit(self) -> None:
        if is_bundled(self.app.path):
            def chosen(target: str | None) -> None:
                if target and self.app.save(target):
                    self.app.exit()

            self.app.push_screen(self._save_dialog(), chosen)
        elif self.app.save(self.app.path):
            self.app.exit()


class Thesis1App(App):
    """``Thesis1App(path, models, model_name=None)``: the app on the models of ``path``."""

    CSS_PATH = "thesis1.tcss"
    TITLE = "thesis1"
    BINDINGS = [
        Binding("ctrl+p", "command_palette", "palette", priority=True,
                tooltip="the command palette: a stage, a model, a method, the desired form, "
                        "a pole set, any parameter, the theme"),
        Binding("ctrl+q", "quit", "quit", show=False, priority=True,
                tooltip="quit (asks first when there are unsaved edits)"),
    ]

    def __init__(self, path: str, models: Sequence[Model], model_name: str | None = None,
                 outdir: str | Path = "thesis1-out") -> None:
        super().__init__()
        if not models:
            raise ValueError("no models to show")
        self.path = str(path)
        self.models: dict[str, Model] = {m.name: m for m in models}
        self.saved: dict[str, Model] = dict(self.models)
        #: Earlier and undone versions of each model, newest last (`u` and `U`).
        self.undo_stack: dict[str, list[Model]] = {}
        self.redo_stack: dict[str, list[Model]] = {}
        self.model_name = model_name if model_name in self.models else models[0].name
        self.pole_sets: dict[str, int] = {}
        self.outdir = Path(outdir)
        self._last_notice: tuple[Any, str, int] | None = None
        self._write_lock = threading.Lock()

    def get_default_screen(self) -> Screen:
        return InterScreen()

    def action_command_palette(self) -> None:
        """The command palette (Textual's, safe for keys at paste speed)."""
        if self.use_command_palette and not Palette.is_open(self):
            self.push_screen(Palette(id="--command-palette"))

    def get_system_commands(self, screen: Screen):
        for command in super().get_system_commands(screen):
            if command.title != "Keys":          # our help lists every key
                yield command
        if isinstance(screen, InterScreen):
            yield SystemCommand("Help", "the keys of thesis1", screen.action_help)

    # -- keys in order ---------------------------------------------------------------------

    async def on_event(self, event: events.Event) -> None:
        """Keys and pastes for the main screen are applied in the order they came (see the
        module's docstring); everything else as Textual does it."""
        if isinstance(event, (events.Key, events.Paste)) and not event.is_forwarded:
            screen = self.screen
            if isinstance(screen, InterScreen) and screen.is_mounted:
                if isinstance(event, events.Key):
                    if await screen.key_now(event):
                        return
                elif await screen.paste_now(event.text):
                    return
        await super().on_event(event)

    # -- notices ---------------------------------------------------------------------------

    def notice(self, message: str, *, title: str = "", severity: str = "information",
               timeout: float | None = None) -> None:
        """A short notice in a toast (over the menu, never over the stage panel).

        Routine notices (severity "information") replace the one before; the same notice
        again counts up ("… ×3") instead of stacking."""
        from textual.notifications import Notification, Notify

        routine = severity == "information"
        count = 1
        if routine and self._last_notice is not None:
            previous, text, n = self._last_notice
            if text == message:
                count = n + 1
            if previous in self._notifications:
                self._unnotify(previous, refresh=False)
        shown = message if count == 1 else f"{message} (×{count})"
        timeout = timeout if timeout is not None else (3 if routine else 8)
        notification = Notification(shown, title, severity, timeout, markup=False)
        if routine:
            self._last_notice = (notification, message, count)
        self.post_message(Notify(notification))

    def clear_notice(self) -> None:
        """Take back the last routine notice (it is answered: the comparison is shown)."""
        if self._last_notice is not None:
            previous = self._last_notice[0]
            if previous in self._notifications:
                self._unnotify(previous)
            self._last_notice = None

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
        """An edit: ``model`` replaces its namesake, which can be had back with :meth:`undo`."""
        old = self.models[model.name]
        if model != old:
            stack = self.undo_stack.setdefault(model.name, [])
            stack.append(old)
            del stack[:-HISTORY]
            self.redo_stack.pop(model.name, None)
        self.models[model.name] = model

    def undo(self, name: str) -> tuple[Model, Model] | None:
        """Model ``name`` as it was before its last edit; (before, after), or None."""
        return self._step(name, self.undo_stack, self.redo_stack)

    def redo(self, name: str) -> tuple[Model, Model] | None:
        """The edit of model ``name`` last undone, again; (before, after), or None."""
        return self._step(name, self.redo_stack, self.undo_stack)

    def _step(self, name: str, source: dict[str, list[Model]],
              target: dict[str, list[Model]]) -> tuple[Model, Model] | None:
        stack = source.get(name)
        if not stack:
            return None
        current = self.models[name]
        target.setdefault(name, []).append(current)
        self.models[name] = stack.pop()
        return current, self.models[name]

    def is_edited(self, name: str) -> bool:
        return self.models[name] != self.saved[name]

    def edited_names(self) -> set[str]:
        return {n for n in self.models if self.is_edited(n)}

    # -- files -----------------------------------------------------------------------------

    @property
    def file_label(self) -> str:
        """The models file as the menu's title names it."""
        name = Path(self.path).name
        return f"{name} (bundled)" if is_bundled(self.path) else name

    @property
    def outdir_label(self) -> str:
        return shown_path(self.outdir).rstrip("/") + "/"

    def save(self, target: str) -> bool:
        """Save every model (only edited tables change) to ``target``; say what was saved and,
        when ``target`` is another file, that the app now edits it."""
        from ..model.store import save_models

        if is_bundled(target):
            self.notice(f"{target} is thesis1's own data file: not written", title="not saved",
                        severity="error")
            return False
        edited = sorted(self.edited_names())
        try:
            written = save_models(self.path, self.model_list(), target)
        except ModelError as e:
            self.notice(str(e), title="not saved", severity="error", timeout=10)
            return False
        before = self.path
        switched = Path(written).resolve() != Path(before).resolve()
        self.path = str(written)
        self.saved = dict(self.models)
        what = ("model " if len(edited) == 1 else "models ") + ", ".join(edited) if edited \
            else "no edits"
        where = shown_path(written)
        if switched:
            kept = "the bundled models" if is_bundled(before) else Path(before).name
            self.notice(f"saved {what} to {where}; now editing {where} ({kept} unchanged)",
                        timeout=6)
        else:
            self.notice(f"saved {what} to {where}")
        try:
            self.screen_stack[0]._title_menu()
        except Exception:
            pass
        return True

    def write_outputs(self, run: Run, why: str) -> None:
        """Write the report, JSON, CSV traces and plots of ``run`` (in a worker)."""
        self._write_worker(run, why)

    @work(thread=True, exclusive=False, group="outputs")
    def _write_worker(self, run: Run, why: str) -> None:
        from ..present.files import write_outputs

        with self._write_lock:         # one set at a time into the folder
            try:
                written = write_outputs([run], self.outdir, source=self.path, plots=True)
            except OSError as e:
                self.post_message(WriteFailed(f"{self.outdir_label}: cannot write: "
                                              f"{e.strerror or e}", why))
                return
        self.post_message(Written(list(written), self.outdir, why))

    @on(Written)
    def _on_written(self, message: Written) -> None:
        kinds = sorted({p.suffix.lstrip(".") for p in message.paths})
        head = "plotter output: wrote" if message.why == "plotter output" else "wrote"
        self.notice(f"{head} {len(message.paths)} files ({', '.join(kinds)}) to "
                    f"{self.outdir_label}")

    @on(WriteFailed)
    def _on_write_failed(self, message: WriteFailed) -> None:
        self.notice(message.error, title=message.why, severity="error")

    # -- quitting --------------------------------------------------------------------------

    async def action_quit(self) -> None:
        """ctrl+q asks first too, when there are unsaved edits."""
        screen = self.screen_stack[0] if self.screen_stack else None
        if isinstance(screen, InterScreen) and self.screen is screen:
            screen.action_request_quit()
        else:
            self.exit()
