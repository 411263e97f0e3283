"""THESIS1's INTER menu as data: the rows the app lists, and what an edit of a row means.

Subroutine INTER (Appendix III) asks for fifteen numbers: 1–8 the bearing, 9–12 the desired poles
a ± bj, c, d, 13–15 the output switches, then lists them and asks "DO YOU WANT TO CHANGE ANY
VARIABLE ?".  :func:`menu_rows` gives that listing for any model; :func:`apply_edit` turns what
the user typed into a new model through :meth:`~thesis1.models.Model.with_values`, which
validates it exactly as a models file is validated (a bad value raises
:class:`~thesis1.models.ModelError` and the old model stays as it was).

The labels keep the Fortran's wording and spelling ("IMAGINER PART …").  Where THESIS1's four
pole entries cannot hold a pole set (not of the form a ± bj, c, d), rows 9–12 become one row
holding the whole list; a general (A, B) model lists its matrices in place of rows 1–8.

Plain module: no Textual import.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from typing import Any, Sequence

from ..models import INTER_PARAMETERS, Model, ModelError, format_pole

__all__ = ["MenuRow", "menu_rows", "dominant_form", "apply_edit", "toggle", "pole_text",
           "number_text", "POLE_LABELS", "SWITCH_LABELS"]

#: INTER 9–12, as THESIS1 printed them (its own spelling; "(+)" for "IN (+) SIGN").
POLE_LABELS = (
    (9, "REAL PART OF DESIRED DOMINANT POLES"),
    (10, "IMAGINER PART OF DOMINANT POLES (+)"),
    (11, "THIRD REAL DESIRED POLE"),
    (12, "FOURTH REAL DESIRED POLE"),
)
#: INTER 13–15 and the model fields they set.
SWITCH_LABELS = (
    (13, "NUMERICAL OUTPUT", "numerical_output"),
    (14, "GRAPHICAL OUTPUT", "graphical_output"),
    (15, "PLOTTER OUTPUT", "plotter_output"),
)
POLE_UNIT = "1/s"


@dataclass(frozen=True)
class MenuRow:
    """One line of the INTER menu.

    ``key`` is what the menu numbers it ("3", "9-12", "A"); ``kind`` says how it is edited:
    "number" (INTER 1–8), "pole_real", "pole_imag", "pole3", "pole4" (9–12 of a ± bj, c, d),
    "poles" (9–12 as one list), "matrix" (A, B, C of a general system), "switch" (13, 14) and
    "plotter" (15).  ``field`` is the TOML field it changes; ``edit_text`` what the edit line
    starts with.
    """

    key: str
    label: str
    unit: str
    value: str
    kind: str
    field: str
    edit_text: str

    @property
    def number(self) -> int | None:
        """The INTER number a user types to pick the row (9 for "9-12"), or None."""
        head = self.key.split("-")[0]
        return int(head) if head.isdigit() else None

    @property
    def is_toggle(self) -> bool:
        return self.kind in ("switch", "plotter")


def number_text(v: float) -> str:
    """A parameter value as the menu shows it and the edit line starts with (round-trips)."""
    v = float(v)
    short = f"{v:.6g}"
    return short if float(short) == v else repr(v)


def _complex_text(z: complex) -> str:
    z = complex(z)
    if z.imag == 0:
        return number_text(z.real)
    return f"{number_text(z.real)}{'+' if z.imag >= 0 else '-'}{number_text(abs(z.imag))}j"


def pole_text(poles: Sequence[complex]) -> str:
    """A pole list as one line: "-1+0.5j, -1-0.5j, -1.25, -1.5"."""
    return ", ".join(_complex_text(p) for p in poles)


def _matrix_text(rows: Sequence[Sequence[float]]) -> str:
    return "[" + ", ".join("[" + ", ".join(number_text(v) for v in r) + "]" for r in rows) + "]"


def dominant_form(poles: Sequence[complex]) -> tuple[float, float, float, float] | None:
    """(a, b, c, d) when the poles are a ± bj (b > 0), c and d (c, d real), as INTER 9–12
    hold them; otherwise None."""
    poles = [complex(p) for p in poles]
    if len(poles) != 4:
        return None
    upper = [p for p in poles if p.imag > 0]
    lower = [p for p in poles if p.imag < 0]
    real = [p.real for p in poles if p.imag == 0]
    if len(upper) != 1 or len(lower) != 1 or len(real) != 2:
        return None
    if lower[0] != upper[0].conjugate():
        return None
    return upper[0].real, upper[0].imag, real[0], real[1]


def menu_rows(model: Model, pole_set: int = 1) -> list[MenuRow]:
    """The INTER menu of ``model`` with its pole set ``pole_set`` (1-based)."""
    rows: list[MenuRow] = []
    if model.is_rotor:
        r = model.rotor
        for num, field, label, unit in INTER_PARAMETERS:
            v = getattr(r, field)
            u = r.angle_unit if field == "attitude_angle" else unit
            rows.append(MenuRow(str(num), label, u, number_text(v), "number", field,
                                number_text(v)))
    else:
        names = (("A", "DYNAMIC MATRIX"), ("B", "INPUT MATRIX"), ("C", "OUTPUT MATRIX"))
        for key, label in names:
            value = getattr(model, key)
            if value is None:
                continue
            shape = f"{len(value)}×{len(value[0])}"
            rows.append(MenuRow(key, f"{label} ({shape})", "", _matrix_text(value), "matrix",
                                key, _matrix_text(value)))
    poles = model.pole_sets[pole_set - 1]
    form = dominant_form(poles)
    if form is not None:
        kinds = ("pole_real", "pole_imag", "pole3", "pole4")
        for (num, label), kind, v in zip(POLE_LABELS, kinds, form):
            rows.append(MenuRow(str(num), label, POLE_UNIT, number_text(v), kind, "pole_sets",
                                number_text(v)))
    else:
        rows.append(MenuRow("9-12", f"DESIRED POLES ({len(poles)}, as a list)", POLE_UNIT,
                            pole_text(poles), "poles", "pole_sets", pole_text(poles)))
    for num, label, field in SWITCH_LABELS:
        on = bool(getattr(model, field))
        rows.append(MenuRow(str(num), label, "", "yes" if on else "no",
                            "plotter" if num == 15 else "switch", field, ""))
    return rows


def _number(model: Model, field: str, text: str) -> float:
    try:
        v = float(text.strip())
    except ValueError:
        raise ModelError(f"expected a number, got {text.strip()!r}", model=model.name,
                         field=field) from None
    if not math.isfinite(v):
        raise ModelError(f"must be finite, got {text.strip()!r}", model=model.name, field=field)
    return v


def _parse_pole_list(text: str) -> list[Any]:
    """ "-1+0.5j, -1-0.5j, -1.25" → ["-1+0.5j", "-1-0.5j", -1.25] (the engine parses them)."""
    body = text.strip()
    if body.startswith("[") and body.endswith("]"):
        body = body[1:-1]
    out: list[Any] = []
    for token in body.replace(";", ",").split(","):
        token = token.strip().strip("\"'")
        if not token:
            continue
        try:
            out.append(float(token))
        except ValueError:
            out.append(token)
    return out


def _with_pole_set(model: Model, pole_set: int, poles: Sequence[Any]) -> Model:
    sets: list[list[Any]] = [[format_pole(p) for p in s] for s in model.pole_sets]
    sets[pole_set - 1] = list(poles)
    return model.with_values(pole_sets=sets)


def apply_edit(model: Model, pole_set: int, row: MenuRow, text: str) -> Model:
    """The model with ``row`` set to what the user typed, validated as a file would be.

    Raises :class:`ModelError` (one line: model, field, reason); ``model`` is unchanged.
    """
    if row.kind == "number":
        try:
            value: Any = float(text.strip())
        except ValueError:
            value = text.strip()      # the engine says what is wrong with it
        return model.with_values(**{row.field: value})
    if row.kind == "matrix":
        try:
            value = tomllib.loads("value = " + text.strip())["value"]
        except tomllib.TOMLDecodeError:
            raise ModelError(f"expected a matrix as a list of rows like [[0, 1], [-2, -3]], "
                             f"got {text.strip()!r}", model=model.name, field=row.field) \
                from None
        return model.with_values(**{row.field: value})
    if row.kind == "poles":
        return _with_pole_set(model, pole_set, _parse_pole_list(text))
    if row.kind in ("pole_real", "pole_imag", "pole3", "pole4"):
        form = dominant_form(model.pole_sets[pole_set - 1])
        if form is None:  # the row is stale: the set changed form under it
            raise ModelError("the pole set is no longer of the form a ± bj, c, d",
                             model=model.name, field="poles")
        a, b, c, d = form
        label = {"pole_real": "9 (real part a)", "pole_imag": "10 (imaginary part b)",
                 "pole3": "11 (third pole c)", "pole4": "12 (fourth pole d)"}[row.kind]
        v = _number(model, f"poles {label}", text)
        if row.kind == "pole_real":
            a = v
        elif row.kind == "pole_imag":
            if v < 0:
                raise ModelError(f"give it with the + sign (the pair is a ± bj), got "
                                 f"{text.strip()}", model=model.name, field=f"poles {label}")
            b = v
        elif row.kind == "pole3":
            c = v
        else:
            d = v
        pair = [format_pole(complex(a, b)), format_pole(complex(a, -b))]
        return _with_pole_set(model, pole_set, pair + [c, d])
    if row.is_toggle:
        return toggle(model, row)
    raise ValueError(f"row {row.key} cannot be edited")


def toggle(model: Model, row: MenuRow) -> Model:
    """Switch 13, 14 or 15 flipped."""
    return model.with_values(**{row.field: not getattr(model, row.field)})
