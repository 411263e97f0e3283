"""Saving in the app never drops a model and never holds the screen (issue 23 §2), driven with
Textual's Pilot: the file deleted or emptied while the app is open (`s` writes every model and
says the file was recreated; `q` still asks), two apps saving one file at once (both edits
kept), and a 2,000-model CRLF file saved in a worker while the screen answers a key."""

from __future__ import annotations

import threading

import pytest

from thesis1.model import load_models
from thesis1.model import store

from tests.pilot_helpers import (aio, copy_models, model_table, saved, settle, typed_and_settled,
                                  until)

pytest.importorskip("textual")

from thesis1.app.confirm_quit import ConfirmQuit  # noqa: E402
from thesis1.app.help_screen import HelpScreen  # noqa: E402
from thesis1.app.app import Thesis1App  # noqa: E402
from thesis1.app.inter_screen import InterScreen  # noqa: E402
from thesis1.app.save_dialog import SaveDialog  # noqa: E402


def _app(path, name="III") -> Thesis1App:
    """The app on ``path``, its notices recorded (:func:`_notices`)."""
    app = Thesis1App(str(path), load_models(path), model_name=name)
    _record(app)
    return app


def _notices(app) -> list[str]:
    """What the app said (every notice goes through Thesis1App.notice)."""
    return app.said


def _record(app) -> None:
    app.said = []
    notice = app.notice

    def recording(message, **kw):
        app.said.append(message)
        notice(message, **kw)

    app.notice = recording


async def _edit(pilot, app, keys: str, text: str) -> None:
    await typed_and_settled(pilot, app, [*keys, "enter", *text, "enter"])


async def _start_save(pilot, app) -> None:
    """`s`, enter in the save dialog: the save starts (its worker runs)."""
    await pilot.press("s")
    await until(pilot, lambda: isinstance(app.screen, SaveDialog), what="the save dialog")
    await pilot.press("enter")
    await until(pilot, lambda: app.saving.running or not isinstance(app.screen, SaveDialog),
                what="the save to start")


async def _save(pilot, app) -> None:
    await _start_save(pilot, app)
    await saved(pilot, app)


class _Gate:
    """Holds the save's worker thread inside the pipeline (while it checks the text, the
    folder's lock held) until the test opens it."""

    def __init__(self, monkeypatch, hold: int = 1) -> None:
        self.inside = threading.Event()
        self.open = threading.Event()
        self.hold = hold
        real = store.check

        def check(text, merged, path=None):
            if self.hold > 0:
                self.hold -= 1
                self.inside.set()
                assert self.open.wait(60), "the test never opened the gate"
            return real(text, merged, path)

        monkeypatch.setattr(store, "check", check)


async def _held_save(pilot, app, gate: _Gate) -> None:
    """III's mass edited to 30, saved: the save's worker is held by ``gate``."""
    await settle(app, pilot)
    await _edit(pilot, app, "7", "30")
    await _start_save(pilot, app)
    await until(pilot, lambda: gate.inside.is_set(), what="the save in its worker")


# -- the file deleted or emptied while the app is open -----------------------------------------

@pytest.mark.parametrize("gone", ["deleted", "emptied"])
@aio
async def test_s_after_the_file_went_writes_every_model_and_says_it_was_recreated(tmp_path,
                                                                                  gone):
    src = copy_models(tmp_path)
    names = [m.name for m in load_models(src)]
    app = _app(src)
    async with app.run_test(size=(100, 30)) as pilot:
        await settle(app, pilot)
        await _edit(pilot, app, "7", "30")                 # III's mass
        src.unlink() if gone == "deleted" else src.write_text("")
        await _save(pilot, app)
        assert (f"saved to {src}: wrote all {len(names)} models (the file was recreated)"
                in _notices(app))
        assert not app.edited_names()
    back = {m.name: m for m in load_models(src)}
    assert list(back) == names                              # every model, in its order
    assert back["III"].rotor.mass == 30
    assert "mass = 30\n" in model_table(src.read_text(), "III")


@aio
async def test_q_still_asks_about_unsaved_edits_after_the_file_was_deleted(tmp_path):
    src = copy_models(tmp_path)
    app = _app(src)
    async with app.run_test(size=(100, 30)) as pilot:
        await settle(app, pilot)
        await _edit(pilot, app, "7", "30")
        src.unlink()
        await pilot.press("q")
        await until(pilot, lambda: isinstance(app.screen, ConfirmQuit), what="the quit dialog")
        assert "Model III has edits that are not saved." in str(
            app.screen.query_one("#confirm-text").render())
        await pilot.press("s")                              # save, then quit
        await until(pilot, lambda: not app.is_running, what="the app to end")
    back = {m.name: m for m in load_models(src)}
    assert len(back) == 8 and back["III"].rotor.mass == 30


# -- two apps on one file ---------------------------------------------------------------------

@aio
async def test_two_apps_saving_one_file_at_once_keep_both_edits(tmp_path, monkeypatch):
    """App one's save is held inside the folder's lock; app two saves meanwhile: it waits for
    the lock, then reads one's result and merges its own edit into it."""
    src = copy_models(tmp_path)
    one, two = _app(src, "III"), _app(src, "IV")
    gate = _Gate(monkeypatch)
    async with one.run_test(size=(100, 30)) as p1:
        await settle(one, p1)
        await _edit(p1, one, "3", "0.0008")                 # III's clearance
        async with two.run_test(size=(100, 30)) as p2:      # loads the file as it was
            await settle(two, p2)
            await _edit(p2, two, "7", "30")                 # IV's mass
            await _start_save(p1, one)
            await until(p1, lambda: gate.inside.is_set(), what="one's save in the lock")
            await _start_save(p2, two)
            assert two.saving.running
            assert two.saving.step is None                  # waiting for the lock: not read
            gate.open.set()
            await saved(p1, one)
            await saved(p2, two)
            assert f"saved to {src}: wrote III (clearance)" in _notices(one)
            assert f"saved to {src}: wrote IV (mass); the file's other changes came in (III)" \
                in _notices(two)
    back = {m.name: m for m in load_models(src)}
    assert back["III"].rotor.clearance == 0.0008 and back["IV"].rotor.mass == 30


# -- a large file: saved in a worker, the screen answers meanwhile ------------------------------

def _large(tmp_path, n: int = 2000):
    """The bundled models and ``n`` small general systems, every line ending in CRLF (about
    130 KB of models beside the bundled file)."""
    text = copy_models(tmp_path).read_text()
    text += "".join(f'\n[[model]]\nname = "m{i:04d}"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n'
                    f'poles = [-1, -2]\n' for i in range(n))
    src = tmp_path / "m.toml"
    src.write_bytes(text.replace("\n", "\r\n").encode())
    return src


@aio
async def test_a_2000_model_crlf_file_is_saved_in_a_worker_while_a_key_is_answered(tmp_path,
                                                                                  monkeypatch):
    """The save's worker is held inside the pipeline; `?` pressed meanwhile opens the help
    while the save is still running (order, not milliseconds); then the save ends: one line
    changed, every line's CRLF kept, the progress said."""
    src = _large(tmp_path)
    original = src.read_bytes()
    app = _app(src)
    gate = _Gate(monkeypatch)
    async with app.run_test(size=(100, 30)) as pilot:
        await _held_save(pilot, app, gate)
        await pilot.press("question_mark")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen), what="the help")
        assert app.saving.running and app.saving.worker.is_running   # still saving
        await pilot.press("escape")
        gate.open.set()
        await saved(pilot, app)
        assert isinstance(app.screen, InterScreen)
        assert f"saving {src}: checking the 2,008 models…" in _notices(app)
        assert f"saved to {src}: wrote III (mass)" in _notices(app)
    table = model_table(original.decode(), "III")
    expected = original.decode().replace(table, table.replace("mass = 25.0\r\n",
                                                              "mass = 30\r\n"))
    assert expected != original.decode() and src.read_bytes() == expected.encode()


@aio
async def test_s_during_a_save_says_one_is_under_way_and_an_unexpected_error_is_said(
        tmp_path, monkeypatch):
    src = copy_models(tmp_path)
    app = _app(src)
    gate = _Gate(monkeypatch)
    async with app.run_test(size=(100, 30)) as pilot:
        await _held_save(pilot, app, gate)
        await _start_save(pilot, app)                       # a second s meanwhile
        assert "a save is under way: wait for it to end" in _notices(app)
        gate.open.set()
        await saved(pilot, app)
        assert f"saved to {src}: wrote III (mass)" in _notices(app)

        def broken(*args, **kwargs):
            raise RuntimeError("a bug")

        monkeypatch.setattr(store, "check", broken)
        await _edit(pilot, app, "7", "31")
        before = src.read_bytes()
        await _save(pilot, app)
        assert f"{src}: not saved: RuntimeError: a bug; the file is as it was" in _notices(app)
        assert app.is_running and app.is_edited("III") and src.read_bytes() == before


@aio
async def test_an_edit_typed_while_the_file_is_saved_stays_open_and_unsaved(tmp_path,
                                                                           monkeypatch):
    src = copy_models(tmp_path)
    app = _app(src)
    gate = _Gate(monkeypatch)
    async with app.run_test(size=(100, 30)) as pilot:
        await _held_save(pilot, app, gate)
        await pilot.press("7", "enter", "3", "1")           # mass again, while it saves
        await until(pilot, lambda: app.screen.panel.editing, what="the edit line")
        gate.open.set()
        await saved(pilot, app)
        assert f"saved to {src}: wrote III (mass)" in _notices(app)
        assert app.screen.panel.editing                     # the save did not close it
        await pilot.press("enter")
        await settle(app, pilot)
        assert app.current_model.rotor.mass == 31 and app.is_edited("III")
    assert {m.name: m for m in load_models(src)}["III"].rotor.mass == 30


