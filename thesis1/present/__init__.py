"""Presenters: what the stages returned, as text, JSON, files, plots (nothing here computes).

Importing any presenter registers every result type's presenters with the one dispatch,
:mod:`thesis1.present.results` (the modules below); a module that adds a result type's
presenters is listed here too.
"""

from . import freq as _freq  # noqa: F401  (registers FREQ's presenters with results)
from . import stage_json, stage_sections  # noqa: F401  (registers the presenters)
from . import margins as _margins  # noqa: F401  (registers MARGINS's presenters)
