"""What the Pilot tests share: running an async test, waiting for the app to settle, a
writable copy of the bundled models file (no Textual imported here)."""

from __future__ import annotations

import asyncio
import functools
import shutil

from thesis_data import MODELS_TOML


def aio(test):
    """Run an async test in its own event loop (no pytest-asyncio needed)."""
    @functools.wraps(test)
    def wrapper(*args, **kwargs):
        return asyncio.run(test(*args, **kwargs))
    return wrapper


async def settle(app, pilot) -> None:
    """Until the engine's workers are done and what they posted is shown (twice: a finished
    run starts the plot workers)."""
    await app.workers.wait_for_complete()
    await pilot.pause()
    await app.workers.wait_for_complete()
    await pilot.pause()


def copy_models(tmp_path, name="m.toml"):
    """The bundled models file copied to ``tmp_path`` (a file the app may save to)."""
    src = tmp_path / name
    shutil.copy(MODELS_TOML, src)
    return src


async def until(pilot, condition, seconds: float = 60.0, what: str = "the condition") -> None:
    """Let the app run (``pilot.pause()``, no fixed sleep) until ``condition()`` holds; a test
    failure, not a hang, when it does not within ``seconds``."""
    import time

    import pytest

    deadline = time.monotonic() + seconds
    while not condition():
        if time.monotonic() > deadline:
            pytest.fail(f"{what} did not happen within {seconds:g} s")
        await pilot.pause()


async def saved(pilot, app) -> None:
    """Until the save started (the app's save runs in a worker: thesis1.app.saving) has ended
    and what it said is shown (a notice, the conflict dialog)."""
    await until(pilot, lambda: not app.saving.running, what="the save")
    await pilot.pause()


async def edit_row(pilot, app, field: str, text: str) -> None:
    """Edit the menu row of ``field`` to ``text`` as a user would (the palette's "edit: …",
    the keys, enter) and wait for the run it starts."""
    from textual.widgets import Input

    app.screen.edit_field(field)
    await pilot.pause()
    assert app.screen.focused is app.screen.query_one("#edit-input", Input)
    await pilot.press(*text, "enter")
    await settle(app, pilot)


def model_table(text: str, name: str) -> str:
    """The ``[[model]]`` table of ``name`` in a models file's text (up to the next one)."""
    start = text.index(f'name = "{name}"')
    end = text.find("[[model]]", start)
    return text[start: end if end >= 0 else len(text)]
