"""What the app's Pilot tests share: an app on the thesis's models, run under Textual's pilot;
what the stage panel and the menu show; an edit typed as a user types it; and A and B of eq. 4.2
for Model III, built by hand (independently of thesis1.bearing) to check what the app computes.
"""

from __future__ import annotations

import contextlib
import math

import numpy as np
import pytest
from tests.pilot_helpers import settle, spy_toasts, until
from tests.thesis_data import ECCENTRICITY, MASS, MODELS_TOML, SPRING

from thesis1.model import load_models

pytest.importorskip("textual")

from textual import events  # noqa: E402
from textual.widgets import Static  # noqa: E402

from thesis1.app.inter_menu import InterMenu  # noqa: E402
from thesis1.app.app import Thesis1App  # noqa: E402
from thesis1.app.stage_view import StageView  # noqa: E402


def hand_A(clearance: float, land=0.024, radius=0.0016, eta=0.103, phi=45.0,
           mass=MASS) -> np.ndarray:
    """A of eq. 4.2 for Model III's bearing with another clearance, by hand: the π-film
    coefficients of eq. 3.3/3.4 rotated by eq. 3.12 (φ in radians, as THESIS1 used it)."""
    e = ECCENTRICITY
    scale = math.pi * eta * radius * (land / clearance) ** 3
    crr = (1 + 2 * e * e) / (2 * (1 - e * e) ** 2.5) * scale
    crs = 2 * e / (math.pi * (1 - e * e) ** 2) * scale
    css = 1 / (2 * (1 - e * e) ** 1.5) * scale
    co, si = math.cos(phi), math.sin(phi)
    cxx = crr * co ** 2 + css * si ** 2 - 2 * crs * co * si
    cxy = crs * co ** 2 - crs * si ** 2 + (crr - css) * co * si
    cyy = css * co ** 2 + crr * si ** 2 + 2 * crs * co * si
    k = SPRING / mass
    return np.array([[0, 1, 0, 0], [-k, -cxx / mass, 0, -cxy / mass],
                     [0, 0, 0, 1], [0, -cxy / mass, -k, -cyy / mass]])


HAND_B = np.array([[0, 0], [1 / MASS, 0], [0, 0], [0, 1 / MASS]])


def thesis_models():
    """The bundled models file the tests read (data/models.toml: Table 4.1.1's rotors, …)."""
    return load_models(MODELS_TOML)


def new_app(models=None, path=MODELS_TOML, name="III", **kw) -> Thesis1App:
    """The app on ``path``'s models (or ``models``), showing ``name``; its toasts recorded."""
    models = models if models is not None else load_models(path)
    app = Thesis1App(str(path), models, model_name=name, **kw)
    spy_toasts(app)                     # toasts(app): what the app shows in toasts
    return app


@contextlib.asynccontextmanager
async def running(app, size=(80, 24), **kw):
    """``app`` under Textual's pilot in a ``size`` terminal, its first computation shown."""
    async with app.run_test(size=size, **kw) as pilot:
        await settle(app, pilot)
        yield pilot


def panel_text(app) -> str:
    """Everything the stage panel shows, as plain text."""
    view = app.screen.query_one(StageView)
    parts = []
    for w in view.query("*"):
        if hasattr(w, "lines") and hasattr(w, "matrix"):
            parts += w.lines(w.content_size.width)
        elif isinstance(w, Static):
            parts.append(str(w.render()))
    return "\n".join(parts)


def menu_row(app, key: str = "", field: str | None = None):
    """The menu's row of number ``key`` (or of ``field``)."""
    menu = app.screen.query_one(InterMenu)
    return next(r for r in menu.rows if (r.key == key if field is None else r.field == field))


def value_shown(app, key: str) -> str:
    return menu_row(app, key).value


def edit_error(app) -> str:
    """The refusal shown under the edit line ("" when none)."""
    return str(app.screen.query_one("#edit-error", Static).render())


async def edit(pilot, app, number_keys: str, text: str) -> None:
    """Pick a parameter by its number, enter, type ``text``, enter — sent as one burst of
    keys, none waiting for the one before (the app applies them in order; see
    tests/app/test_app_keys.py), then until what they started is shown."""
    await typed_at_once(pilot, list(number_keys) + ["enter"] + keys_of(text) + ["enter"])
    await settle(app, pilot)


async def edit_field(pilot, app, field: str, text: str, kind: str | None = None) -> None:
    """Highlight the row of ``field`` with ↑/↓ as a user would, then edit it (an empty
    ``text``: the value deleted)."""
    menu = app.screen.query_one(InterMenu)
    target = next(i for i, r in enumerate(menu.rows)
                  if r.field == field and (kind is None or r.kind == kind))
    await pilot.press("1")
    downs = target - menu.row_index
    await typed_at_once(pilot, ["down"] * downs + ["enter"]
                        + (keys_of(text) if text else ["backspace"]) + ["enter"])
    await settle(app, pilot)


async def burst(pilot, keys: list) -> None:
    """Type ``keys`` one after the other, each handled before the next (as a person types;
    a paste arrives as one Paste event).  A key is a name ("down", "enter", "3") or a
    (name, character) pair as :func:`keys_of` gives."""
    for key in keys:
        name = key[0] if isinstance(key, tuple) else key
        await pilot.press(name)


#: The characters of a key whose name is not its character, and Textual's names of characters.
KEY_CHARACTERS = {"enter": "\r", "backspace": "\x7f", "escape": "\x1b", "tab": "\t"}
CHARACTER_NAMES = {".": "full_stop", "-": "minus", "+": "plus", ",": "comma", " ": "space",
                   "=": "equals_sign", "*": "asterisk", "/": "slash", "(": "left_parenthesis",
                   ")": "right_parenthesis", "_": "underscore", ":": "colon"}


def key_event(key) -> events.Key:
    """The Key event a terminal gives for ``key``: a name ("down", "enter", "3", ".",
    "ctrl+u") or a (name, character) pair as :func:`keys_of` gives."""
    if isinstance(key, tuple):
        name, char = key
    elif len(key) == 1:
        name, char = key, key
    elif key.startswith("ctrl+") and len(key) == 6:
        name, char = key, chr(ord(key[-1]) - 96)
    else:
        name, char = key, KEY_CHARACTERS.get(key)
    if char is not None and len(char) == 1 and name == char:
        name = CHARACTER_NAMES.get(char, name if char.isalnum() else f"U+{ord(char):04X}")
    return events.Key(name, char)


async def typed_at_once(pilot, keys: list) -> None:
    """Post ``keys`` to the app in one go, as a fast typist or a paste of keys sends them
    (none waits for the one before to be handled), and return once the app has read them all:
    a callback queued behind them runs after the last (the app's messages are handled in
    order)."""
    app = pilot.app
    read = []
    for key in keys:
        app.post_message(key_event(key))
    app.call_later(read.append, True)
    await until(pilot, lambda: bool(read), what="the keys read")


def keys_of(text: str) -> list[tuple[str, str]]:
    """The keys of typing ``text`` (⏎ for enter), as (name, character)."""
    return [("enter", "\r") if c == "⏎" else (c, c) for c in text]
