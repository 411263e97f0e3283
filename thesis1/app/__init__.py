"""The thesis1 terminal app: THESIS1's INTER menu and its stages, in Textual.

The widgets (one per file) import Textual; :mod:`thesis1.app.inter` (the INTER menu's rows and
edits) does not, and the stage tables are :mod:`thesis1.present.tables`' (shared with the text
listing), so they can be tested and reused without a terminal.  ``from thesis1.app.main import Thesis1App`` starts it.
"""
