"""Models back to TOML, comments and layout kept: see :mod:`thesis1.model.store`.

This module re-exports its names so that ``from thesis1.store import ...`` keeps working.
"""

from .model.store import new_document, save_models, updated_text, write_keeping_mode

__all__ = ["updated_text", "save_models", "new_document", "write_keeping_mode"]
