"""The one error type of bad input, and the "did you mean" hint every message shares."""

from __future__ import annotations

import difflib
from typing import Sequence

__all__ = ["ModelError", "did_you_mean"]


class ModelError(ValueError):
    """Bad input: one line naming where it is (file, model, field) and what is wrong."""

    def __init__(self, message: str, *, path: str | None = None, model: str | None = None,
                 field: str | None = None, line: int | None = None):
        self.message = message
        self.path = path
        self.model = model
        self.field = field
        self.line = line
        super().__init__(str(self))

    def located(self, path: str | None) -> "ModelError":
        """The same error, with the file filled in."""
        return ModelError(self.message, path=path, model=self.model, field=self.field,
                          line=self.line)

    def __str__(self) -> str:
        parts = []
        if self.path:
            parts.append(self.path if self.line is None else f"{self.path}:{self.line}")
        elif self.line is not None:
            parts.append(f"line {self.line}")
        if self.model is not None:
            parts.append(f"model {self.model!r}" if not self.model.startswith("#")
                         else f"model {self.model}")
        if self.field:
            parts.append(self.field)
        parts.append(self.message)
        return ": ".join(parts)


def did_you_mean(name: str, choices: Sequence[str], cutoff: float = 0.6) -> str:
    """" (did you mean 'x'?)" for the nearest of ``choices``, or "" when none is near."""
    close = difflib.get_close_matches(name, list(choices), n=1, cutoff=cutoff)
    return f" (did you mean {close[0]!r}?)" if close else ""
