"""Random key sequences never crash the terminal app.

A seeded stream of a few thousand key presses — stage stepping, parameter numbers, edits with
random (often bad) values, pole sets, model picking, save and write dialogs, compare, help,
escape, quit requests, the command palette — goes to ``Thesis1App`` under Textual's Pilot, one
key at a time and, every fourth group of sixteen, all at once (a key held down); now and then a
group arrives as one bracketed paste.  Whatever the keys do, no exception may escape the app,
the screen must still be the INTER screen (or the app must have quit cleanly), and every model
it holds must still be a valid model: a bad edit is refused, never stored.  The app works in a temporary folder, so what "save" and "write" do
lands there.
"""

from __future__ import annotations

import asyncio
import random
import shutil

import pytest

from thesis1.model import load_models

from tests.pilot_helpers import workers_done
from tests.thesis_data import MODELS_TOML

pytest.importorskip("textual")

from textual import events  # noqa: E402
from textual.app import App  # noqa: E402

from thesis1.app.app import Thesis1App  # noqa: E402
from thesis1.app.inter_screen import InterScreen  # noqa: E402

# Keys a user might press, with weights: navigation and menu keys, then what one types on the
# edit line (numbers, signs, exponents, complex parts, junk) and the keys that end an edit.
COMMANDS = ["n", "p", "right", "left", "up", "down", "e", "enter", "escape", "tab",
            "left_square_bracket", "right_square_bracket", "r", "home", "end", "pageup",
            "pagedown"]
# Keys that open a dialog or start background work (compare, write the outputs), pressed more
# rarely: each compare or write costs up to a second of CPU in a worker thread.
RARE = ["m", "c", "w", "s", "question_mark", "q", "ctrl+p"]
DIGITS = [str(d) for d in range(10)]
TYPING = DIGITS + [".", "-", "+", "e", "j", "x", "backspace", "delete", "space", "comma",
                   "i", "n", "f", "a"]
SESSIONS = 4               # app sessions (a "q" without edits ends one early)
PRESSES = 2000             # in all


def key_stream(rng: random.Random, count: int) -> list[str]:
    keys = []
    while len(keys) < count:
        roll = rng.random()
        if roll < 0.02:
            keys.append(rng.choice(RARE))
        elif roll < 0.45:
            keys.append(rng.choice(COMMANDS))
        elif roll < 0.65:
            keys.append(rng.choice(DIGITS))
        else:                                   # an edit: e, some typing, then enter or escape
            keys.append("e")
            keys += [rng.choice(TYPING) for _ in range(rng.randint(0, 8))]
            keys.append("enter" if rng.random() < 0.8 else "escape")
    return keys[:count]


#: The keys of the stream that are not their own character: key → (Textual's key name, its
#: character), as Pilot.press sends them (test_key_events_are_what_pilot_sends checks it).
NAMED_KEYS = {
    "+": ("plus", "+"), "-": ("minus", "-"), ".": ("full_stop", "."),
    "backspace": ("backspace", "\x08"), "delete": ("delete", "\x7f"),
    "escape": ("escape", "\x1b"), "tab": ("tab", "\t"), "space": ("space", " "),
    "comma": ("comma", ","), "question_mark": ("question_mark", "?"),
    "left_square_bracket": ("left_square_bracket", "["),
    "right_square_bracket": ("right_square_bracket", "]"),
}


def key_event(key: str) -> events.Key:
    """The event Textual's Pilot would send for ``key`` (a letter or digit is its own
    character; enter, the arrows, home … and ctrl+p have none)."""
    if key in NAMED_KEYS:
        return events.Key(*NAMED_KEYS[key])
    return events.Key(key, key if len(key) == 1 else None)


async def type_keys(app, pilot, keys: list[str], paced: bool = True) -> None:
    """Press ``keys``: one at a time, each handled before the next (``paced``), or queued all
    at once as when a key is held down or text is pasted.  (Pilot.press also waits for the
    animator and twice until the process looks idle after every key: too slow for thousands
    of keys; a posted key and :func:`handled` is handled just the same.)"""
    for key in keys:
        event = key_event(key)
        event.set_sender(app)
        app.post_message(event)
        if paced:
            await handled(app, pilot)
    await handled(app, pilot)


async def handled(app, pilot) -> None:
    """Until the app has handled what it was sent: the screen and its widgets have read their
    messages, the workers those started (an edit's validation, a run, a figure) have ended,
    and what they posted back has been read.  (``pilot.pause()`` waits as well until the
    process looks idle, which costs at least 20 ms of sleep a key; this waits for the work
    itself.)"""
    await pilot.pause(0)
    for _ in range(8):                  # what a worker posts back may start another
        if all(worker.is_finished for worker in app.workers):
            return
        await workers_done(app)
        await pilot.pause(0)


async def session(path, keys: list[str]) -> int:
    """One app session on ``path`` fed ``keys`` 16 at a time; returns how many it took before
    it quit (a "q" without unsaved edits, or "y" in the quit dialog, ends it)."""
    app = Thesis1App(str(path), load_models(path), model_name="III",
                     outdir=path.parent / "thesis1-out")
    pressed = 0
    async with app.run_test(size=(100, 32)) as pilot:
        await pilot.pause()
        for i in range(0, len(keys), 16):
            if not app.is_running:
                break
            group = keys[i:i + 16]
            if i % 128 == 80:             # now and then the group comes as a paste
                text = "".join("\r" if k == "enter" else k for k in group
                               if len(k) == 1 or k == "enter")
                paste = events.Paste(text)
                paste.set_sender(app)
                app.post_message(paste)
                await pilot.pause()
            else:
                await type_keys(app, pilot, group, paced=i % 64 != 48)  # some bursts
            pressed += len(group)
        if app.is_running:
            await workers_done(app)
            await pilot.pause()
            assert isinstance(app.screen_stack[0], InterScreen)
    # an exception in the app is raised again when run_test's block ends: it fails the test
    assert app.return_code in (None, 0)
    for model in app.models.values():       # what the app holds still validates
        assert model.with_values() == model
    return pressed


@pytest.mark.parametrize("seed", range(SESSIONS))
def test_random_keys_never_crash_the_app(tmp_path, monkeypatch, seed):
    shutil.copy(MODELS_TOML, tmp_path / "models.toml")
    monkeypatch.chdir(tmp_path)
    keys = key_stream(random.Random(1988 + seed), PRESSES // SESSIONS)
    sessions = 0
    while keys:                             # the app quit: start it again on the rest
        pressed = asyncio.run(session(tmp_path / "models.toml", keys))
        keys = keys[pressed:]
        sessions += 1
        # the models file is the original or a valid save of the edits
        load_models(tmp_path / "models.toml")
    assert sessions >= 1


@pytest.mark.parametrize("opener", ["m", "s"])
def test_enter_held_down_in_a_dialog(tmp_path, monkeypatch, opener):
    """Enter pressed twice before the screen catches up (key repeat, paste)."""
    shutil.copy(MODELS_TOML, tmp_path / "models.toml")
    monkeypatch.chdir(tmp_path)

    async def go():
        path = tmp_path / "models.toml"
        app = Thesis1App(str(path), load_models(path), model_name="III",
                         outdir=tmp_path / "thesis1-out")
        async with app.run_test(size=(100, 32)) as pilot:
            await pilot.pause()
            await type_keys(app, pilot, [opener])
            await type_keys(app, pilot, ["enter", "enter"], paced=False)
            await pilot.pause()
            assert isinstance(app.screen, InterScreen)
        # (an exception in the app is raised again as run_test's block ends)

    asyncio.run(go())


class _Recorder(App):
    """Records the key events it is sent."""

    def __init__(self) -> None:
        super().__init__()
        self.seen: list[tuple[str, str | None]] = []

    def on_key(self, event: events.Key) -> None:
        self.seen.append((event.key, event.character))


def test_key_events_are_what_pilot_sends():
    """The events the fuzz posts are the ones Pilot.press sends for the same keys."""
    keys = sorted(set(COMMANDS + RARE + TYPING) - {"ctrl+p", "tab"}) + ["+", "-", "."]

    async def go():
        app = _Recorder()
        async with app.run_test() as pilot:
            for key in keys:
                await pilot.press(key)
            pressed = list(app.seen)
            app.seen.clear()
            for key in keys:
                event = key_event(key)
                event.set_sender(app)
                app.post_message(event)
            await pilot.pause()
            return pressed, list(app.seen)

    pressed, posted = asyncio.run(go())
    assert len(pressed) == len(keys)
    assert posted == pressed
