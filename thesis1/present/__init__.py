"""Presenters: what the stages returned, as text, JSON, files, plots (nothing here computes)."""
