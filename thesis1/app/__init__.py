"""The thesis1 terminal app: THESIS1's INTER menu and its stages, in Textual.

The widgets (one per file) import Textual; :mod:`thesis1.app.menu_rows`,
:mod:`~thesis1.app.edits`, :mod:`~thesis1.app.edit_parse` and :mod:`~thesis1.app.typed` (the
INTER menu's rows, what an edit means, how typed text is read and kept as typed) do not, and the
stage tables are :mod:`thesis1.present.tables`' (shared with the text listing), so they can be
tested and reused without a terminal.  ``from thesis1.app.main import Thesis1App`` starts it
(the App: :mod:`thesis1.app.app`; its screen: :mod:`thesis1.app.inter_screen`).
"""
