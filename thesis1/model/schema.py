"""The model schema: every key of a ``[[model]]`` table, declared once.

Each key is a :class:`Field`: its TOML name, what kind of value it takes, its default, its unit,
its number and label in THESIS1's INTER menu, its range.  Everything else is derived from the
table below — the validators' lists of allowed keys (:mod:`thesis1.model.validate`), ``Model.to_dict``,
the defaults the store leaves out of a file (:mod:`thesis1.model.store`) and the INTER menu's
parameters 1–8 (:data:`INTER_PARAMETERS`).  The named choices (:data:`METHODS`,
:data:`DESIRED_FORMS`, …) are :mod:`thesis1.choices`'s, the one place they are declared (the
engine below the model layer checks its arguments against them too).

The small value types of a model live here too: :class:`Rotor` (INTER 1–8), :class:`RunSettings`
(RUN1/RUN2), :class:`Specs` (desired poles given as time-domain specifications; the formulas,
with :func:`poles_from_specs`, are :mod:`thesis1.specs`'s), and the pole syntax
(:func:`parse_pole`, :func:`format_pole`).

Plain module: no numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping

from ..choices import (ANGLE_UNITS, CONVENTIONS, DESIRED_FORMS, DIRECT_OBJECTIVES, FILMS,
                       METHODS, SELECTIONS, STATES)
from ..numbers import exact_complex_text
from .errors import describe, shorten
from ..specs import damping_of_overshoot, poles_from_specs, rise_time_factor

__all__ = ["Field", "FIELDS", "FIELD", "INTER_PARAMETERS", "INTER_SWITCHES", "METHODS",
           "method_not_applicable",
           "DESIRED_FORMS", "STATES", "SELECTIONS", "FILMS", "ANGLE_UNITS", "CONVENTIONS",
           "DIRECT_OBJECTIVES", "DEFAULTS", "CHECKS", "MAGNITUDE_LIMIT", "Rotor", "RunSettings",
           "Specs", "poles_from_specs", "rise_time_factor", "parse_pole", "format_pole"]

#: The largest magnitude a number may have: beyond it, squares (norms) overflow a double.
MAGNITUDE_LIMIT = 1e150


@dataclass(frozen=True)
class Field:
    """One key of a ``[[model]]`` table (or of one of its inline tables).

    Attributes
    ----------
    key : the TOML key
    kind : "string", "number", "whole", "bool", "choice", "matrix", "vector", "poles",
        "pole_sets" or "table"
    group : "common" (any model), "rotor" (INTER 1–8 and their options) or "system" (A, B)
    default : what leaving the key out means (None: nothing, or required)
    unit : SI unit ("-" for a ratio, "" when not a physical quantity)
    inter : the parameter's number in THESIS1's INTER menu, if it has one
    label : INTER's own label (upper case, as the Fortran prints it) or a short description
    choices : the allowed strings of a "choice"
    check : the range a number must be in, a key of :data:`CHECKS`
    hint : appended to the range message (e.g. that an overshoot is a fraction)
    written : ``to_dict`` writes the key even when it holds its default (the INTER switches
        and the angle unit, which a reader of the file should see)
    keys : the sub-keys of a "table"
    attr : where the value lives: for a model key the Model attribute (for a table, the
        attribute holding it; "" = the Model itself), for a sub-key the holder's attribute
    """

    key: str
    kind: str
    group: str = "common"
    default: Any = None
    unit: str = ""
    inter: int | None = None
    label: str = ""
    choices: tuple[str, ...] = ()
    check: str | None = None
    hint: str = ""
    written: bool = False
    keys: tuple["Field", ...] = ()
    attr: str | None = None

    @property
    def attribute(self) -> str:
        """The attribute the value is kept in."""
        return self.key if self.attr is None else self.attr

    def sub(self, key: str) -> "Field":
        """The sub-key ``key`` of a table."""
        return next(f for f in self.keys if f.key == key)


#: The ranges a number may be restricted to: name → (test, message).  The message is completed
#: with the value as the file wrote it.
CHECKS: Mapping[str, tuple[Callable[[float], bool], str]] = {
    "positive": (lambda v: v > 0, "must be positive"),
    "nonnegative": (lambda v: v >= 0, "must not be negative"),
    "[0,1)": (lambda v: 0 <= v < 1, "must be in [0, 1)"),
    "(0,1)": (lambda v: 0 < v < 1, "must be in (0, 1)"),
    ">1": (lambda v: v > 1, "must be greater than 1"),
}

#: robust (scipy's Tits–Yang) is refused beyond this many poles: one iteration alone takes
#: 15 s at n = 64 and about two minutes at n = 128 (it cannot be interrupted mid-iteration).
ROBUST_MAX_STATES = 96


def method_not_applicable(method: str, m: int, poles) -> str | None:
    """Why a placement method cannot be run on a system with m inputs and these poles, or None.

    ackermann (eq. 2.22) needs a single input; robust (Tits–Yang, scipy.signal.place_poles)
    cannot place a pole more times than rank B = m, and is refused beyond
    :data:`ROBUST_MAX_STATES` poles.  Checked when a model is loaded (bad input,
    exit 2) and again by :func:`thesis1.placement.place`.
    """
    if method == "ackermann" and m > 1:
        return (f"single input only (B has m = {m} columns); use method 'direct' "
                f"(K = q p, §2.3.4) for m > 1")
    if method == "robust":
        poles = [complex(p) for p in poles]
        if len(poles) > ROBUST_MAX_STATES:
            return (f"{len(poles)} poles: one Tits–Yang iteration takes minutes beyond "
                    f"{ROBUST_MAX_STATES} states; use method 'luenberger' with "
                    f"desired_form = \"blocks\"")

        def times(p: complex) -> int:
            return sum(1 for q in poles if abs(q - p) <= 1e-9 * max(1.0, abs(p)))

        worst = max((times(p) for p in poles), default=0)
        if worst > m:
            p = next(p for p in poles if times(p) == worst)
            return (f"a pole repeated more times than rank B = {m} cannot be placed "
                    f"({exact_complex_text(p)} is asked "
                    f"{worst} times); use method 'luenberger'")
    return None


_RUN = (
    Field("dt", "number", unit="s", check="positive", label="time step"),
    Field("steps", "whole", label="number of steps"),
    Field("x0", "vector", label="initial state (n numbers)"),
    Field("reference", "vector", label="reference step of the outputs (RUN2 only, needs C)"),
)

#: A log grid of frequencies (FREQ's ``freq``, the unbalance's ``speeds``).
_GRID = (
    Field("from", "number", unit="rad/s", check="positive", attr="start", label="lowest ω"),
    Field("to", "number", unit="rad/s", check="positive", attr="stop", label="highest ω"),
    Field("points", "whole", label="number of points (log spaced)"),
)

FIELDS: tuple[Field, ...] = (
    Field("name", "string", label="the model's name (unique in the file)"),
    Field("description", "string", default="", label="one line about the model"),
    # INTER parameters 1–8: a rigid rotor on squeeze-film bearings (eq. 3.2/3.5, 3.12, 4.2).
    Field("land_length", "number", "rotor", unit="m", inter=1,
          label="LAND LENGTH OF BEARING", check="positive"),
    Field("radius", "number", "rotor", unit="m", inter=2,
          label="RADIUS OF JOURNAL BEARING", check="positive"),
    Field("clearance", "number", "rotor", unit="m", inter=3,
          label="CLEARANCE BETWEEN HOUSING AND JOURNAL BEARING", check="positive"),
    Field("attitude_angle", "number", "rotor", unit="deg|rad", inter=4,
          label="ATTITUDE ANGLE IN COORDINATE SYSTEM"),
    Field("eccentricity", "number", "rotor", unit="-", inter=5,
          label="STATIC ECCENTRICITY RATIO", check="[0,1)"),
    Field("spring_stiffness", "number", "rotor", unit="N/m", inter=6,
          label="RETAINER SPRING STIFFNESS COEFFICIENT", check="nonnegative"),
    Field("mass", "number", "rotor", unit="kg", inter=7,
          label="MASS PER LAND OF THE BEARING", check="positive"),
    Field("viscosity", "number", "rotor", unit="N s/m²", inter=8,
          label="VISCOSITY OF OIL", check="positive"),
    Field("angle_unit", "choice", "rotor", default=ANGLE_UNITS[0], choices=ANGLE_UNITS,
          written=True,
          label="the unit of attitude_angle (THESIS1 passed it to COS/SIN: radians)"),
    Field("film", "choice", "rotor", default=FILMS[0], choices=FILMS,
          label="the squeeze film: π film (eq. 3.2) or 2π film (eq. 3.5)"),
    Field("states", "choice", "rotor", default="physical", choices=STATES,
          label="the states every stage works in: x, ẋ, y, ẏ in m, m/s, or eq. 3.14's "
                "x/c, ẋ/(cω), y/c, ẏ/(cω) with inputs f/(M c ω²)"),
    Field("reference_frequency", "number", "rotor", unit="rad/s", check="positive",
          label="ω of the non-dimensional states (eq. 3.13; default √(k_s/M))"),
    # A general system x' = A x + B u.
    Field("A", "matrix", "system", label="DYNAMIC MATRIX"),
    Field("B", "matrix", "system", label="INPUT MATRIX"),
    Field("C", "matrix", label="OUTPUT MATRIX"),
    # INTER parameters 9–12, generalised: the desired poles (one set, several, or specs).
    Field("poles", "poles", inter=9, label="DESIRED POLES", attr="pole_sets"),
    Field("pole_sets", "pole_sets", inter=9, label="DESIRED POLE SETS", attr="pole_sets"),
    Field("specs", "table", label="desired poles from time-domain specifications", keys=(
        Field("overshoot", "number", unit="-", check="(0,1)", hint=" (a fraction: 0.1 is 10 %)",
              label="step overshoot OS"),
        Field("settling_time", "number", unit="s", check="positive",
              label="2 % settling time t_s"),
        Field("zeta", "number", unit="-", check="(0,1)", label="damping ratio ζ"),
        Field("wn", "number", unit="rad/s", check="positive", label="natural frequency ωn"),
        Field("rise_time", "number", unit="s", check="positive",
              label="10–90 % rise time t_r"),
        Field("far", "number", default=5.0, unit="-", check=">1",
              label="how many times farther left the other poles go"),
    )),
    Field("selection", "choice", default=SELECTIONS[0], choices=SELECTIONS,
          label="the crate search's order (COM)"),
    Field("method", "choice", default=METHODS[0], choices=METHODS,
          label="the pole-placement method"),
    Field("desired_form", "choice", default=DESIRED_FORMS[0], choices=DESIRED_FORMS,
          label="the desired closed loop of DEIG: one companion block, or blocks"),
    Field("convention", "choice", default=CONVENTIONS[0], choices=CONVENTIONS,
          label="the sign GAIN also shows K in: the thesis's u = K x + v, or the lecture's "
                "u = −K x"),
    # INTER parameters 13–15: the output switches.
    Field("numerical_output", "bool", default=True, inter=13, label="NUMERICAL OUTPUT",
          written=True),
    Field("graphical_output", "bool", default=True, inter=14, label="GRAPHICAL OUTPUT",
          written=True),
    Field("plotter_output", "bool", default=False, inter=15, label="PLOTTER OUTPUT",
          written=True),
    Field("run1", "table", keys=_RUN, label="RUN1: the free response"),
    Field("run2", "table", keys=_RUN, label="RUN2: the closed-loop response"),
    Field("direct", "table", attr="", label="the direct method's settings", keys=(
        Field("q", "vector", attr="direct_q", label="the input direction q (m numbers)"),
        Field("objective", "choice", default=DIRECT_OBJECTIVES[0],
              choices=DIRECT_OBJECTIVES,
              attr="direct_objective", label="what choose_q minimises"),
    )),
    # method = "lqr": the weights of ∫ xᵀ Q x + uᵀ R u dt (thesis1.placement.lqr); default I.
    Field("lqr", "table", attr="", label="LQR's weights (method lqr)", keys=(
        Field("Q", "matrix", attr="lqr_Q",
              label="the state weight Q (n × n, symmetric ≥ 0; a list: its diagonal)"),
        Field("R", "matrix", attr="lqr_R",
              label="the input weight R (m × m, symmetric > 0; a list: its diagonal)"),
    )),
    # The estimator (§2.1, Fig. 2.1.4): a full-order Luenberger observer of x from y = C x.
    Field("observer_poles", "poles", label="the observer's poles (n, needs C)"),
    Field("observer", "table", attr="", label="the observer's poles from the controller's",
          keys=(Field("speed", "number", unit="-", check="positive", attr="observer_speed",
                      label="observer poles = controller poles × speed"),)),
    # FREQ (§3.2.4) and the rotor's unbalance (§3.2.1): validated by thesis1.model.freq.
    Field("freq", "table", label="FREQ: the log grid of ω (rad/s)", keys=_GRID),
    Field("unbalance", "table", label="a rotor's mass unbalance and its speeds", keys=(
        Field("mass_eccentricity", "number", unit="kg m", check="positive",
              label="the unbalance m·e"),
        Field("speeds", "table", attr="speeds_table", keys=_GRID,
              label="the speeds Ω (default: FREQ's grid)"),
    )),
)

#: Every model key by name.
FIELD: Mapping[str, Field] = {f.key: f for f in FIELDS}

#: What leaving a model key out means (keys with a default only).
DEFAULTS: Mapping[str, Any] = {f.key: f.default for f in FIELDS if f.default is not None}

#: The INTER menu, parameters 1–8 (the rotor): (number, key, the Fortran's label, SI unit).
INTER_PARAMETERS: tuple[tuple[int, str, str, str], ...] = tuple(
    (f.inter, f.key, f.label, f.unit) for f in FIELDS if f.group == "rotor" and f.inter)
#: INTER 13–15, the output switches: (number, the Fortran's label, key).
INTER_SWITCHES: tuple[tuple[int, str, str], ...] = tuple(
    (f.inter, f.label, f.key) for f in FIELDS if f.kind == "bool")

ROTOR_FIELDS = tuple(p[1] for p in INTER_PARAMETERS)
ROTOR_KEYS = tuple(f.key for f in FIELDS if f.group == "rotor")
SYSTEM_KEYS = tuple(f.key for f in FIELDS if f.group == "system")
COMMON_KEYS = tuple(f.key for f in FIELDS if f.group == "common")
RUN_KEYS = tuple(f.key for f in FIELD["run1"].keys)
DIRECT_KEYS = tuple(f.key for f in FIELD["direct"].keys)
SPECS_KEYS = tuple(f.key for f in FIELD["specs"].keys)
OBSERVER_KEYS = tuple(f.key for f in FIELD["observer"].keys)
LQR_KEYS = tuple(f.key for f in FIELD["lqr"].keys)
POSITIVE_FIELDS = tuple(k for k in ROTOR_FIELDS if FIELD[k].check == "positive")

#: Keys of which a model holds at most one: giving another replaces it.
EXCLUSIVE: tuple[tuple[str, ...], ...] = (("poles", "pole_sets", "specs"),
                                          ("observer_poles", "observer"))


@dataclass(frozen=True)
class Rotor:
    """INTER parameters 1–8: a rigid rotor on squeeze-film bearings (SI units)."""

    land_length: float
    radius: float
    clearance: float
    attitude_angle: float
    eccentricity: float
    spring_stiffness: float
    mass: float
    viscosity: float
    angle_unit: str = DEFAULTS["angle_unit"]
    film: str = DEFAULTS["film"]
    states: str = DEFAULTS["states"]
    reference_frequency: float | None = None

    @property
    def attitude_angle_rad(self) -> float:
        """The attitude angle φ in radians, as COS/SIN take it."""
        if self.angle_unit == "rad":
            return self.attitude_angle
        return math.radians(self.attitude_angle)


@dataclass(frozen=True)
class RunSettings:
    """How RUN1 or RUN2 propagates the states; ``None`` means THESIS1's default."""

    dt: float | None = None
    steps: int | None = None
    x0: tuple[float, ...] | None = None
    reference: tuple[float, ...] | None = None


@dataclass(frozen=True)
class Specs:
    """Desired poles given as specifications of the step response (``specs = {...}``).

    The damping comes from ``overshoot`` or ``zeta``, the speed from ``settling_time``, ``wn``
    or ``rise_time`` (one of each; the loader checks).  ``None`` means not given.

    Attributes
    ----------
    overshoot : OS, a fraction in (0, 1)
    settling_time : t_s (2 %), s
    zeta : ζ in (0, 1)
    wn : ωn, rad/s
    rise_time : t_r (10–90 %), s
    far : the other poles are ``far`` times farther left than the dominant pair (> 1)
    """

    overshoot: float | None = None
    settling_time: float | None = None
    zeta: float | None = None
    wn: float | None = None
    rise_time: float | None = None
    far: float = FIELD["specs"].sub("far").default

    @property
    def damping(self) -> float:
        """ζ: given, or ζ = −ln OS / √(π² + ln² OS) (the second-order overshoot formula)."""
        if self.zeta is not None:
            return self.zeta
        if self.overshoot is None:
            raise ValueError("specs without overshoot or zeta")
        return damping_of_overshoot(self.overshoot)

    @property
    def natural_frequency(self) -> float:
        """ωn: given, or 4 / (ζ t_s) (2 % settling), or τ_r(ζ) / t_r (10–90 % rise)."""
        if self.wn is not None:
            return self.wn
        zeta = self.damping
        if self.settling_time is not None:
            return 4.0 / (zeta * self.settling_time)
        if self.rise_time is not None:
            return rise_time_factor(zeta) / self.rise_time
        raise ValueError("specs without settling_time, wn or rise_time")

    def dominant_pair(self) -> tuple[complex, complex]:
        """−ζωn ± jωn√(1 − ζ²), the roots of λ² + 2ζωn λ + ωn², +Im first."""
        zeta, wn = self.damping, self.natural_frequency
        # With a settling time, Re = −ζωn = −4/t_s exactly (no rounding through ζ and ωn).
        sigma = 4.0 / self.settling_time if self.wn is None and self.settling_time is not None \
            else zeta * wn
        p = complex(-sigma, wn * math.sqrt(1.0 - zeta * zeta))
        return p, p.conjugate()

    def as_dict(self) -> dict[str, float]:
        """The keys given (``far`` only when it is not the default), as the file holds them."""
        out = {f.key: getattr(self, f.key) for f in FIELD["specs"].keys}
        return {k: v for k, v in out.items()
                if v is not None and not (k == "far" and v == FIELD["specs"].sub("far").default)}




def format_pole(p: complex) -> float | str:
    """A pole as TOML holds it: a plain number when real, else Python complex syntax in the
    shortest form that reads back exactly ("-1.1+0.5j", never "-1.1000000000000001+0.5j";
    :func:`thesis1.numbers.exact_complex_text`)."""
    p = complex(p)
    return float(p.real) if p.imag == 0 else exact_complex_text(p)


def parse_pole(value: Any) -> complex:
    """A pole from a TOML value: a number, or a string in Python's complex syntax ("-1+0.5j").

    Raises ValueError (one line: the value shortened, :func:`~thesis1.model.errors.describe`)
    when it is neither, when it is not finite, or when it is beyond the doubles (an integer of
    400 digits, "1e400").
    """
    if isinstance(value, bool):
        raise ValueError(f"expected a number or a complex string like \"-1+0.5j\", got {value!r}")
    if isinstance(value, (int, float)):
        try:
            z = complex(value)
        except OverflowError:                  # an int beyond the largest double
            raise ValueError(f"must be at most {MAGNITUDE_LIMIT:g} in magnitude, got "
                             f"{describe(value)}") from None
    elif isinstance(value, str):
        try:
            z = complex(value.replace(" ", "").replace("i", "j"))
        except ValueError:
            raise ValueError(f"{shorten(repr(value))} is not a complex number (write it like "
                             f"\"-1+0.5j\")") from None
        if not (math.isfinite(z.real) and math.isfinite(z.imag)) and not any(
                w in value.lower() for w in ("inf", "nan")):       # "1e400": beyond the doubles
            raise ValueError(f"must be at most {MAGNITUDE_LIMIT:g} in magnitude, got "
                             f"{shorten(repr(value))}")
    else:
        raise ValueError(f"expected a number or a complex string like \"-1+0.5j\", "
                         f"got {type(value).__name__}")
    if not (math.isfinite(z.real) and math.isfinite(z.imag)):
        raise ValueError(f"{shorten(repr(value))} is not finite")
    return z
