"""One dispatch from a result's type to what the presenters show of it.

A stage or analysis result holds numbers, arrays and typed notes only.  What a reader sees of it
is made here, by type: :func:`sections` (the blocks under the Fortran's headings, for the text
listing and the app), :func:`summary` (one line: what the stage found) and :func:`to_json`
(plain data for the JSON document).  A new result type registers its three presenters::

    @sections.register
    def _(result: Freq) -> list[Section]: ...

The text listing, the JSON writer and the app all call these, never a method of the result.
"""

from __future__ import annotations

from functools import singledispatch
from typing import Any

__all__ = ["sections", "summary", "to_json"]


@singledispatch
def sections(result: Any) -> list:
    """The printed blocks of ``result``, in order, each a heading and what is under it."""
    return list(result.sections())          # transitional: results not yet registered here


@singledispatch
def summary(result: Any) -> str:
    """One line saying what the stage found."""
    return result.summary()                 # transitional


@singledispatch
def to_json(result: Any) -> dict[str, Any]:
    """``result`` as plain data (numbers, lists, strings) for the JSON document."""
    return result.to_json()                 # transitional
