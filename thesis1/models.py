"""TOML → validated model objects, and the one error type of bad input.

A *model* is what THESIS1's INTER menu collects, generalised: either a rotor on squeeze-film
bearings (INTER parameters 1–8, from which ABMAT builds A and B) or a general system given by its
matrices A, B (and optionally C).  Either way it carries one or more desired pole sets (INTER
parameters 9–12, generalised to any conjugate-closed list) and the three output switches
(INTER 13–15).

Everything a user can get wrong is checked here, before anything is run: each problem becomes a
:class:`ModelError` whose message is one line naming the file, the model and the field.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

__all__ = [
    "ModelError",
    "Rotor",
    "RunSettings",
    "Model",
    "load_models",
    "parse_models",
    "bundled_models_path",
    "INTER_PARAMETERS",
    "parse_pole",
]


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


# The INTER menu, parameters 1–8 (the rotor), with the Fortran's own labels and SI units.
INTER_PARAMETERS: tuple[tuple[int, str, str, str], ...] = (
    (1, "land_length", "LAND LENGTH OF BEARING", "m"),
    (2, "radius", "RADIUS OF JOURNAL BEARING", "m"),
    (3, "clearance", "CLEARANCE BETWEEN HOUSING AND JOURNAL BEARING", "m"),
    (4, "attitude_angle", "ATTITUDE ANGLE IN COORDINATE SYSTEM", "deg|rad"),
    (5, "eccentricity", "STATIC ECCENTRICITY RATIO", "-"),
    (6, "spring_stiffness", "RETAINER SPRING STIFFNESS COEFFICIENT", "N/m"),
    (7, "mass", "MASS PER LAND OF THE BEARING", "kg"),
    (8, "viscosity", "VISCOSITY OF OIL", "N s/m²"),
)
ROTOR_FIELDS = tuple(p[1] for p in INTER_PARAMETERS)
POSITIVE_FIELDS = ("land_length", "radius", "clearance", "mass", "viscosity")

FILMS = ("pi", "2pi")
ANGLE_UNITS = ("deg", "rad")
SELECTIONS = ("rows", "columns")
METHODS = ("luenberger", "ackermann", "direct", "modal", "robust")

COMMON_KEYS = ("name", "description", "poles", "pole_sets", "C", "selection", "method",
               "numerical_output", "graphical_output", "plotter_output", "run1", "run2",
               "direct")
ROTOR_KEYS = ROTOR_FIELDS + ("angle_unit", "film")
SYSTEM_KEYS = ("A", "B")
RUN_KEYS = ("dt", "steps", "x0", "reference")
DIRECT_KEYS = ("q", "objective")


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
    angle_unit: str = "deg"
    film: str = "pi"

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
class Model:
    """One validated model: a rotor (INTER 1–8) or a general system (A, B), and its pole sets."""

    name: str
    pole_sets: tuple[tuple[complex, ...], ...]
    rotor: Rotor | None = None
    A: tuple[tuple[float, ...], ...] | None = None
    B: tuple[tuple[float, ...], ...] | None = None
    C: tuple[tuple[float, ...], ...] | None = None
    description: str = ""
    selection: str = "rows"
    method: str = "luenberger"
    numerical_output: bool = True
    graphical_output: bool = True
    plotter_output: bool = False
    run1: RunSettings = field(default_factory=RunSettings)
    run2: RunSettings = field(default_factory=RunSettings)
    direct_q: tuple[float, ...] | None = None
    direct_objective: str = "norm"

    @property
    def is_rotor(self) -> bool:
        return self.rotor is not None

    @property
    def n(self) -> int:
        """The number of states."""
        return 4 if self.rotor is not None else len(self.A)

    @property
    def m(self) -> int:
        """The number of inputs."""
        return 2 if self.rotor is not None else len(self.B[0])

    def to_dict(self) -> dict[str, Any]:
        """The model as TOML-ready plain data (what :func:`parse_models` reads back)."""
        d: dict[str, Any] = {"name": self.name}
        if self.description:
            d["description"] = self.description
        if self.rotor is not None:
            r = self.rotor
            for key in ROTOR_FIELDS:
                d[key] = getattr(r, key)
            d["angle_unit"] = r.angle_unit
            if r.film != "pi":
                d["film"] = r.film
        else:
            d["A"] = [list(row) for row in self.A]
            d["B"] = [list(row) for row in self.B]
        if self.C is not None:
            d["C"] = [list(row) for row in self.C]
        sets = [[format_pole(p) for p in s] for s in self.pole_sets]
        if len(sets) == 1:
            d["poles"] = sets[0]
        else:
            d["pole_sets"] = sets
        if self.selection != "rows":
            d["selection"] = self.selection
        if self.method != "luenberger":
            d["method"] = self.method
        d["numerical_output"] = self.numerical_output
        d["graphical_output"] = self.graphical_output
        d["plotter_output"] = self.plotter_output
        for key in ("run1", "run2"):
            rs: RunSettings = getattr(self, key)
            t = {k: (list(v) if isinstance(v, tuple) else v)
                 for k, v in (("dt", rs.dt), ("steps", rs.steps), ("x0", rs.x0),
                              ("reference", rs.reference)) if v is not None}
            if t:
                d[key] = t
        if self.direct_q is not None or self.direct_objective != "norm":
            t = {"objective": self.direct_objective}
            if self.direct_q is not None:
                t["q"] = list(self.direct_q)
            d["direct"] = t
        return d

    def with_values(self, **changes: Any) -> "Model":
        """A new model with some TOML fields changed, validated exactly as a file would be.

        Raises :class:`ModelError` (naming the model and the field) and leaves ``self`` as it was.
        """
        d = self.to_dict()
        for key, value in changes.items():
            if value is None:
                d.pop(key, None)
            else:
                d[key] = value
        if "poles" in changes:
            d.pop("pole_sets", None)
        if "pole_sets" in changes:
            d.pop("poles", None)
        return build_model(d, index=0)


def format_pole(p: complex) -> float | str:
    """A pole as TOML holds it: a plain number when real, else Python complex syntax."""
    p = complex(p)
    if p.imag == 0:
        return float(p.real)
    return f"{p.real:.17g}{p.imag:+.17g}j"


def parse_pole(value: Any) -> complex:
    """A pole from a TOML value: a number, or a string in Python's complex syntax ("-1+0.5j")."""
    if isinstance(value, bool):
        raise ValueError(f"expected a number or a complex string like \"-1+0.5j\", got {value!r}")
    if isinstance(value, (int, float)):
        z = complex(value)
    elif isinstance(value, str):
        try:
            z = complex(value.replace(" ", "").replace("i", "j"))
        except ValueError:
            raise ValueError(f"{value!r} is not a complex number (write it like \"-1+0.5j\")") \
                from None
    else:
        raise ValueError(f"expected a number or a complex string like \"-1+0.5j\", "
                         f"got {type(value).__name__}")
    if not (math.isfinite(z.real) and math.isfinite(z.imag)):
        raise ValueError(f"{value!r} is not finite")
    return z


def _conjugate_closed(poles: Sequence[complex], tol: float = 1e-9) -> complex | None:
    """The first pole whose conjugate is missing (with multiplicity), or None."""
    remaining = list(poles)
    while remaining:
        p = remaining.pop(0)
        if abs(p.imag) <= tol * max(1.0, abs(p)):
            continue
        target = p.conjugate()
        j = min(range(len(remaining)), key=lambda k: abs(remaining[k] - target), default=None)
        if j is None or abs(remaining[j] - target) > tol * max(1.0, abs(p)):
            return p
        remaining.pop(j)
    return None


class _Where:
    """Builds ModelErrors for one model."""

    def __init__(self, model: str):
        self.model = model

    def error(self, field: str | None, message: str) -> ModelError:
        return ModelError(message, model=self.model, field=field)


#: The largest magnitude a number may have: beyond it, squares (norms) overflow a double.
MAGNITUDE_LIMIT = 1e150


def _number(where: _Where, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise where.error(key, f"expected a number, got {_describe(value)}")
    try:
        v = float(value)
    except OverflowError:
        v = math.inf
    if not math.isfinite(v) and not isinstance(value, int):
        raise where.error(key, f"must be finite, got {value!r}")
    if not abs(v) <= MAGNITUDE_LIMIT:
        raise where.error(key, f"must be at most {MAGNITUDE_LIMIT:g} in magnitude, got "
                               f"{_describe(value)}")
    return v


def _describe(value: Any) -> str:
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, bool):
        return f"{str(value).lower()} (a boolean)"
    if isinstance(value, (list, tuple)):
        return "a list" if value else "an empty list"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, int) and abs(value) > 10 ** 20:
        return f"an integer of {len(str(abs(value)))} digits"
    return repr(value)


def _matrix(where: _Where, key: str, value: Any, rows: int | None = None,
            cols: int | None = None) -> tuple[tuple[float, ...], ...]:
    if not isinstance(value, (list, tuple)) or not value or not all(
            isinstance(r, (list, tuple)) for r in value):
        raise where.error(key, f"expected a matrix as a list of rows, got {_describe(value)}")
    widths = {len(r) for r in value}
    if len(widths) != 1 or 0 in widths:
        raise where.error(key, f"rows must have equal, non-zero length, got lengths "
                               f"{[len(r) for r in value]}")
    out = tuple(tuple(_number(where, f"{key}[{i}][{j}]", x) for j, x in enumerate(r))
                for i, r in enumerate(value))
    if rows is not None and len(out) != rows:
        raise where.error(key, f"expected {rows} rows, got {len(out)}")
    if cols is not None and len(out[0]) != cols:
        raise where.error(key, f"expected {cols} columns, got {len(out[0])}")
    return out


def _vector(where: _Where, key: str, value: Any, length: int) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)):
        raise where.error(key, f"expected a list of {length} numbers, got {_describe(value)}")
    if len(value) != length:
        raise where.error(key, f"expected {length} numbers, got {len(value)}")
    return tuple(_number(where, f"{key}[{i}]", x) for i, x in enumerate(value))


def _bool(where: _Where, key: str, value: Any) -> bool:
    # INTER asked 6/8 for numerical output and 1/0 for the others; accept those too.
    if isinstance(value, bool):
        return value
    if key == "numerical_output" and value in (6, 8):
        return value == 6
    if isinstance(value, int) and value in (0, 1):
        return bool(value)
    raise where.error(key, f"expected true or false, got {_describe(value)}")


def _choice(where: _Where, key: str, value: Any, choices: Sequence[str]) -> str:
    if not isinstance(value, str) or value not in choices:
        hint = did_you_mean(str(value), choices)
        raise where.error(key, f"expected one of {', '.join(repr(c) for c in choices)}, got "
                               f"{value!r}{hint}")
    return value


def did_you_mean(name: str, choices: Sequence[str], cutoff: float = 0.6) -> str:
    """" (did you mean 'x'?)" for the nearest of ``choices``, or "" when none is near."""
    close = difflib.get_close_matches(name, list(choices), n=1, cutoff=cutoff)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _check_keys(where: _Where, table: Mapping[str, Any], allowed: Sequence[str],
                prefix: str = "") -> None:
    for key in table:
        if key not in allowed:
            raise where.error(f"{prefix}{key}", f"unknown key{did_you_mean(key, allowed)}")


def _pole_list(where: _Where, key: str, value: Any) -> tuple[complex, ...]:
    if not isinstance(value, (list, tuple)) or not value:
        raise where.error(key, f"expected a non-empty list of poles, got {_describe(value)}")
    poles = []
    for i, v in enumerate(value):
        try:
            poles.append(parse_pole(v))
        except (ValueError, OverflowError) as e:
            raise where.error(f"{key}[{i}]", str(e)) from None
        if abs(poles[-1]) > MAGNITUDE_LIMIT:
            raise where.error(f"{key}[{i}]", f"must be at most {MAGNITUDE_LIMIT:g} in magnitude, "
                                             f"got {v!r}")
    missing = _conjugate_closed(poles)
    if missing is not None:
        raise where.error(key, f"not closed under conjugation: {format_pole(missing)} has no "
                               f"partner {format_pole(missing.conjugate())}")
    return tuple(poles)


def _run_settings(where: _Where, key: str, value: Any, n: int, outputs: int) -> RunSettings:
    if not isinstance(value, Mapping):
        raise where.error(key, f"expected a table, got {_describe(value)}")
    _check_keys(where, value, RUN_KEYS, prefix=f"{key}.")
    dt = steps = x0 = ref = None
    if "dt" in value:
        dt = _number(where, f"{key}.dt", value["dt"])
        if dt <= 0:
            raise where.error(f"{key}.dt", f"must be positive, got {value['dt']!r}")
    if "steps" in value:
        s = value["steps"]
        if isinstance(s, bool) or not isinstance(s, int) or s < 1 or s > 10_000_000:
            raise where.error(f"{key}.steps", f"expected a whole number from 1 to 10000000, "
                                              f"got {_describe(s)}")
        steps = s
    if "x0" in value:
        x0 = _vector(where, f"{key}.x0", value["x0"], n)
    if "reference" in value:
        r = value["reference"]
        if key != "run2":
            raise where.error(f"{key}.reference", "a reference step is simulated by RUN2 only")
        if outputs == 0:
            raise where.error(f"{key}.reference", "needs an output matrix C in the model")
        if isinstance(r, (int, float)) and not isinstance(r, bool):
            r = [r]
        ref = _vector(where, f"{key}.reference", r, outputs)
    return RunSettings(dt=dt, steps=steps, x0=x0, reference=ref)


def build_model(raw: Mapping[str, Any], index: int) -> Model:
    """Validate one ``[[model]]`` table.  Raises :class:`ModelError` without the file name."""
    label = f"#{index + 1}"
    if not isinstance(raw, Mapping):
        raise ModelError(f"expected a table, got {_describe(raw)}", model=label)
    name = raw.get("name")
    if name is None:
        raise ModelError("missing (every model needs a name)", model=label, field="name")
    if not isinstance(name, str) or not name.strip():
        raise ModelError(f"expected a non-empty string, got {_describe(name)}", model=label,
                         field="name")
    where = _Where(name)

    is_rotor = any(k in raw for k in ROTOR_KEYS)
    is_system = any(k in raw for k in SYSTEM_KEYS)
    if is_rotor and is_system:
        key = next(k for k in SYSTEM_KEYS if k in raw)
        raise where.error(key, "a model is either a rotor (land_length …) or a system (A, B), "
                               "not both")
    allowed = COMMON_KEYS + (SYSTEM_KEYS if is_system else ROTOR_KEYS)
    _check_keys(where, raw, COMMON_KEYS + ROTOR_KEYS + SYSTEM_KEYS)
    _check_keys(where, raw, allowed)

    rotor = A = B = C = None
    if is_system:
        for key in SYSTEM_KEYS:
            if key not in raw:
                raise where.error(key, "missing (a general system needs both A and B)")
        A = _matrix(where, "A", raw["A"])
        n = len(A)
        if len(A[0]) != n:
            raise where.error("A", f"must be square, got {n}×{len(A[0])}")
        B = _matrix(where, "B", raw["B"], rows=n)
        m = len(B[0])
    else:
        missing = [k for k in ROTOR_FIELDS if k not in raw]
        if missing:
            if len(missing) == len(ROTOR_FIELDS):
                raise where.error(None, "no system: give the rotor parameters (land_length, "
                                        "radius, …) or the matrices A and B")
            raise where.error(missing[0], "missing (a rotor needs INTER parameters 1–8: "
                                          + ", ".join(ROTOR_FIELDS) + ")")
        values = {k: _number(where, k, raw[k]) for k in ROTOR_FIELDS}
        for k in POSITIVE_FIELDS:
            if values[k] <= 0:
                raise where.error(k, f"must be positive, got {raw[k]!r}")
        if values["spring_stiffness"] < 0:
            raise where.error("spring_stiffness", f"must not be negative, got "
                                                  f"{raw['spring_stiffness']!r}")
        if not 0 <= values["eccentricity"] < 1:
            raise where.error("eccentricity", f"must be in [0, 1), got {raw['eccentricity']!r}")
        rotor = Rotor(**values,
                      angle_unit=_choice(where, "angle_unit", raw.get("angle_unit", "deg"),
                                         ANGLE_UNITS),
                      film=_choice(where, "film", raw.get("film", "pi"), FILMS))
        n, m = 4, 2
    if "C" in raw:
        C = _matrix(where, "C", raw["C"], cols=n)
    outputs = len(C) if C is not None else 0

    if "poles" in raw and "pole_sets" in raw:
        raise where.error("pole_sets", "give either poles or pole_sets, not both")
    if "poles" in raw:
        pole_sets = (_pole_list(where, "poles", raw["poles"]),)
    elif "pole_sets" in raw:
        sets = raw["pole_sets"]
        if not isinstance(sets, (list, tuple)) or not sets or not all(
                isinstance(s, (list, tuple)) for s in sets):
            raise where.error("pole_sets", f"expected a list of pole lists, got "
                                           f"{_describe(sets)}")
        pole_sets = tuple(_pole_list(where, f"pole_sets[{i}]", s) for i, s in enumerate(sets))
    else:
        raise where.error("poles", "missing (give the desired poles: poles = [...] or "
                                   "pole_sets = [[...], ...])")

    kwargs: dict[str, Any] = {}
    if "description" in raw:
        if not isinstance(raw["description"], str):
            raise where.error("description", f"expected a string, got "
                                             f"{_describe(raw['description'])}")
        kwargs["description"] = raw["description"]
    if "selection" in raw:
        kwargs["selection"] = _choice(where, "selection", raw["selection"], SELECTIONS)
    if "method" in raw:
        kwargs["method"] = _choice(where, "method", raw["method"], METHODS)
    for key in ("numerical_output", "graphical_output", "plotter_output"):
        if key in raw:
            kwargs[key] = _bool(where, key, raw[key])
    for key in ("run1", "run2"):
        if key in raw:
            kwargs[key] = _run_settings(where, key, raw[key], n, outputs)
    if "direct" in raw:
        d = raw["direct"]
        if not isinstance(d, Mapping):
            raise where.error("direct", f"expected a table, got {_describe(d)}")
        _check_keys(where, d, DIRECT_KEYS, prefix="direct.")
        if "q" in d:
            q = _vector(where, "direct.q", d["q"], m)
            if not any(q):
                raise where.error("direct.q", "must not be all zeros")
            kwargs["direct_q"] = q
        if "objective" in d:
            kwargs["direct_objective"] = _choice(where, "direct.objective", d["objective"],
                                                 ("norm", "condition"))

    model = Model(name=name, pole_sets=pole_sets, rotor=rotor, A=A, B=B, C=C, **kwargs)
    _check_system(where, model)
    return model


def _check_system(where: _Where, model: Model) -> None:
    """Checks that need the numbers: B of full column rank, pole counts against n and n̄."""
    import numpy as np

    from .canonical import controllability_indices

    if model.rotor is not None:
        A, B = _rotor_matrices(where, model.rotor)
    else:
        A, B = np.array(model.A), np.array(model.B)
    n, m = B.shape
    if m > n:
        raise where.error("B", f"has more inputs ({m}) than states ({n})")
    with np.errstate(all="ignore"):
        rank = np.linalg.matrix_rank(B)
        if rank < m:
            raise where.error("B", f"must have full column rank {m}, has rank {rank} (drop the "
                                   f"dependent inputs)")
        indices = controllability_indices(A, B, model.selection)
    n_bar = sum(indices)
    for i, poles in enumerate(model.pole_sets):
        key = "poles" if len(model.pole_sets) == 1 else f"pole_sets[{i}]"
        if len(poles) == n:
            continue
        if len(poles) == n_bar:
            continue
        if n_bar < n:
            raise where.error(key, f"expected {n_bar} poles (the controllable part: "
                                   f"{n_bar} of {n} states) or {n}, got {len(poles)}")
        raise where.error(key, f"expected {n} poles (one per state), got {len(poles)}")


# Model III of Table 4.1.1: how far a rotor parameter is from it tells which one is off.
_TYPICAL_ROTOR = {"land_length": 0.024, "radius": 0.0016, "clearance": 0.0009,
                  "spring_stiffness": 5.0e5, "mass": 25.0, "viscosity": 0.103}


def _rotor_matrices(where: _Where, rotor: Rotor):
    """A and B of eq. 4.2, or an error naming the parameter that makes them overflow."""
    import numpy as np

    from .bearing import state_matrices

    try:
        with np.errstate(all="ignore"):
            A, B = state_matrices(rotor)
        ok = bool(np.all(np.isfinite(A)) and np.all(np.isfinite(B))
                  and np.abs(A).max() <= MAGNITUDE_LIMIT and np.abs(B).max() <= MAGNITUDE_LIMIT)
    except (ZeroDivisionError, OverflowError):
        ok = False
    if ok:
        return A, B

    def off(key: str) -> float:
        if key == "eccentricity":        # the films grow like 1/(1 − ε²)^{5/2}
            return 2.5 * abs(math.log10(1 - rotor.eccentricity ** 2) - math.log10(0.64))
        v = getattr(rotor, key)
        return abs(math.log10(v) - math.log10(_TYPICAL_ROTOR[key])) if v > 0 else 0.0

    key = max((*_TYPICAL_ROTOR, "eccentricity"), key=off)
    unit = {p[1]: p[3] for p in INTER_PARAMETERS}[key]
    raise where.error(key, f"{getattr(rotor, key)!r}{'' if unit == '-' else ' ' + unit} makes "
                           f"the state matrix A overflow (entries beyond "
                           f"{MAGNITUDE_LIMIT:g}); check the value and its unit")


def parse_models(text: str, path: str | None = None) -> list[Model]:
    """Validate a TOML document of ``[[model]]`` tables."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        msg = str(e)
        line = None
        import re

        m = re.search(r"\(at line (\d+), column (\d+)\)", msg)
        if m:
            line = int(m.group(1))
            msg = msg[: m.start()].strip() + f" (column {m.group(2)})"
        elif "(at end of document)" in msg:
            line = max(1, len(text.splitlines()))
        raise ModelError(f"TOML syntax error: {msg}", path=path, line=line) from None
    unknown = [k for k in doc if k != "model"]
    if unknown:
        raise ModelError(f"unknown top-level key{did_you_mean(unknown[0], ['model'])} (models go in "
                         f"[[model]] tables)", path=path, field=unknown[0])
    raw_models = doc.get("model")
    if raw_models is None or (isinstance(raw_models, list) and not raw_models):
        raise ModelError("no models (add a [[model]] table)", path=path)
    if not isinstance(raw_models, list):
        raise ModelError("expected [[model]] tables (an array of tables)", path=path,
                         field="model")
    models = []
    seen: set[str] = set()
    for i, raw in enumerate(raw_models):
        try:
            model = build_model(raw, i)
        except ModelError as e:
            raise e.located(path) from None
        if model.name in seen:
            raise ModelError("duplicate model name", path=path, model=model.name, field="name")
        seen.add(model.name)
        models.append(model)
    return models


def load_models(path: str | Path) -> list[Model]:
    """Read and validate a models file.  Raises :class:`ModelError` naming the file."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ModelError("no such file", path=str(path)) from None
    except IsADirectoryError:
        raise ModelError("is a directory, not a models file", path=str(path)) from None
    except (OSError, UnicodeDecodeError) as e:
        raise ModelError(f"cannot read: {getattr(e, 'strerror', None) or e}",
                         path=str(path)) from None
    return parse_models(text, str(path))


def select_models(models: Sequence[Model], names: Sequence[str] | None,
                  path: str | None = None) -> list[Model]:
    """The models named (all when ``names`` is empty), or an error naming the missing one."""
    if not names:
        return list(models)
    by_name = {m.name: m for m in models}
    out = []
    for name in names:
        if name not in by_name:
            raise ModelError(f"no model named {name!r} (models: "
                             f"{', '.join(by_name)}){did_you_mean(name, list(by_name))}",
                             path=path, field="--model")
        out.append(by_name[name])
    return out


def bundled_models_path() -> Path:
    """data/models.toml: in the source tree, or where ``pip install`` put it."""
    here = Path(__file__).resolve().parent
    source = here.parent / "data" / "models.toml"
    if source.is_file():
        return source
    from importlib.resources import files

    return Path(str(files("thesis1.data").joinpath("models.toml")))

