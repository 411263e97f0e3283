"""Snapshots (pytest-textual-snapshot) of every screen of the app, at 80×24 and 120×40, on
Model III of the bundled models: the INTER menu next to ABMAT, a matrix stage (GAIN), a plot
stage (RUN1), the s-plane (EIGEN, scrolled to its end), an edit (the prompt with its words and
unit), a refused edit, a failed check (the stage bar's ✗ and the banner: the modal method, whose
poles miss by 674 % on well-conditioned figures), the poles as one list, the rows beyond INTER's
fifteen, the comparison (on the double integrator, where every method is exact), the help, the
save dialog (a copy of the bundled models), the model picker, the quit dialog and the command
palette.

No picture may pin round-off (machines and OpenBLAS kernels differ in the last digits): the
screens show well-conditioned figures, and :func:`_mask_round_off` blanks what is below the
program's stated accuracy — a pole error under COE's 1e-9 tolerance, a condition number past
1/ε — before the picture is taken.

Regenerate with ``pytest tests/app/test_app_snapshots.py --snapshot-update`` after checking the new
pictures by eye (the stage panel is drawn by thesis1.present: a change
there changes these pictures too; the app's plots are plotext figures drawn by
thesis1.present.plots, built in workers — _computed waits for them)."""

from __future__ import annotations

import re

import pytest

from thesis1.model import load_models

from tests.pilot_helpers import workers_done
from tests.thesis_data import MODELS_TOML

pytest.importorskip("pytest_textual_snapshot")

from rich.text import Text  # noqa: E402
from textual.widgets import Input, Static  # noqa: E402

from thesis1.app.main import Thesis1App  # noqa: E402

SIZES = {"80x24": (80, 24), "120x40": (120, 40)}


def _app(model: str = "III") -> Thesis1App:
    return Thesis1App(str(MODELS_TOML), load_models(MODELS_TOML), model_name=model)


#: A number in e-notation (as the comparison and the notes print pole errors and κ), with the
#: comparison's star ("best of the column") if it has one.
_E_NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?e[-+]\d+( \*)?")


def _masked(match: re.Match) -> str:
    """A figure below the stated accuracy as a mask of the same width: relative pole errors
    under 1e-9 (COE's tolerance: "match"; 0 included) are round-off, and so is a star that
    one of them earns; a condition number of 1e16 or more (past 1/ε) has no correct digit."""
    text, star = match.group(0), match.group(1) or ""
    value = abs(float(text[:len(text) - len(star)]))
    if value < 1e-9:
        return "<1e-9".rjust(len(text) - len(star)) + " " * len(star)
    if value >= 1e16:
        return ">1e16".rjust(len(text))
    return text


#: The imaginary part of a real eigenvalue as printed: round-off whose sign and digits are the
#: kernel's ("-1.375-8.56031e-36j" on one processor, "-1.375+1.2e-35j" on another).
_ROUND_OFF_IMAG = re.compile(r"(?<=\d)[-+]\d+(?:\.\d+)?e-\d+j")


def _masked_imag(match: re.Match) -> str:
    """A round-off imaginary part (|b| < 1e-9) as one fixed-width mask, sign included."""
    text = match.group(0)
    return "±<1e-9j".rjust(13) if abs(float(text[:-1])) < 1e-9 else text


def _mask_text(text: str) -> str:
    return _E_NUMBER.sub(_masked, _ROUND_OFF_IMAG.sub(_masked_imag, text))


def _mask_round_off(app) -> None:
    """Every text shown by a Static of the screen, with :func:`_masked` figures (and round-off
    imaginary parts masked whole, :func:`_masked_imag`)."""
    for widget in app.screen.query(Static):
        content = widget.content
        if isinstance(content, Text):
            masked = _mask_text(content.plain)
            if masked != content.plain:
                copy = content.copy()
                copy.plain = masked               # the styles stay (a masked imaginary part
                                                  # may change the length by a character)
                widget.update(copy)
        elif isinstance(content, str):
            masked = _mask_text(content)
            if masked != content:
                widget.update(masked)


def test_a_round_off_imaginary_part_is_masked_whole_whatever_its_sign():
    for raw in ("-1.375-8.56031e-36j (error", "-1.375+1.2e-35j (error"):
        assert _mask_text(raw) == "-1.375      ±<1e-9j (error"
    assert _mask_text("-0.554598-8.39716j") == "-0.554598-8.39716j"     # a real imaginary part


def test_masking_blanks_only_round_off():
    assert _E_NUMBER.sub(_masked, "  robust   3.6 *   4.44e-16   6.16e+00 *  2") == \
        "  robust   3.6 *      <1e-9   6.16e+00 *  2"
    assert _E_NUMBER.sub(_masked, "  direct   3.6 *   0.00e+00 *  6.16e+00") == \
        "  direct   3.6 *      <1e-9    6.16e+00"
    assert _E_NUMBER.sub(_masked, "number 9.98e+291 > 1e+07; error 2.8e-03") == \
        "number     >1e16 > 1e+07; error 2.8e-03"


async def _computed(pilot) -> None:
    await workers_done(pilot.app)
    await pilot.pause()
    await workers_done(pilot.app)
    await pilot.pause()


def _still(app) -> None:
    """No blinking cursor in a picture."""
    for inp in app.screen.query(Input):
        inp.cursor_blink = False


#: Textual's names of the keys of these characters.
KEY_NAMES = {".": "full_stop", "-": "minus", "+": "plus", ",": "comma", " ": "space",
             "=": "equals_sign", "[": "left_square_bracket", "]": "right_square_bracket"}


async def _type(pilot, text: str) -> None:
    await pilot.press(*[c if c.isalnum() else KEY_NAMES[c] for c in text])


async def _edit(pilot, key: str, text: str) -> None:
    """Row ``key`` of the menu given ``text`` (Enter, the text, Enter)."""
    await pilot.press(key, "enter")
    await _type(pilot, text)
    await pilot.press("enter")


async def menu(pilot):
    await pilot.press("3")


async def gain(pilot):
    pilot.app.screen.goto_stage("GAIN")


async def run1(pilot):
    pilot.app.screen.goto_stage("RUN1")


async def splane(pilot):
    from thesis1.app.stage_view import StageView

    pilot.app.screen.goto_stage("EIGEN")
    await pilot.pause()
    pilot.app.screen.query_one(StageView).scroll_end(animate=False)


async def edit(pilot):
    await pilot.press("3", "enter")
    await _type(pilot, "0.0004")


async def refused(pilot):
    await _edit(pilot, "3", "-1")


async def failed(pilot):
    pilot.app.screen.query_one("#menu").select_field("method")
    await pilot.press("enter")
    await _type(pilot, "modal")
    await pilot.press("enter")
    await _computed(pilot)
    pilot.app.screen.goto_stage("COE")


async def pole_list(pilot):
    await _edit(pilot, "9", "-2, -2, -2, -2")


async def beyond(pilot):
    pilot.app.screen.query_one("#menu").select_field("run2.dt")
    pilot.app.screen.goto_stage("RUN2")


async def compare(pilot):
    await pilot.press("c")
    await _computed(pilot)


async def help_(pilot):
    await pilot.press("question_mark")


async def save(pilot):
    await _edit(pilot, "5", "0.5")
    await _computed(pilot)
    await pilot.press("s")


async def picker(pilot):
    await pilot.press("m")


async def quit_(pilot):
    await _edit(pilot, "5", "0.5")
    await _computed(pilot)
    await pilot.press("q")


async def palette(pilot):
    await pilot.press("ctrl+p")
    await pilot.pause()
    await _type(pilot, "stage")


SCREENS = {"menu": menu, "gain": gain, "run1": run1, "splane": splane, "edit": edit, "refused": refused,
           "failed": failed, "pole_list": pole_list, "beyond": beyond, "compare": compare,
           "help": help_, "save": save, "picker": picker, "quit": quit_, "palette": palette}


@pytest.mark.parametrize("size", SIZES)
@pytest.mark.parametrize("screen", SCREENS)
def test_screen(snap_compare, monkeypatch, tmp_path, screen, size):
    """Each screen, in an 80×24 and a 120×40 terminal (the save dialog proposes a copy in
    the current folder: an empty one here)."""
    monkeypatch.chdir(tmp_path)

    async def run_before(pilot) -> None:
        await _computed(pilot)
        await SCREENS[screen](pilot)
        await _computed(pilot)
        _still(pilot.app)
        _mask_round_off(pilot.app)
        await pilot.pause()

    assert snap_compare(_app("double-integrator" if screen == "compare" else "III"),
                        terminal_size=SIZES[size], run_before=run_before)
