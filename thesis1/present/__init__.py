"""Presenters: what the stages returned, as text, JSON, files, plots (nothing here computes)."""

from . import freq as _freq  # noqa: E402,F401  (registers FREQ's presenters with results)
