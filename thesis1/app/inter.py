"""THESIS1's INTER menu as data: the rows the app lists, and what an edit of a row means.

Subroutine INTER (Appendix III) asks for fifteen numbers: 1–8 the bearing, 9–12 the desired poles
a ± bj, c, d, 13–15 the output switches, then lists them and asks "DO YOU WANT TO CHANGE ANY
VARIABLE ?".  :func:`menu_rows` gives that listing for any model, followed by what THESIS1 fixed
in its code and a models file may set: the placement method, DEIG's desired form and the RUN1 /
RUN2 settings (dt, steps, x0, reference).  :func:`apply_edit` turns what the user typed into a
new model through :meth:`~thesis1.model.Model.with_values`, which validates it exactly as a
models file is validated (a bad value raises :class:`~thesis1.model.ModelError` and the old
model stays as it was).

The labels keep the Fortran's wording and spelling ("IMAGINER PART …"); each row also carries
shorter labels made of whole words, for a narrow menu.  Where THESIS1's four pole entries cannot
hold a pole set (not of the form a ± bj, c, d), rows 9–12 become one row holding the whole list;
any of rows 9–12 also takes a whole list.  A general (A, B) model lists its matrices in place of
rows 1–8.

Plain module: no Textual import.
"""

from __future__ import annotations

import enum
import math
import tomllib
from dataclasses import dataclass
from typing import Any, Callable, Sequence

from ..choices import STATES
from ..model import DESIRED_FORMS, INTER_PARAMETERS, METHODS, Model, ModelError, format_pole
from ..numbers import display_text, exact_pole_text, exact_text

__all__ = ["MenuRow", "RowKind", "menu_rows", "dominant_form", "apply_edit", "toggle",
           "keep_index", "change_text", "typed_values", "MAX_NESTING", "nesting", "KEY_ROWS",
           "KeyRow", "POLE_LABELS",
           "SWITCH_LABELS", "POLE_KINDS"]

#: INTER 9–12, as THESIS1 printed them (its own spelling; "(+)" for "IN (+) SIGN"), with
#: shorter labels of whole words for a narrow menu.
POLE_LABELS = (
    (9, "REAL PART OF DESIRED DOMINANT POLES", ("REAL PART OF DOMINANT POLES", "REAL PART")),
    (10, "IMAGINER PART OF DOMINANT POLES (+)", ("IMAGINARY PART (+)", "IMAG PART (+)", "IMAG PART")),
    (11, "THIRD REAL DESIRED POLE", ("THIRD POLE",)),
    (12, "FOURTH REAL DESIRED POLE", ("FOURTH POLE",)),
)
#: INTER 13–15 and the model fields they set.
SWITCH_LABELS = (
    (13, "NUMERICAL OUTPUT", "numerical_output"),
    (14, "GRAPHICAL OUTPUT", "graphical_output"),
    (15, "PLOTTER OUTPUT", "plotter_output"),
)
_SWITCH_SHORT = {13: ("NUMERICAL",), 14: ("GRAPHICAL",), 15: ("PLOTTER",)}
#: INTER 1–8: shorter labels (whole words) of the Fortran's prompts, longest first.
_ROTOR_SHORT = {
    "land_length": ("LAND LENGTH",),
    "radius": ("JOURNAL RADIUS", "RADIUS"),
    "clearance": ("CLEARANCE, HOUSING–JOURNAL", "CLEARANCE"),
    "attitude_angle": ("ATTITUDE ANGLE", "ATTITUDE"),
    "eccentricity": ("ECCENTRICITY RATIO", "ECCENTRICITY"),
    "spring_stiffness": ("RETAINER SPRING STIFFNESS", "SPRING STIFFNESS", "STIFFNESS"),
    "mass": ("MASS PER LAND", "MASS"),
    "viscosity": ("VISCOSITY",),
}
POLE_UNIT = "1/s"


class RowKind(enum.StrEnum):
    """How a menu row is edited (a ``str``: ``RowKind.POLES == "poles"``)."""

    NUMBER = "number"            #: INTER 1–8, one number
    POLE_REAL = "pole_real"      #: INTER 9, a of a ± bj
    POLE_IMAG = "pole_imag"      #: INTER 10, b of a ± bj
    POLE3 = "pole3"              #: INTER 11, c
    POLE4 = "pole4"              #: INTER 12, d
    POLES = "poles"              #: INTER 9–12 as one list
    MATRIX = "matrix"            #: A, B, C of a general system
    SWITCH = "switch"            #: INTER 13, 14
    PLOTTER = "plotter"          #: INTER 15
    CHOICE = "choice"            #: the method, the desired form
    RUN = "run"                  #: a RUN1/RUN2 setting
    KEY = "key"                  #: a models-file key of KEY_ROWS (C, the observer …)
    SPECS = "specs"              #: INTER 9–12 given as specifications


#: The row kinds that edit the desired poles (INTER 9–12).
POLE_KINDS = (RowKind.POLE_REAL, RowKind.POLE_IMAG, RowKind.POLE3, RowKind.POLE4, RowKind.POLES,
              RowKind.SPECS)
#: Rows 9–12 when the set is a ± bj, c, d.
_FORM_KINDS = POLE_KINDS[:4]
_RUN_FIELDS = (
    ("dt", "TIME STEP dt", ("STEP dt",), "s"),
    ("steps", "NUMBER OF STEPS", ("STEPS",), ""),
    ("x0", "INITIAL STATE x0", ("x0",), ""),
    ("reference", "REFERENCE STEP r OF THE OUTPUTS", ("REFERENCE r",), ""),
)


@dataclass(frozen=True)
class MenuRow:
    """One line of the INTER menu.

    ``key`` is what the menu numbers it ("3", "9-12", "A"; "" for the rows beyond INTER's
    fifteen); ``kind`` (a :class:`RowKind`) says how it is edited: NUMBER (INTER 1–8),
    POLE_REAL, POLE_IMAG, POLE3, POLE4 (9–12 of a ± bj, c, d), POLES (9–12 as one list), MATRIX
    (A, B, C of a general system), SWITCH (13, 14), PLOTTER (15), CHOICE (the method, the
    desired form) and RUN (a RUN1/RUN2 setting; ``field`` is "run1.dt" and so on).
    ``edit_text`` is what the edit line starts with: the value in exact text
    (:func:`thesis1.numbers.exact_text`, it reads back as the same double).  ``short`` holds
    shorter labels (whole words, longest first); ``default`` says the value is THESIS1's, not
    written in the file; ``choices`` lists what a CHOICE row takes; ``hint`` is a line for the
    detail under the menu.
    """

    key: str
    label: str
    unit: str
    value: str
    kind: RowKind
    field: str
    edit_text: str
    short: tuple[str, ...] = ()
    default: bool = False
    choices: tuple[str, ...] = ()
    hint: str = ""

    @property
    def number(self) -> int | None:
        """The INTER number a user types to pick the row (9 for "9-12"), or None."""
        head = self.key.split("-")[0]
        return int(head) if head.isdigit() else None

    @property
    def is_toggle(self) -> bool:
        return self.kind in (RowKind.SWITCH, RowKind.PLOTTER)

    @property
    def is_pole(self) -> bool:
        return self.kind in POLE_KINDS

    @property
    def beyond_inter(self) -> bool:
        """A row THESIS1's INTER did not ask for (method, desired form, RUN settings)."""
        return self.kind in (RowKind.CHOICE, RowKind.RUN, RowKind.KEY)

    @property
    def labels(self) -> tuple[str, ...]:
        """The label, then the shorter ones."""
        return (self.label,) + self.short

    @property
    def shown_unit(self) -> str:
        """The unit as the menu shows it: nothing for a ratio (a "-" reads like a minus)."""
        return "" if self.unit == "-" else self.unit


def _vector_text(v: Sequence[float]) -> str:
    return ", ".join(exact_text(x) for x in v)


def _matrix_text(rows: Sequence[Sequence[float]]) -> str:
    return "[" + ", ".join("[" + ", ".join(exact_text(v) for v in r) + "]" for r in rows) + "]"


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


def _run_rows(model: Model) -> list[MenuRow]:
    """RUN1 and RUN2: dt, steps, x0 (and RUN2's reference when the model has C).  A value the
    file does not set shows THESIS1's default for this model (the System's RUN plan)."""
    rows = []
    system = getattr(model, "system", None)
    for stage in ("run1", "run2"):
        settings = getattr(model, stage)
        plan = getattr(system, stage, None)
        for key, label, short, unit in _RUN_FIELDS:
            if key == "reference" and (stage == "run1" or model.C is None):
                continue
            value = getattr(settings, key)
            default = value is None
            if default and key != "reference" and plan is not None:
                value = getattr(plan, key)
            if value is None:
                text = "none" if key == "reference" else "default"
                edit = ""
            elif key in ("x0", "reference"):
                text = edit = _vector_text(value) if not default else \
                    ", ".join(display_text(x) for x in value)
            elif key == "steps":
                text = edit = str(int(value))
            else:
                text = edit = exact_text(value)
            if default:
                edit = ""
            name = stage.upper()
            hint = ("THESIS1's default; type a value to set it" if default and key != "reference"
                    else "an empty value restores THESIS1's default" if key != "reference"
                    else "an empty value removes the reference step")
            if key == "x0":
                hint = f"{model.n} numbers (" + ", ".join(
                    s + (f" {u}" if u else "")
                    for s, u in zip(getattr(system, "state_labels", ()),
                                    getattr(system, "state_units", ()))) + "); " + hint
            rows.append(MenuRow("", f"{name} {label}", unit, text, RowKind.RUN, f"{stage}.{key}",
                                edit, short=tuple(f"{name} {s}" for s in short),
                                default=default, hint=hint))
    return rows


def _specs_text(specs: Any) -> str:
    return ", ".join(f"{k} = {exact_text(v)}" for k, v in specs.as_dict().items())


def _matrix_or_none(model: Model, field: str, text: str) -> dict[str, Any]:
    body = text.strip()
    if not body or body.lower() == "none":
        return {field: None}
    try:
        value = tomllib.loads("value = " + body)["value"]
    except tomllib.TOMLDecodeError:
        raise ModelError(f"expected a matrix as a list of rows like [[1, 0, 0, 0]], got "
                         f"{body!r}", model=model.name, field=field) from None
    return {field: value}


def _poles_or_none(model: Model, field: str, text: str) -> dict[str, Any]:
    body = text.strip()
    if not body or body.lower() == "none":
        return {field: None}
    return {field: _parse_pole_list(body)}


def _speed_or_none(model: Model, field: str, text: str) -> dict[str, Any]:
    body = text.strip()
    if not body or body.lower() == "none":
        return {"observer": None}
    return {"observer": {"speed": _number(model, "observer.speed", body)}}


def _toml_or_none(model: Model, field: str, text: str) -> dict[str, Any]:
    """What was typed as a TOML value (``{ from = 1, to = 1e4, points = 400 }``, ``1e-5``, a
    bare word for a choice); empty or "none" removes the key.  The engine validates it."""
    body = text.strip()
    if not body or body.lower() == "none":
        return {field: None}
    return {field: _inline_value(model, field, body)}


def _inline_value(model: Model, field: str, body: str) -> Any:
    try:
        return tomllib.loads("value = " + body)["value"]
    except tomllib.TOMLDecodeError:
        if body.replace("_", "").isalnum():
            return body                       # a bare word: the engine checks the choice
        raise ModelError(f"expected a TOML value like {_EXAMPLES.get(field, '1.0')}, got "
                         f"{body!r}", model=model.name, field=field) from None


def _inline_text(body: str) -> str:
    """What was typed, as TOML text: as typed when TOML reads it, else a quoted string."""
    try:
        tomllib.loads("value = " + body)
        return body
    except tomllib.TOMLDecodeError:
        return '"' + body.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _grid_text(grid: Any) -> str:
    return (f"{{ from = {exact_text(grid.start)}, to = {exact_text(grid.stop)}, "
            f"points = {int(grid.points)} }}")


def _unbalance_text(m: Model) -> str | None:
    u = m.unbalance
    if u is None:
        return None
    speeds = "" if u.speeds is None else f", speeds = {_grid_text(u.speeds)}"
    return f"{{ mass_eccentricity = {exact_text(u.mass_eccentricity)}{speeds} }}"


_EXAMPLES = {
    "states": '"nondimensional"',
    "reference_frequency": "141.4",
    "freq": "{ from = 1, to = 1e4, points = 400 }",
    "unbalance": "{ mass_eccentricity = 1e-5 }",
}


@dataclass(frozen=True)
class KeyRow:
    """A menu row beyond INTER that sets one model key: how it is labelled, when a model has
    it, its value as text (None: not set), and what typing ``text`` on it means (the keys
    :meth:`Model.with_values` is given; an empty value removes the key).  A new key is one
    entry of :data:`KEY_ROWS`."""

    field: str
    label: str
    short: tuple[str, ...]
    unit: str
    applies: Callable[[Model], bool]
    text: Callable[[Model], str | None]
    parse: Callable[[Model, str, str], dict[str, Any]]
    hint: str
    #: What the menu shows when the key is not set (its default).
    unset: str = "none"


#: The keys a models file may set that INTER did not ask for and no other row edits.
KEY_ROWS: tuple[KeyRow, ...] = (
    KeyRow("C", "OUTPUT MATRIX C", ("OUTPUT C", "C"), "",
           lambda m: m.is_rotor or m.C is None,
           lambda m: None if m.C is None else _matrix_text(m.C), _matrix_or_none,
           "rows of y = C x, e.g. [[1, 0, 0, 0], [0, 0, 1, 0]]; empty: no C"),
    KeyRow("observer_poles", "OBSERVER POLES", ("OBSERVER POLES", "OBSERVER"), "1/s",
           lambda m: m.C is not None and m.observer_speed is None,
           lambda m: None if m.observer_poles is None else exact_pole_text(m.observer_poles),
           _poles_or_none, "n poles of the estimator (needs C); empty: no observer"),
    KeyRow("observer", "OBSERVER SPEED (× CONTROLLER POLES)", ("OBSERVER SPEED", "OBS SPEED"),
           "", lambda m: m.C is not None and m.observer_poles is None,
           lambda m: None if m.observer_speed is None else exact_text(m.observer_speed),
           _speed_or_none, "observer poles = controller poles × speed; empty: no observer"),
    KeyRow("states", "STATES OF THE STAGES", ("STATES",), "", lambda m: m.is_rotor,
           lambda m: None if m.rotor.states == STATES[0] else m.rotor.states, _toml_or_none,
           " | ".join(STATES) + " (eq. 3.14's x/c, ẋ/(cω) …); empty: physical",
           unset=STATES[0]),
    KeyRow("reference_frequency", "REFERENCE FREQUENCY ω OF THE STATES", ("REFERENCE ω",
           "ω REF"), "rad/s", lambda m: m.is_rotor,
           lambda m: None if m.rotor.reference_frequency is None
           else exact_text(m.rotor.reference_frequency), _toml_or_none,
           "ω of the non-dimensional states (eq. 3.13); empty: √(k_s/M)", unset="√(k_s/M)"),
    KeyRow("freq", "FREQ GRID OF ω", ("FREQ GRID", "FREQ"), "rad/s", lambda m: True,
           lambda m: None if m.freq is None else _grid_text(m.freq), _toml_or_none,
           "{ from = 1, to = 1e4, points = 400 } (log grid); empty: FREQ's default",
           unset="default"),
    KeyRow("unbalance", "MASS UNBALANCE m·e", ("UNBALANCE",), "kg·m", lambda m: m.is_rotor,
           _unbalance_text, _toml_or_none,
           "{ mass_eccentricity = 1e-5, speeds = { from, to, points } }; empty: none"),
)
KEY_ROW = {r.field: r for r in KEY_ROWS}


def _key_rows(model: Model) -> list[MenuRow]:
    rows = []
    for k in KEY_ROWS:
        if not k.applies(model):
            continue
        value = k.text(model)
        rows.append(MenuRow("", k.label, k.unit, k.unset if value is None else value, "key",
                            k.field, value or "", short=k.short, default=value is None,
                            hint=k.hint))
    return rows


def _beyond_inter(model: Model) -> list[MenuRow]:
    """What THESIS1 fixed in its code: the placement method, DEIG's desired form, RUN1/RUN2."""
    rows = [MenuRow("", "PLACEMENT METHOD", "", model.method, RowKind.CHOICE, "method",
                    model.method, short=("METHOD",), default=model.method == METHODS[0],
                    choices=METHODS, hint=" | ".join(METHODS))]
    form = getattr(model, "desired_form", None)
    if form is not None:
        rows.append(MenuRow("", "DESIRED FORM OF DEIG", "", form, RowKind.CHOICE, "desired_form",
                            form, short=("DESIRED FORM", "FORM"), default=form == DESIRED_FORMS[0],
                            choices=DESIRED_FORMS,
                            hint="companion: one block (THESIS1) | blocks: one per input"))
    return rows + _key_rows(model) + _run_rows(model)


def menu_rows(model: Model, pole_set: int = 1) -> list[MenuRow]:
    """The INTER menu of ``model`` with its pole set ``pole_set`` (1-based): INTER 1–15, then
    the method, the desired form and the RUN1/RUN2 settings."""
    rows: list[MenuRow] = []
    if model.is_rotor:
        r = model.rotor
        for num, field, label, unit in INTER_PARAMETERS:
            v = getattr(r, field)
            u = r.angle_unit if field == "attitude_angle" else unit
            rows.append(MenuRow(str(num), label, u, exact_text(v), RowKind.NUMBER, field,
                                exact_text(v), short=_ROTOR_SHORT.get(field, ())))
    else:
        names = (("A", "DYNAMIC MATRIX", "DYNAMIC"), ("B", "INPUT MATRIX", "INPUT"),
                 ("C", "OUTPUT MATRIX", "OUTPUT"))
        for key, label, short in names:
            value = getattr(model, key)
            if value is None:
                continue
            shape = f"{len(value)}×{len(value[0])}"
            rows.append(MenuRow(key, f"{label} ({shape})", "", _matrix_text(value), RowKind.MATRIX,
                                key, _matrix_text(value), short=(f"{short} ({shape})", short),
                                hint="a list of rows like [[0, 1], [-2, -3]]"))
    poles = model.pole_sets[pole_set - 1]
    form = dominant_form(poles)
    hint = 'or the whole list: "-2, -2, -2, -2", "-1+0.5j, -1-0.5j, -1.25, -1.5"'
    if model.specs is not None:
        text = _specs_text(model.specs)
        rows.append(MenuRow("9-12", "DESIRED POLES FROM SPECIFICATIONS", "", text, "specs",
                            "specs", text, short=("SPECIFICATIONS", "SPECS"),
                            hint=f"give the poles {exact_pole_text(poles)}; type specifications "
                                 f"(overshoot, settling_time, zeta, wn, rise_time, far) or a "
                                 f"pole list"))
    elif form is not None:
        kinds = ("pole_real", "pole_imag", "pole3", "pole4")
        for (num, label, short), kind, v in zip(POLE_LABELS, kinds, form):
            rows.append(MenuRow(str(num), label, POLE_UNIT, exact_text(v), kind, "pole_sets",
                                exact_text(v), short=short, hint=hint))
    else:
        rows.append(MenuRow("9-12", f"DESIRED POLES ({len(poles)}, as a list)", POLE_UNIT,
                            exact_pole_text(poles), RowKind.POLES, "pole_sets",
                            exact_pole_text(poles), short=(f"POLES ({len(poles)})", "POLES"),
                            hint="the whole list, complex poles with their conjugates"))
    for num, label, field in SWITCH_LABELS:
        on = bool(getattr(model, field))
        rows.append(MenuRow(str(num), label, "", "yes" if on else "no",
                            RowKind.PLOTTER if num == 15 else RowKind.SWITCH, field, "",
                            short=_SWITCH_SHORT[num]))
    return rows + _beyond_inter(model)


def change_text(before: Model, after: Model, pole_set: int = 1) -> str:
    """What changed between two versions of a model, as a notice says it: the menu rows whose
    values differ, ``3 CLEARANCE 0.0009 → 0.0004 m``.  A THESIS1 default that follows from
    another value (x0 from the clearance) is not a change of its own; rows 9–12 that changed
    shape (four rows ↔ one list) are named as pole lists."""
    sets = [min(pole_set, len(m.pole_sets)) for m in (before, after)]
    old_rows, new_rows = menu_rows(before, sets[0]), menu_rows(after, sets[1])
    old_by = {(r.key, r.field, r.kind): r for r in old_rows}
    parts = []
    for row in new_rows:
        was = old_by.get((row.key, row.field, row.kind))
        if was is None or (row.default and was.default) or was.value == row.value:
            continue
        label = next((lab for lab in row.labels if len(lab) <= 24), row.labels[-1])
        head = f"{row.key} {label}" if row.key else label
        parts.append(f"{head} {was.value} → {row.value} {row.shown_unit}".rstrip())
    shapes = [[(r.key, r.kind) for r in rows if r.is_pole] for rows in (old_rows, new_rows)]
    if shapes[0] != shapes[1]:
        parts.insert(0, f"9-12 POLES {exact_pole_text(before.pole_sets[sets[0] - 1])} → "
                        f"{exact_pole_text(after.pole_sets[sets[1] - 1])} {POLE_UNIT}")
    if not parts:
        return f"model {after.name} as it was"
    more = f" and {len(parts) - 3} more" if len(parts) > 3 else ""
    return "; ".join(parts[:3]) + more


def keep_index(old: Sequence[MenuRow], index: int | None, new: Sequence[MenuRow]) -> int:
    """Where the highlight goes when the rows change from ``old`` to ``new``.

    The same row (by key and field) when it is still there; a pole row stays on the poles
    when 9–12 change shape (four rows ↔ one list); otherwise the same position.
    """
    if not new:
        return 0
    if index is None or not 0 <= index < len(old):
        return min(index or 0, len(new) - 1)
    row = old[index]
    for i, r in enumerate(new):
        if r.key == row.key and r.field == row.field and r.kind == row.kind:
            return i
    if row.is_pole:
        poles = [i for i, r in enumerate(new) if r.is_pole]
        if poles:
            offset = int(row.key) - 9 if row.key.isdigit() else 0
            return poles[min(offset, len(poles) - 1)]
    for i, r in enumerate(new):
        if r.key == row.key and r.field == row.field:
            return i
    return min(index, len(new) - 1)


def _number(model: Model, field: str, text: str) -> float:
    try:
        v = float(text.strip())
    except ValueError:
        raise ModelError(f"expected a number, got {text.strip()!r}", model=model.name,
                         field=field) from None
    if not math.isfinite(v):
        raise ModelError(f"must be finite, got {text.strip()!r}", model=model.name, field=field)
    return v


def _tokens(text: str) -> list[str]:
    body = text.strip()
    if body.startswith("[") and body.endswith("]"):
        body = body[1:-1]
    parts = body.replace(";", ",").split(",")
    if len(parts) == 1:
        parts = body.split()
    return [t.strip().strip("\"'") for t in parts if t.strip().strip("\"'")]


def _parse_pole_list(text: str) -> list[Any]:
    """ "-1+0.5j, -1-0.5j, -1.25" → ["-1+0.5j", "-1-0.5j", -1.25]: a number where a token is
    one, else the token as typed (the engine parses it or says what is wrong with it)."""
    out: list[Any] = []
    for token in _tokens(text):
        try:
            out.append(float(token))
        except ValueError:
            out.append(token)
    return out


def _is_specs(text: str) -> bool:
    """Whether what was typed on a pole row is a set of specifications, not poles."""
    body = text.strip().lstrip("{").strip()
    return "=" in body and body[:1].isalpha()       # key = value: the engine names a bad key


def _parse_specs(model: Model, text: str) -> dict[str, Any]:
    """ "overshoot = 0.1, settling_time = 4" (or TOML's inline-table form) → a specs table; the
    engine validates the keys and values as it does a file's."""
    body = text.strip()
    if not body.startswith("{"):
        body = "{" + body + "}"
    try:
        table = tomllib.loads("specs = " + body.replace(";", ","))["specs"]
    except tomllib.TOMLDecodeError:
        raise ModelError(f"expected specifications like overshoot = 0.1, settling_time = 4, got "
                         f"{text.strip()!r}", model=model.name, field="specs") from None
    return dict(table)


def _is_pole_list(text: str) -> bool:
    """Whether what was typed on one of rows 9–12 is a whole pole list, not one number."""
    body = text.strip()
    try:
        float(body)
        return False
    except ValueError:
        pass
    return any(c in body for c in ",;[]j") or len(body.split()) > 1


def _with_pole_set(model: Model, pole_set: int, poles: Sequence[Any]) -> Model:
    sets: list[list[Any]] = [[format_pole(p) for p in s] for s in model.pole_sets]
    sets[pole_set - 1] = list(poles)
    if len(sets) == 1:
        return model.with_values(poles=sets[0])
    return model.with_values(pole_sets=sets)


def _vector(text: str) -> list[Any] | None:
    return _parse_pole_list(text) or None


def _run_value(key: str, text: str) -> Any:
    body = text.strip()
    if not body:
        return None
    if key in ("x0", "reference"):
        return _vector(body)
    if key == "steps":
        try:
            return int(body)
        except ValueError:
            pass
    try:
        return float(body)
    except ValueError:
        return body


def _with_run_setting(model: Model, field: str, text: str) -> Model:
    stage, key = field.split(".")
    table = dict(model.to_dict().get(stage) or {})
    value = _run_value(key, text)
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
    if row.kind in ("number", "matrix") and body:
        return {row.field: body}
    if row.kind == "key" and body:
        if row.field == "C":
            return {"C": body}
        if row.field == "observer_poles":
            return {"observer_poles": "[" + ", ".join(_token_literal(t)
                                                      for t in _tokens(text)) + "]"}
        if row.field == "observer":
            return {"observer": f"{{ speed = {_token_literal(body)} }}"}
        if KEY_ROW[row.field].parse is _toml_or_none and body.lower() != "none":
            return {row.field: _inline_text(body)}
        return {}
    if not (row.kind == "poles" or row.is_pole) or new.specs is not None:
        return {}
    if row.kind in ("poles", "specs") or _is_pole_list(text):
        edited = [_token_literal(t) for t in _tokens(text)]
    else:
        form = dominant_form(model.pole_sets[pole_set - 1])
        index = {"pole3": 0, "pole4": 1}.get(row.kind)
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
    if row.kind == "key":
        return model.with_values(**KEY_ROW[row.field].parse(model, row.field, text))
    if (row.kind == "poles" or row.is_pole) and _is_specs(text):
        return model.with_values(specs=_parse_specs(model, text), poles=None, pole_sets=None)
    if row.kind in ("poles", "specs") or (row.is_pole and _is_pole_list(text)):
        if row.kind == "specs" and model.specs is not None:
            return model.with_values(poles=_parse_pole_list(text))
        return _with_pole_set(model, pole_set, _parse_pole_list(text))
    if row.kind in _FORM_KINDS:
        form = dominant_form(model.pole_sets[pole_set - 1])
        if form is None:  # the row is stale: the set changed form under it
            raise ModelError("the pole set is no longer of the form a ± bj, c, d",
                             model=model.name, field="poles")
        a, b, c, d = form
        label = {RowKind.POLE_REAL: "9 (real part a)", RowKind.POLE_IMAG: "10 (imaginary part b)",
                 RowKind.POLE3: "11 (third pole c)", RowKind.POLE4: "12 (fourth pole d)"}[row.kind]
        v = _number(model, f"poles {label}", text)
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
    if row.kind == "choice":
        return model.with_values(**{row.field: text.strip()})
    if row.kind == RowKind.RUN:
        return _with_run_setting(model, row.field, text)
    if row.is_toggle:
        return toggle(model, row)
    raise ValueError(f"row {row.key} cannot be edited")


def toggle(model: Model, row: MenuRow) -> Model:
    """Switch 13, 14 or 15 flipped."""
    return model.with_values(**{row.field: not getattr(model, row.field)})
