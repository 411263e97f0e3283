"""The TOML text of what the user typed, for saving an edit as typed: ``6e5`` stays ``6e5``,
``-1`` stays ``-1``, a pole list keeps its tokens.

Plain module: no Textual import.
"""

from __future__ import annotations

import tomllib
from typing import Any

from ..model import Model, format_pole
from ..numbers import exact_text
from .edit_parse import is_pole_list, tokens, toml_or_none
from .menu_rows import KEY_ROW, MenuRow, RowKind, dominant_form

__all__ = ["typed_values"]


def _inline_text(body: str) -> str:
    """What was typed, as TOML text: as typed when TOML reads it, else a quoted string."""
    try:
        tomllib.loads("value = " + body)
        return body
    except tomllib.TOMLDecodeError:
        return '"' + body.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _token_literal(token: Any) -> str:
    """A pole as TOML text: a number as typed when TOML reads it as one, else a string."""
    if isinstance(token, str):
        try:
            value = tomllib.loads(f"x = {token}")["x"]
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                return token
        except tomllib.TOMLDecodeError:
            pass
        return '"' + token.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return _token_literal(exact_text(token)) if isinstance(token, float) else \
        _token_literal(str(format_pole(token)))


def typed_values(model: Model, pole_set: int, row: MenuRow, text: str,
                 new: Model) -> dict[str, str]:
    """The TOML text of what the user typed on ``row``, by model key, for saving it as typed
    (``6e5`` stays ``6e5``, ``-1`` stays ``-1``).  Empty when there is nothing typed to keep."""
    body = text.strip()
    if row.kind in (RowKind.NUMBER, RowKind.MATRIX) and body:
        return {row.field: body}
    if row.kind == RowKind.KEY and body:
        if row.field == "C":
            return {"C": body}
        if row.field == "observer_poles":
            return {"observer_poles": "[" + ", ".join(_token_literal(t)
                                                      for t in tokens(text)) + "]"}
        if row.field == "observer":
            return {"observer": f"{{ speed = {_token_literal(body)} }}"}
        if KEY_ROW[row.field].parse is toml_or_none and body.lower() != "none":
            return {row.field: _inline_text(body)}
        return {}
    if not (row.kind == RowKind.POLES or row.is_pole) or new.specs is not None:
        return {}
    if row.kind in (RowKind.POLES, RowKind.SPECS) or is_pole_list(text):
        edited = [_token_literal(t) for t in tokens(text)]
    else:
        form = dominant_form(model.pole_sets[pole_set - 1])
        index = {RowKind.POLE3: 0, RowKind.POLE4: 1}.get(row.kind)
        edited = []
        reals = 0
        for p in new.pole_sets[pole_set - 1]:
            p = complex(p)
            if p.imag == 0:
                edited.append(body if reals == index and form is not None
                              else _token_literal(format_pole(p)))
                reals += 1
            else:
                edited.append(_token_literal(format_pole(p)))
    sets = [[_token_literal(format_pole(p)) for p in s] for s in new.pole_sets]
    sets[pole_set - 1] = edited
    lists = ["[" + ", ".join(s) + "]" for s in sets]
    if len(lists) == 1:
        return {"poles": lists[0]}
    return {"pole_sets": "[" + ", ".join(lists) + "]"}
