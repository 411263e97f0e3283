"""What an edit of a menu row means: :func:`apply_edit` turns what the user typed into a new
model through :meth:`~thesis1.model.Model.with_values`, which validates it exactly as a models
file is validated (a bad value raises :class:`~thesis1.model.ModelError` and the old model stays
as it was); :func:`toggle` switches INTER 13–15.

Plain module: no Textual import.
"""

from __future__ import annotations

import tomllib
from typing import Any, Sequence

from ..model import Model, ModelError, format_pole
from .edit_parse import (
    is_pole_list,
    is_specs,
    parse_number,
    parse_pole_list,
    parse_specs,
    run_value,
)
from .menu_rows import FORM_KINDS, KEY_ROW, MenuRow, RowKind, dominant_form

__all__ = ["apply_edit", "toggle", "MAX_NESTING", "nesting"]


def _with_pole_set(model: Model, pole_set: int, poles: Sequence[Any]) -> Model:
    sets: list[list[Any]] = [[format_pole(p) for p in s] for s in model.pole_sets]
    sets[pole_set - 1] = list(poles)
    if len(sets) == 1:
        return model.with_values(poles=sets[0])
    return model.with_values(pole_sets=sets)


def _with_run_setting(model: Model, field: str, text: str) -> Model:
    stage, key = field.split(".")
    table = dict(model.to_dict().get(stage) or {})
    value = run_value(key, text)
    if value is None:
        table.pop(key, None)
    else:
        table[key] = value
    return model.with_values(**{stage: table or None})


def _in_place(poles: Sequence[complex], form: tuple[float, float, float, float]) -> list[Any]:
    """The pole set with a ± bj, c, d set to ``form``, each in the place it had (two-disk's
    ``[-2, -1, "-1+1j", "-1-1j"]`` keeps its order)."""
    a, b, c, d = form
    out: list[Any] = []
    reals = iter((c, d))
    for p in poles:
        p = complex(p)
        if p.imag > 0:
            out.append(format_pole(complex(a, b)))
        elif p.imag < 0:
            out.append(format_pole(complex(a, -b)))
        else:
            out.append(next(reals))
    return out


#: The deepest nesting of [ ] and { } an edit may have: a matrix needs 2, a specification
#: table 2 (a 600-deep paste overflowed the TOML parser's recursion).
MAX_NESTING = 8


def nesting(text: str) -> int:
    """How deeply ``text``'s brackets ([ ] and { }) nest (unbalanced ones count as opened)."""
    depth = deepest = 0
    for c in text:
        if c in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif c in "]}":
            depth = max(0, depth - 1)
    return deepest


def apply_edit(model: Model, pole_set: int, row: MenuRow, text: str) -> Model:
    """The model with ``row`` set to what the user typed, validated as a file would be.

    Raises :class:`ModelError` (one line: model, field, reason); ``model`` is unchanged.
    """
    deep = nesting(text)
    if deep > MAX_NESTING:
        raise ModelError(f"brackets nested {deep} deep (at most {MAX_NESTING}: a matrix is "
                         f"2)", model=model.name, field=row.field)
    if row.kind == RowKind.NUMBER:
        try:
            value: Any = float(text.strip())
        except ValueError:
            value = text.strip()      # the engine says what is wrong with it
        return model.with_values(**{row.field: value})
    if row.kind == RowKind.MATRIX:
        try:
            value = tomllib.loads("value = " + text.strip())["value"]
        except tomllib.TOMLDecodeError:
            raise ModelError(f"expected a matrix as a list of rows like [[0, 1], [-2, -3]], "
                             f"got {text.strip()!r}", model=model.name, field=row.field) \
                from None
        return model.with_values(**{row.field: value})
    if row.kind == RowKind.KEY:
        return model.with_values(**KEY_ROW[row.field].parse(model, row.field, text))
    if (row.kind == RowKind.POLES or row.is_pole) and is_specs(text):
        return model.with_values(specs=parse_specs(model, text), poles=None, pole_sets=None)
    if row.kind in (RowKind.POLES, RowKind.SPECS) or (row.is_pole and is_pole_list(text)):
        if row.kind == RowKind.SPECS and model.specs is not None:
            return model.with_values(poles=parse_pole_list(text))
        return _with_pole_set(model, pole_set, parse_pole_list(text))
    if row.kind in FORM_KINDS:
        form = dominant_form(model.pole_sets[pole_set - 1])
        if form is None:  # the row is stale: the set changed form under it
            raise ModelError("the pole set is no longer of the form a ± bj, c, d",
                             model=model.name, field="poles")
        a, b, c, d = form
        label = {RowKind.POLE_REAL: "9 (real part a)", RowKind.POLE_IMAG: "10 (imaginary part b)",
                 RowKind.POLE3: "11 (third pole c)", RowKind.POLE4: "12 (fourth pole d)"}[row.kind]
        v = parse_number(model, f"poles {label}", text)
        if row.kind == RowKind.POLE_REAL:
            a = v
        elif row.kind == RowKind.POLE_IMAG:
            if v < 0:
                raise ModelError(f"give it with the + sign (the pair is a ± bj), got "
                                 f"{text.strip()}", model=model.name, field=f"poles {label}")
            b = v
        elif row.kind == RowKind.POLE3:
            c = v
        else:
            d = v
        return _with_pole_set(model, pole_set, _in_place(model.pole_sets[pole_set - 1],
                                                         (a, b, c, d)))
    if row.kind == RowKind.CHOICE:
        return model.with_values(**{row.field: text.strip()})
    if row.kind == RowKind.RUN:
        return _with_run_setting(model, row.field, text)
    if row.is_toggle:
        return toggle(model, row)
    raise ValueError(f"row {row.key} cannot be edited")


def toggle(model: Model, row: MenuRow) -> Model:
    """Switch 13, 14 or 15 flipped."""
    return model.with_values(**{row.field: not getattr(model, row.field)})
