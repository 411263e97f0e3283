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
