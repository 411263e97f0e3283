"""The validators of a ``[[model]]`` table's values: each takes what the file holds and returns
the checked value, or raises a :class:`~thesis1.model.errors.ModelError` naming the model and the
field (:class:`Where`).

Numbers (finite, within :data:`~thesis1.model.schema.MAGNITUDE_LIMIT`, in the schema's range),
matrices, vectors, switches, choices, the keys a table may have, pole lists (closed under
conjugation), the RUN1/RUN2 settings, the specs and the observer; and :func:`check_system`,
what needs the numbers (the System built once: A finite, B of full column rank, each pole
set's count and polynomial, the method applicable).  Which of them a model needs, in which
order, is :func:`thesis1.model.model.build_model`'s.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

from ..conjugate import missing_conjugate
from ..run_defaults import scaling_frequency
from .errors import ModelError, describe, did_you_mean, shorten
from .schema import (CHECKS, FIELD, INTER_PARAMETERS, MAGNITUDE_LIMIT, OBSERVER_KEYS, RUN_KEYS,
                     SPECS_KEYS, STATES, RunSettings, Specs, format_pole, method_not_applicable,
                     parse_pole)

__all__ = ["Where", "number", "in_range", "describe", "matrix", "vector", "boolean", "choice",
           "scaling",
           "check_keys", "table", "pole_list", "run_settings", "specs", "observer",
           "check_system", "system_of"]


class Where:
    """Builds ModelErrors for one model."""

    def __init__(self, model: str):
        self.model = model

    def error(self, field: str | None, message: str) -> ModelError:
        return ModelError(message, model=self.model, field=field)


def number(where: Where, key: str, value: Any) -> float:
    """A number (not a boolean), finite, at most :data:`MAGNITUDE_LIMIT` in magnitude."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise where.error(key, f"expected a number, got {describe(value)}")
    try:
        v = float(value)
    except OverflowError:
        v = math.inf
    if not math.isfinite(v) and not isinstance(value, int):
        raise where.error(key, f"must be finite, got {describe(value)}")
    if not abs(v) <= MAGNITUDE_LIMIT:
        raise where.error(key, f"must be at most {MAGNITUDE_LIMIT:g} in magnitude, got "
                               f"{describe(value)}")
    return v


def in_range(where: Where, key: str, value: float, raw: Any, check: str | None,
              hint: str = "") -> float:
    """``value`` when it passes the schema's ``check``, else the range message."""
    if check is not None:
        test, message = CHECKS[check]
        if not test(value):
            raise where.error(key, f"{message}, got {raw!r}{hint}")
    return value


def matrix(where: Where, key: str, value: Any, rows: int | None = None,
            cols: int | None = None) -> tuple[tuple[float, ...], ...]:
    """A matrix as a list of equal, non-empty rows of numbers (``rows`` × ``cols`` when
    given)."""
    if not isinstance(value, (list, tuple)) or not value or not all(
            isinstance(r, (list, tuple)) for r in value):
        raise where.error(key, f"expected a matrix as a list of rows, got {describe(value)}")
    widths = {len(r) for r in value}
    if len(widths) != 1 or 0 in widths:
        raise where.error(key, f"rows must have equal, non-zero length, got lengths "
                               f"{[len(r) for r in value]}")
    out = tuple(tuple(number(where, f"{key}[{i}][{j}]", x) for j, x in enumerate(r))
                for i, r in enumerate(value))
    if rows is not None and len(out) != rows:
        raise where.error(key, f"expected {rows} rows, got {len(out)}")
    if cols is not None and len(out[0]) != cols:
        raise where.error(key, f"expected {cols} columns, got {len(out[0])}")
    return out


def vector(where: Where, key: str, value: Any, length: int) -> tuple[float, ...]:
    """A list of ``length`` numbers."""
    if not isinstance(value, (list, tuple)):
        raise where.error(key, f"expected a list of {length} numbers, got {describe(value)}")
    if len(value) != length:
        raise where.error(key, f"expected {length} numbers, got {len(value)}")
    return tuple(number(where, f"{key}[{i}]", x) for i, x in enumerate(value))


def weights(where: Where, key: str, value: Any, size: int) -> tuple:
    """LQR's Q or R: a ``size`` × ``size`` matrix, or a list of ``size`` numbers (its
    diagonal), kept as written."""
    if isinstance(value, (list, tuple)) and value and all(
            isinstance(r, (list, tuple)) for r in value):
        return matrix(where, key, value, rows=size, cols=size)
    if isinstance(value, (list, tuple)) and not any(isinstance(r, (list, tuple)) for r in value):
        return vector(where, key, value, size)
    raise where.error(key, f"expected a {size} × {size} matrix or a list of {size} numbers "
                           f"(its diagonal), got {describe(value)}")


def boolean(where: Where, key: str, value: Any) -> bool:
    """true or false (INTER's 6/8 for numerical output and 1/0 for the others accepted)."""
    # INTER asked 6/8 for numerical output and 1/0 for the others; accept those too.
    if isinstance(value, bool):
        return value
    if key == "numerical_output" and value in (6, 8):
        return value == 6
    if isinstance(value, int) and value in (0, 1):
        return bool(value)
    raise where.error(key, f"expected true or false, got {describe(value)}")


def choice(where: Where, key: str, value: Any, choices: Sequence[str]) -> str:
    """One of ``choices`` (:mod:`thesis1.choices`), else the list and the nearest."""
    if not isinstance(value, str) or value not in choices:
        hint = did_you_mean(str(value), choices) if len(str(value)) <= 80 else ""
        raise where.error(key, f"expected one of {', '.join(repr(c) for c in choices)}, got "
                               f"{shorten(repr(value))}{hint}")
    return value


def check_keys(where: Where, table: Mapping[str, Any], allowed: Sequence[str],
                prefix: str = "") -> None:
    """Every key of ``table`` is in ``allowed``, else the first that is not, with the nearest
    allowed key."""
    for key in table:
        if key not in allowed:
            hint = did_you_mean(key, allowed) if len(key) <= 80 else ""
            raise where.error(shorten(f"{prefix}{key}"), f"unknown key{hint}")


def table(where: Where, key: str, value: Any, allowed: Sequence[str]) -> Mapping[str, Any]:
    """An inline table whose keys are all in ``allowed``."""
    if not isinstance(value, Mapping):
        raise where.error(key, f"expected a table, got {describe(value)}")
    check_keys(where, value, allowed, prefix=f"{key}.")
    return value


def pole_list(where: Where, key: str, value: Any) -> tuple[complex, ...]:
    """A non-empty list of poles (numbers or complex strings), each finite and at most
    :data:`MAGNITUDE_LIMIT` in magnitude, closed under conjugation."""
    if not isinstance(value, (list, tuple)) or not value:
        raise where.error(key, f"expected a non-empty list of poles, got {describe(value)}")
    poles = []
    for i, v in enumerate(value):
        try:
            poles.append(parse_pole(v))
        except (ValueError, OverflowError) as e:
            raise where.error(f"{key}[{i}]", str(e)) from None
        if abs(poles[-1]) > MAGNITUDE_LIMIT:
            raise where.error(f"{key}[{i}]", f"must be at most {MAGNITUDE_LIMIT:g} in magnitude, "
                                             f"got {shorten(repr(v))}")
    missing = missing_conjugate(poles)
    if missing is not None:
        raise where.error(key, f"not closed under conjugation: {format_pole(missing)} has no "
                               f"partner {format_pole(missing.conjugate())}")
    return tuple(poles)


def run_settings(where: Where, key: str, value: Any, n: int, outputs: int) -> RunSettings:
    """RUN1's or RUN2's table: dt > 0, whole steps, x0 of n numbers, RUN2's reference (one
    number per output of C)."""
    value = table(where, key, value, RUN_KEYS)
    dt = steps = x0 = ref = None
    if "dt" in value:
        dt = in_range(where, f"{key}.dt", number(where, f"{key}.dt", value["dt"]),
                       value["dt"], FIELD[key].sub("dt").check)
    if "steps" in value:
        s = value["steps"]
        if isinstance(s, bool) or not isinstance(s, int) or s < 1 or s > 10_000_000:
            raise where.error(f"{key}.steps", f"expected a whole number from 1 to 10000000, "
                                              f"got {describe(s)}")
        steps = s
    if "x0" in value:
        x0 = vector(where, f"{key}.x0", value["x0"], n)
    if "reference" in value:
        r = value["reference"]
        if key != "run2":
            raise where.error(f"{key}.reference", "a reference step is simulated by RUN2 only")
        if outputs == 0:
            raise where.error(f"{key}.reference", "needs an output matrix C in the model")
        if isinstance(r, (int, float)) and not isinstance(r, bool):
            r = [r]
        ref = vector(where, f"{key}.reference", r, outputs)
    return RunSettings(dt=dt, steps=steps, x0=x0, reference=ref)


def specs(where: Where, value: Any, n: int) -> Specs:
    """``specs = { overshoot = …, settling_time = … }``: one damping and one speed."""
    value = table(where, "specs", value, SPECS_KEYS)
    got: dict[str, float] = {}
    for f in FIELD["specs"].keys:
        if f.key in value:
            key = f"specs.{f.key}"
            got[f.key] = in_range(where, key, number(where, key, value[f.key]),
                                   value[f.key], f.check, f.hint)
    for group, what in ((("overshoot", "zeta"), "the damping: give overshoot or zeta"),
                        (("settling_time", "wn", "rise_time"),
                         "the speed: give settling_time, wn or rise_time")):
        given = [k for k in group if k in got]
        if len(given) > 1:
            raise where.error(f"specs.{given[1]}", f"give either {given[0]} or {given[1]}, "
                                                   f"not both")
        if not given:
            raise where.error("specs", f"missing {what}")
    if n < 2:
        raise where.error("specs", f"specs give a dominant pair of poles and need at least 2 "
                                   f"states, the system has {n} (give poles)")
    return Specs(**got)


def observer(where: Where, raw: Mapping[str, Any], n: int, outputs: int
              ) -> tuple[tuple[complex, ...] | None, float | None]:
    """``observer_poles = [...]`` or ``observer = { speed = … }`` (not both; both need C)."""
    if "observer_poles" in raw and "observer" in raw:
        raise where.error("observer", "give either observer_poles or observer, not both")
    key = "observer_poles" if "observer_poles" in raw else "observer"
    if outputs == 0:
        raise where.error(key, "needs an output matrix C in the model (the observer "
                               "estimates x from y = C x)")
    if key == "observer_poles":
        poles = pole_list(where, key, raw[key])
        if len(poles) != n:
            raise where.error(key, f"expected {n} poles (one per state), got {len(poles)}")
        return poles, None
    t = table(where, key, raw[key], OBSERVER_KEYS)
    if "speed" not in t:
        raise where.error("observer.speed", "missing (the observer's poles are the "
                                            "controller's times speed)")
    speed = in_range(where, "observer.speed", number(where, "observer.speed", t["speed"]),
                      t["speed"], FIELD["observer"].sub("speed").check)
    return None, speed


def scaling(where: Where, raw: Mapping[str, Any], values: Mapping[str, float]
            ) -> dict[str, Any]:
    """A rotor's ``states`` and ``reference_frequency`` (eq. 3.13–3.14): ω must be positive,
    and without k_s the default √(k_s/M) is 0, so ω must then be given."""
    out: dict[str, Any] = {}
    if "states" in raw:
        out["states"] = choice(where, "states", raw["states"], STATES)
    if "reference_frequency" in raw:
        w = number(where, "reference_frequency", raw["reference_frequency"])
        in_range(where, "reference_frequency", w, raw["reference_frequency"], "positive")
        out["reference_frequency"] = w
    elif out.get("states") == "nondimensional" and values["spring_stiffness"] == 0:
        raise where.error("reference_frequency", "missing: with spring_stiffness = 0 the "
                                                 "default ω = √(k_s/M) is 0; give ω in rad/s")
    if out.get("states") == "nondimensional" and scaling_frequency(
            values["clearance"], values["mass"], values["spring_stiffness"],
            out.get("reference_frequency")) is None:
        raise where.error("reference_frequency", "the states x/c, x'/(cω) and the inputs "
                                                 "f/(M c ω²) of eq. 3.14 are not finite "
                                                 "doubles with this ω; give another ω in "
                                                 "rad/s")
    return out


def check_system(where: Where, model):
    """Build the model's System once and check what needs the numbers: A finite (a rotor's
    eq. 4.2 may overflow), B of full column rank, each pole set's characteristic polynomial
    within double precision, its count against n and n̄ (n poles of a partially controllable
    system must split between the two parts), and the method applicable."""
    import numpy as np

    system = system_of(where, model)
    n, m = system.B.shape
    if m > n:
        raise where.error("B", f"has more inputs ({m}) than states ({n})")
    with np.errstate(all="ignore"):
        rank = np.linalg.matrix_rank(system.B)
        if rank < m:
            raise where.error("B", f"must have full column rank {m}, has rank {rank} (drop the "
                                   f"dependent inputs)")
        crate = system.crate(model.selection)
    n_bar = sum(crate.indices)
    from ..poles import POLYNOMIAL_LIMIT_EXPONENT, polynomial_exponent

    def key_of(i: int) -> str:
        return "poles" if len(model.pole_sets) == 1 else f"pole_sets[{i}]"

    if model.method == "lqr":                # Q ≥ 0, R > 0, (A, B) stabilisable, (Q, A) detectable
        from .lqr import lqr_problems, weight_matrices
        Q, R = weight_matrices(model.lqr_Q, model.lqr_R, n, m)
        with np.errstate(all="ignore"):
            problem = lqr_problems(system.A, system.B, Q, R)
        if problem is not None:
            key, text = problem
            raise where.error(f"lqr.{key}", text) if key in ("Q", "R") else \
                where.error("method", f"lqr: {text}")
    if model.method == "output":             # u = K₀ y (§2.2): p = rank C poles, eq. 2.7
        if system.C is None:
            raise where.error("method", "output: needs the output matrix C (u = K₀ y = "
                                        "K₀ C x, eq. 2.6)")
        if model.has_observer:
            raise where.error("observer_poles" if model.observer_poles is not None
                              else "observer", "output feedback (u = K₀ y) uses no estimator: "
                                               "drop the observer, or use a state-feedback "
                                               "method")
        p = int(np.linalg.matrix_rank(system.C))
        if p != system.C.shape[0]:
            raise where.error("C", f"output: C has {system.C.shape[0]} rows but rank {p} "
                                   f"(drop the dependent outputs)")
        for i, poles in enumerate(model.pole_sets):
            if len(poles) != p:
                raise where.error(key_of(i), f"output: expected p = rank C = {p} poles "
                                             f"(output feedback places exactly p, eq. 2.7), "
                                             f"got {len(poles)}")
        return system
    for i, poles in enumerate(model.pole_sets):
        key = key_of(i)                 # the count first: a long list is refused for its length
        if len(poles) not in (n, n_bar):
            if n_bar < n:
                raise where.error(key, f"expected {n_bar} poles (the controllable part: "
                                       f"{n_bar} of {n} states) or {n}, got {len(poles)}")
            raise where.error(key, f"expected {n} poles (one per state), got {len(poles)}")
        exponent = polynomial_exponent(poles)
        if exponent > POLYNOMIAL_LIMIT_EXPONENT:
            raise where.error(key, f"the characteristic polynomial of these poles overflows: "
                                   f"its coefficients reach about 1e{exponent:.0f}, beyond "
                                   f"1e{POLYNOMIAL_LIMIT_EXPONENT} (scale time, e.g. ms for s, "
                                   f"or give smaller poles)")
    if n_bar < n and any(len(p) == n for p in model.pole_sets):
        from ..poles import split_requested

        try:                    # the eigenvalues COM reports (System computes them once)
            unc = system.uncontrollable(model.selection)[1]
        except np.linalg.LinAlgError:         # beyond double precision: the stages say so
            unc = None
        for i, poles in enumerate(model.pole_sets):
            if unc is not None and len(poles) == n:
                try:
                    split_requested(poles, n_bar, unc)
                except ValueError as e:
                    raise where.error(key_of(i), str(e)) from None
    for i, poles in enumerate(model.pole_sets):
        reason = method_not_applicable(model.method, m, poles)
        if reason:
            raise where.error("method" if model.method == "ackermann" else key_of(i),
                              f"{model.method}: {reason}")
    return system


# Model III of Table 4.1.1: how far a rotor parameter is from it tells which one is off.
_TYPICAL_ROTOR = {"land_length": 0.024, "radius": 0.0016, "clearance": 0.0009,
                  "spring_stiffness": 5.0e5, "mass": 25.0, "viscosity": 0.103}


def system_of(where: Where, model):
    """:meth:`System.from_model`, or an error naming the rotor parameter that makes A and B
    (eq. 4.2) overflow."""
    import numpy as np

    from ..system import System

    try:
        with np.errstate(all="ignore"):
            system = System.from_model(model)
        A, B = system.A, system.B
        ok = bool(np.all(np.isfinite(A)) and np.all(np.isfinite(B))
                  and np.abs(A).max() <= MAGNITUDE_LIMIT and np.abs(B).max() <= MAGNITUDE_LIMIT)
    except (ZeroDivisionError, OverflowError):
        ok = False
    if ok:
        return system
    rotor = model.rotor
    if rotor is None:                    # entries ≤ 1e150 were checked; cannot happen
        raise where.error("A", "the state matrix overflows")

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


