"""The INTER menu as data: the rows the app lists for a model, and what changed between two
versions of it as the menu names it.

Subroutine INTER (Appendix III) asks for fifteen numbers: 1–8 the bearing, 9–12 the desired poles
a ± bj, c, d, 13–15 the output switches, then lists them and asks "DO YOU WANT TO CHANGE ANY
VARIABLE ?".  :func:`menu_rows` gives that listing for any model, followed by what THESIS1 fixed
in its code and a models file may set: the placement method, DEIG's desired form and the RUN1 /
RUN2 settings (dt, steps, x0, reference), C, the observer, FREQ's grid.  What an edit of a row
means is :mod:`thesis1.app.edits`'.

The labels keep the Fortran's wording and spelling ("IMAGINER PART …"); each row also carries
shorter labels made of whole words, for a narrow menu.  Where THESIS1's four pole entries cannot
hold a pole set (not of the form a ± bj, c, d), rows 9–12 become one row holding the whole list;
any of rows 9–12 also takes a whole list.  A general (A, B) model lists its matrices in place of
rows 1–8.

Plain module: no Textual import.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any, Callable, Sequence

from ..choices import STATES
from ..model import DESIRED_FORMS, INTER_PARAMETERS, METHODS, Model
from ..numbers import display_text, exact_pole_text, exact_text
from ..run_defaults import run_defaults, state_names
from .edit_parse import matrix_or_none, poles_or_none, speed_or_none, toml_or_none

__all__ = ["MenuRow", "RowKind", "menu_rows", "dominant_form", "keep_index", "change_text",
           "KEY_ROWS", "KEY_ROW", "KeyRow", "POLE_LABELS", "SWITCH_LABELS", "POLE_KINDS",
           "FORM_KINDS", "POLE_UNIT"]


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
FORM_KINDS = POLE_KINDS[:4]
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
    file does not set shows THESIS1's default for this model (the System's RUN plan, read from
    :mod:`thesis1.run_defaults`, whose values the System's are: the first frame shows them
    before numpy is loaded)."""
    rows = []
    plans = dict(zip(("run1", "run2"), run_defaults(model)))     # (dt, steps, x0)
    labels, units = state_names(model)
    for stage in ("run1", "run2"):
        settings = getattr(model, stage)
        plan = dict(zip(("dt", "steps", "x0"), plans[stage]))
        for key, label, short, unit in _RUN_FIELDS:
            if key == "reference" and (stage == "run1" or model.C is None):
                continue
            value = getattr(settings, key)
            default = value is None
            if default and key != "reference":
                value = plan[key]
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
                    for s, u in zip(labels, units)) + "); " + hint
            rows.append(MenuRow("", f"{name} {label}", unit, text, RowKind.RUN, f"{stage}.{key}",
                                edit, short=tuple(f"{name} {s}" for s in short),
                                default=default, hint=hint))
    return rows


def _specs_text(specs: Any) -> str:
    return ", ".join(f"{k} = {exact_text(v)}" for k, v in specs.as_dict().items())


def _grid_text(grid: Any) -> str:
    return (f"{{ from = {exact_text(grid.start)}, to = {exact_text(grid.stop)}, "
            f"points = {int(grid.points)} }}")


def _unbalance_text(m: Model) -> str | None:
    u = m.unbalance
    if u is None:
        return None
    speeds = "" if u.speeds is None else f", speeds = {_grid_text(u.speeds)}"
    return f"{{ mass_eccentricity = {exact_text(u.mass_eccentricity)}{speeds} }}"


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
           lambda m: None if m.C is None else _matrix_text(m.C), matrix_or_none,
           "rows of y = C x, e.g. [[1, 0, 0, 0], [0, 0, 1, 0]]; empty: no C"),
    KeyRow("observer_poles", "OBSERVER POLES", ("OBSERVER POLES", "OBSERVER"), "1/s",
           lambda m: m.C is not None and m.observer_speed is None,
           lambda m: None if m.observer_poles is None else exact_pole_text(m.observer_poles),
           poles_or_none, "n poles of the estimator (needs C); empty: no observer"),
    KeyRow("observer", "OBSERVER SPEED (× CONTROLLER POLES)", ("OBSERVER SPEED", "OBS SPEED"),
           "", lambda m: m.C is not None and m.observer_poles is None,
           lambda m: None if m.observer_speed is None else exact_text(m.observer_speed),
           speed_or_none, "observer poles = controller poles × speed; empty: no observer"),
    KeyRow("states", "STATES OF THE STAGES", ("STATES",), "", lambda m: m.is_rotor,
           lambda m: None if m.rotor.states == STATES[0] else m.rotor.states, toml_or_none,
           " | ".join(STATES) + " (eq. 3.14's x/c, ẋ/(cω) …); empty: physical",
           unset=STATES[0]),
    KeyRow("reference_frequency", "REFERENCE FREQUENCY ω OF THE STATES", ("REFERENCE ω",
           "ω REF"), "rad/s", lambda m: m.is_rotor,
           lambda m: None if m.rotor.reference_frequency is None
           else exact_text(m.rotor.reference_frequency), toml_or_none,
           "ω of the non-dimensional states (eq. 3.13); empty: √(k_s/M)", unset="√(k_s/M)"),
    KeyRow("freq", "FREQ GRID OF ω", ("FREQ GRID", "FREQ"), "rad/s", lambda m: True,
           lambda m: None if m.freq is None else _grid_text(m.freq), toml_or_none,
           "{ from = 1, to = 1e4, points = 400 } (log grid); empty: FREQ's default",
           unset="default"),
    KeyRow("unbalance", "MASS UNBALANCE m·e", ("UNBALANCE",), "kg·m", lambda m: m.is_rotor,
           _unbalance_text, toml_or_none,
           "{ mass_eccentricity = 1e-5, speeds = { from, to, points } }; empty: none"),
)
KEY_ROW = {r.field: r for r in KEY_ROWS}


def _key_rows(model: Model) -> list[MenuRow]:
    rows = []
    for k in KEY_ROWS:
        if not k.applies(model):
            continue
        value = k.text(model)
        rows.append(MenuRow("", k.label, k.unit, k.unset if value is None else value,
                            RowKind.KEY,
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
        rows.append(MenuRow("9-12", "DESIRED POLES FROM SPECIFICATIONS", "", text,
                            RowKind.SPECS,
                            "specs", text, short=("SPECIFICATIONS", "SPECS"),
                            hint=f"give the poles {exact_pole_text(poles)}; type specifications "
                                 f"(overshoot, settling_time, zeta, wn, rise_time, far) or a "
                                 f"pole list"))
    elif form is not None:
        kinds = FORM_KINDS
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
