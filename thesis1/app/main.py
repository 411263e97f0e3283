"""The app's entry point: :class:`Thesis1App`, the one name the command line (``thesis1
[FILE]``) imports to start the app; the App is :mod:`thesis1.app.app`, its screen
:mod:`thesis1.app.inter_screen`."""

from __future__ import annotations

from .app import Thesis1App

__all__ = ["Thesis1App"]
