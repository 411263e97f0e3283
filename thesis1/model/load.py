"""TOML → validated :class:`Model` objects (and back to TOML-ready data, ``Model.to_dict``).

A *model* is what THESIS1's INTER menu collects, generalised: either a rotor on squeeze-film
bearings (INTER parameters 1–8, from which ABMAT builds A and B) or a general system given by its
matrices A, B (and optionally C).  Either way it carries one or more desired pole sets (INTER
parameters 9–12, generalised to any conjugate-closed list, or given as step-response
specifications) and the three output switches (INTER 13–15).

Everything a user can get wrong is checked here, before anything is run: each problem becomes a
:class:`ModelError` whose message is one line naming the file, the model and the field.  The
keys, their defaults, units and ranges are those of :mod:`thesis1.model.schema`.

Validation builds the model's :class:`~thesis1.system.System` once (``Model.system``); the
stages use that same object.
"""

from __future__ import annotations

import math
import os
import re
import stat
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

from ..poles import missing_conjugate
from .errors import ModelError, did_you_mean
from .freq import FreqGrid, UnbalanceSettings, freq_settings
from .schema import (ANGLE_UNITS, CHECKS, COMMON_KEYS, DEFAULTS, DESIRED_FORMS, DIRECT_KEYS,
                     EXCLUSIVE, FIELD, FIELDS, FILMS, INTER_PARAMETERS, MAGNITUDE_LIMIT, METHODS,
                     OBSERVER_KEYS, ROTOR_FIELDS, ROTOR_KEYS, RUN_KEYS, SELECTIONS, SPECS_KEYS,
                     STATES, SYSTEM_KEYS, Rotor, RunSettings, Specs, format_pole,
                     method_not_applicable, parse_pole, poles_from_specs)

__all__ = ["Model", "build_model", "parse_models", "load_models", "select_models",
           "bundled_models_path", "read_models_bytes", "decode_models", "read_models_text",
           "MAX_FILE_BYTES"]

#: The largest models file thesis1 reads (64 MiB; the bundled file is 4 kB).
MAX_FILE_BYTES = 64 * 2 ** 20


@dataclass(frozen=True)
class Model:
    """One validated model: a rotor (INTER 1–8) or a general system (A, B), and its pole sets.

    ``pole_sets`` always holds the poles: the ones written, or those ``specs`` give
    (:func:`~thesis1.model.schema.poles_from_specs`).  ``system`` is the
    :class:`~thesis1.system.System` validation built (None for a Model made by hand); it takes
    no part in comparisons.
    """

    name: str
    pole_sets: tuple[tuple[complex, ...], ...]
    rotor: Rotor | None = None
    A: tuple[tuple[float, ...], ...] | None = None
    B: tuple[tuple[float, ...], ...] | None = None
    C: tuple[tuple[float, ...], ...] | None = None
    description: str = DEFAULTS["description"]
    selection: str = DEFAULTS["selection"]
    method: str = DEFAULTS["method"]
    numerical_output: bool = DEFAULTS["numerical_output"]
    graphical_output: bool = DEFAULTS["graphical_output"]
    plotter_output: bool = DEFAULTS["plotter_output"]
    run1: RunSettings = field(default_factory=RunSettings)
    run2: RunSettings = field(default_factory=RunSettings)
    direct_q: tuple[float, ...] | None = None
    direct_objective: str = FIELD["direct"].sub("objective").default
    desired_form: str = DEFAULTS["desired_form"]
    convention: str = DEFAULTS["convention"]
    specs: Specs | None = None
    observer_poles: tuple[complex, ...] | None = None
    observer_speed: float | None = None
    freq: FreqGrid | None = None                  # FREQ's grid (thesis1.model.freq)
    unbalance: UnbalanceSettings | None = None
    system: Any = field(default=None, compare=False, repr=False)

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

    @property
    def has_observer(self) -> bool:
        """Whether the model asks for an observer (``observer_poles`` or ``observer``)."""
        return self.observer_poles is not None or self.observer_speed is not None

    def observer_pole_sets(self) -> tuple[tuple[complex, ...], ...] | None:
        """The observer's poles for each pole set: ``observer_poles``, or each controller pole
        times ``observer.speed``; None without an observer."""
        if self.observer_poles is not None:
            return tuple(self.observer_poles for _ in self.pole_sets)
        if self.observer_speed is not None:
            return tuple(tuple(p * self.observer_speed for p in s) for s in self.pole_sets)
        return None

    def to_dict(self) -> dict[str, Any]:
        """The model as TOML-ready plain data (what :func:`parse_models` reads back).

        Keys at their default are left out, except those the schema marks ``written`` (the
        angle unit and the switches 13–15).  With specs, ``specs`` is written, not the poles.
        """
        d: dict[str, Any] = {}
        for f in FIELDS:
            value = _toml_of(self, f)
            if value is None:
                continue
            if f.default is not None and value == f.default and not f.written:
                continue
            d[f.key] = value
        return d

    def with_values(self, **changes: Any) -> "Model":
        """A new model with some TOML fields changed, validated exactly as a file would be.

        Giving one of ``poles``, ``pole_sets``, ``specs`` drops the others (likewise
        ``observer_poles`` and ``observer``); a value of None drops the key.  Raises
        :class:`ModelError` (naming the model and the field) and leaves ``self`` as it was.
        """
        d = self.to_dict()
        for key, value in changes.items():
            if value is None:
                d.pop(key, None)
            else:
                d[key] = value
        for group in EXCLUSIVE:
            given = [k for k in group if k in changes and changes[k] is not None]
            if given:
                for k in group:
                    if k not in given:
                        d.pop(k, None)
        return build_model(d, index=0)


def _rows(matrix) -> list[list[float]] | None:
    return None if matrix is None else [list(row) for row in matrix]


def _toml_of(model: Model, f) -> Any:
    """The value of model key ``f`` as TOML data, or None when the model has none."""
    if f.group == "rotor":
        return None if model.rotor is None else getattr(model.rotor, f.key)
    if f.kind == "matrix":
        return _rows(getattr(model, f.key))
    if f.key in ("poles", "pole_sets"):
        if model.specs is not None or (len(model.pole_sets) == 1) != (f.key == "poles"):
            return None
        sets = [[format_pole(p) for p in s] for s in model.pole_sets]
        return sets[0] if f.key == "poles" else sets
    if f.kind == "poles":
        poles = getattr(model, f.attribute)
        return None if poles is None else [format_pole(p) for p in poles]
    if f.kind == "table":
        holder = model if f.attribute == "" else getattr(model, f.attribute)
        if holder is None:
            return None
        t = {}
        for sub in f.keys:
            v = getattr(holder, sub.attribute)
            if v is None or (sub.default is not None and v == sub.default):
                continue
            t[sub.key] = list(v) if isinstance(v, tuple) else v
        return t or None
    return getattr(model, f.attribute)


class _Where:
    """Builds ModelErrors for one model."""

    def __init__(self, model: str):
        self.model = model

    def error(self, field: str | None, message: str) -> ModelError:
        return ModelError(message, model=self.model, field=field)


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


def _in_range(where: _Where, key: str, value: float, raw: Any, check: str | None,
              hint: str = "") -> float:
    """``value`` when it passes the schema's ``check``, else the range message."""
    if check is not None:
        test, message = CHECKS[check]
        if not test(value):
            raise where.error(key, f"{message}, got {raw!r}{hint}")
    return value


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


def _check_keys(where: _Where, table: Mapping[str, Any], allowed: Sequence[str],
                prefix: str = "") -> None:
    for key in table:
        if key not in allowed:
            raise where.error(f"{prefix}{key}", f"unknown key{did_you_mean(key, allowed)}")


def _table(where: _Where, key: str, value: Any, allowed: Sequence[str]) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise where.error(key, f"expected a table, got {_describe(value)}")
    _check_keys(where, value, allowed, prefix=f"{key}.")
    return value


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
    missing = missing_conjugate(poles)
    if missing is not None:
        raise where.error(key, f"not closed under conjugation: {format_pole(missing)} has no "
                               f"partner {format_pole(missing.conjugate())}")
    return tuple(poles)


def _run_settings(where: _Where, key: str, value: Any, n: int, outputs: int) -> RunSettings:
    value = _table(where, key, value, RUN_KEYS)
    dt = steps = x0 = ref = None
    if "dt" in value:
        dt = _in_range(where, f"{key}.dt", _number(where, f"{key}.dt", value["dt"]),
                       value["dt"], FIELD[key].sub("dt").check)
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


def _specs(where: _Where, value: Any, n: int) -> Specs:
    """``specs = { overshoot = …, settling_time = … }``: one damping and one speed."""
    value = _table(where, "specs", value, SPECS_KEYS)
    got: dict[str, float] = {}
    for f in FIELD["specs"].keys:
        if f.key in value:
            key = f"specs.{f.key}"
            got[f.key] = _in_range(where, key, _number(where, key, value[f.key]),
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


def _observer(where: _Where, raw: Mapping[str, Any], n: int, outputs: int
              ) -> tuple[tuple[complex, ...] | None, float | None]:
    """``observer_poles = [...]`` or ``observer = { speed = … }`` (not both; both need C)."""
    if "observer_poles" in raw and "observer" in raw:
        raise where.error("observer", "give either observer_poles or observer, not both")
    key = "observer_poles" if "observer_poles" in raw else "observer"
    if outputs == 0:
        raise where.error(key, "needs an output matrix C in the model (the observer "
                               "estimates x from y = C x)")
    if key == "observer_poles":
        poles = _pole_list(where, key, raw[key])
        if len(poles) != n:
            raise where.error(key, f"expected {n} poles (one per state), got {len(poles)}")
        return poles, None
    t = _table(where, key, raw[key], OBSERVER_KEYS)
    if "speed" not in t:
        raise where.error("observer.speed", "missing (the observer's poles are the "
                                            "controller's times speed)")
    speed = _in_range(where, "observer.speed", _number(where, "observer.speed", t["speed"]),
                      t["speed"], FIELD["observer"].sub("speed").check)
    return None, speed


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
        # The ranges, one kind at a time (positive, then non-negative, then [0, 1)).
        for check in CHECKS:
            for k in ROTOR_FIELDS:
                if FIELD[k].check == check:
                    _in_range(where, k, values[k], raw[k], check)
        rotor = Rotor(**values,
                      angle_unit=_choice(where, "angle_unit",
                                         raw.get("angle_unit", DEFAULTS["angle_unit"]),
                                         ANGLE_UNITS),
                      film=_choice(where, "film", raw.get("film", DEFAULTS["film"]), FILMS),
                      **_scaling(where, raw, values))
        n, m = 4, 2
    if "C" in raw:
        C = _matrix(where, "C", raw["C"], cols=n)
    outputs = len(C) if C is not None else 0

    if "poles" in raw and "pole_sets" in raw:
        raise where.error("pole_sets", "give either poles or pole_sets, not both")
    specs = None
    if "specs" in raw:
        other = next((k for k in ("poles", "pole_sets") if k in raw), None)
        if other is not None:
            raise where.error("specs", f"give either {other} or specs, not both")
        specs = _specs(where, raw["specs"], n)
        pole_sets = (poles_from_specs(specs, n),)
    elif "poles" in raw:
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

    kwargs: dict[str, Any] = {"specs": specs}
    if "description" in raw:
        if not isinstance(raw["description"], str):
            raise where.error("description", f"expected a string, got "
                                             f"{_describe(raw['description'])}")
        kwargs["description"] = raw["description"]
    if "selection" in raw:
        kwargs["selection"] = _choice(where, "selection", raw["selection"], SELECTIONS)
    if "method" in raw:
        kwargs["method"] = _choice(where, "method", raw["method"], METHODS)
    if "desired_form" in raw:
        kwargs["desired_form"] = _choice(where, "desired_form", raw["desired_form"],
                                         DESIRED_FORMS)
    if "convention" in raw:
        kwargs["convention"] = _choice(where, "convention", raw["convention"],
                                       FIELD["convention"].choices)
    for key in ("numerical_output", "graphical_output", "plotter_output"):
        if key in raw:
            kwargs[key] = _bool(where, key, raw[key])
    for key in ("run1", "run2"):
        if key in raw:
            kwargs[key] = _run_settings(where, key, raw[key], n, outputs)
    if "direct" in raw:
        d = _table(where, "direct", raw["direct"], DIRECT_KEYS)
        if "q" in d:
            q = _vector(where, "direct.q", d["q"], m)
            if not any(q):
                raise where.error("direct.q", "must not be all zeros")
            kwargs["direct_q"] = q
        if "objective" in d:
            kwargs["direct_objective"] = _choice(where, "direct.objective", d["objective"],
                                                 FIELD["direct"].sub("objective").choices)
    if "observer_poles" in raw or "observer" in raw:
        kwargs["observer_poles"], kwargs["observer_speed"] = _observer(where, raw, n, outputs)

    kwargs.update(freq_settings(name, raw, rotor is not None))
    model = Model(name=name, pole_sets=pole_sets, rotor=rotor, A=A, B=B, C=C, **kwargs)
    object.__setattr__(model, "system", _check_system(where, model))
    return model


def _scaling(where: _Where, raw: Mapping[str, Any], values: Mapping[str, float]
             ) -> dict[str, Any]:
    """A rotor's ``states`` and ``reference_frequency`` (eq. 3.13–3.14): ω must be positive,
    and without k_s the default √(k_s/M) is 0, so ω must then be given."""
    out: dict[str, Any] = {}
    if "states" in raw:
        out["states"] = _choice(where, "states", raw["states"], STATES)
    if "reference_frequency" in raw:
        w = _number(where, "reference_frequency", raw["reference_frequency"])
        _in_range(where, "reference_frequency", w, raw["reference_frequency"], "positive")
        out["reference_frequency"] = w
    elif out.get("states") == "nondimensional" and values["spring_stiffness"] == 0:
        raise where.error("reference_frequency", "missing: with spring_stiffness = 0 the "
                                                 "default ω = √(k_s/M) is 0; give ω in rad/s")
    return out


def _check_system(where: _Where, model: Model):
    """Build the model's System once and check what needs the numbers: A finite (a rotor's
    eq. 4.2 may overflow), B of full column rank, each pole set's characteristic polynomial
    within double precision, its count against n and n̄ (n poles of a partially controllable
    system must split between the two parts), and the method applicable."""
    import numpy as np

    system = _system(where, model)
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
        key = key_of(i)
        exponent = polynomial_exponent(poles)
        if exponent > POLYNOMIAL_LIMIT_EXPONENT:
            raise where.error(key, f"the characteristic polynomial of these poles overflows: "
                                   f"its coefficients reach about 1e{exponent:.0f}, beyond "
                                   f"1e{POLYNOMIAL_LIMIT_EXPONENT} (scale time, e.g. ms for s, "
                                   f"or give smaller poles)")
        if len(poles) in (n, n_bar):
            continue
        if n_bar < n:
            raise where.error(key, f"expected {n_bar} poles (the controllable part: "
                                   f"{n_bar} of {n} states) or {n}, got {len(poles)}")
        raise where.error(key, f"expected {n} poles (one per state), got {len(poles)}")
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


def _system(where: _Where, model: Model):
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


def parse_models(text: str, path: str | None = None) -> list[Model]:
    """Validate a TOML document of ``[[model]]`` tables (a leading UTF-8 BOM is skipped)."""
    if text.startswith("\ufeff"):
        text = text[1:]
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        msg = str(e)
        line = None
        m = re.search(r"\(at line (\d+), column (\d+)\)", msg)
        if m:
            line = int(m.group(1))
            msg = msg[: m.start()].strip() + f" (column {m.group(2)})"
        elif "(at end of document)" in msg:
            line = max(1, len(text.splitlines()))
        raise ModelError(f"TOML syntax error: {msg}", path=path, line=line) from None
    except RecursionError:
        raise ModelError("TOML syntax error: arrays or inline tables nested too deeply to "
                         "read (hundreds of levels)", path=path) from None
    unknown = [k for k in doc if k != "model"]
    if unknown:
        raise ModelError(f"unknown top-level key{did_you_mean(unknown[0], ['model'])} (models go "
                         f"in [[model]] tables)", path=path, field=unknown[0])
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


_KINDS = ((stat.S_ISFIFO, "a named pipe (FIFO)"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


def read_models_bytes(path: str | Path) -> bytes:
    """The bytes of a models file, read safely.

    Refused without reading: what is not a regular file (a FIFO would hang, ``/dev/zero``
    never ends) and files larger than :data:`MAX_FILE_BYTES`.  Raises :class:`ModelError`
    naming the file.
    """
    where = str(path)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(path, flags)        # O_NONBLOCK: opening a FIFO does not wait for a writer
    except FileNotFoundError:
        raise ModelError("no such file", path=where) from None
    except IsADirectoryError:
        raise ModelError("is a directory, not a models file", path=where) from None
    except OSError as e:
        raise ModelError(f"cannot read: {e.strerror or e}", path=where) from None
    chunks: list[bytes] = []
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise ModelError("is a directory, not a models file", path=where)
        if not stat.S_ISREG(st.st_mode):
            kind = next((k for test, k in _KINDS if test(st.st_mode)), "something else")
            raise ModelError(f"is not a regular file: it is {kind}; nothing was read",
                             path=where)
        if st.st_size > MAX_FILE_BYTES:
            raise ModelError(_too_large(st.st_size), path=where)
        size = 0
        while True:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            size += len(chunk)
            if size > MAX_FILE_BYTES:          # it grew while being read
                raise ModelError(_too_large(size), path=where)
            chunks.append(chunk)
    except OSError as e:
        raise ModelError(f"cannot read: {e.strerror or e}", path=where) from None
    finally:
        os.close(fd)
    return b"".join(chunks)


def decode_models(data: bytes, path: str | None = None) -> str:
    """The text of a models file's bytes: UTF-8 (a BOM skipped), newlines as Python's text
    mode reads them; a file in UTF-16 is named as such.  Raises :class:`ModelError`."""
    return _decode(data, path).replace("\r\n", "\n").replace("\r", "\n")


def read_models_text(path: str | Path) -> str:
    """The text of a models file (:func:`read_models_bytes`, :func:`decode_models`)."""
    return decode_models(read_models_bytes(path), str(path))


def _too_large(size: int) -> str:
    return (f"is {size / 2 ** 20:.1f} MB, larger than the {MAX_FILE_BYTES // 2 ** 20} MB a "
            f"models file may have; nothing was read")


def _decode(data: bytes, where: str | None) -> str:
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    elif data[:2] in (b"\xff\xfe", b"\xfe\xff") and _is_utf16(data, "utf-16"):
        raise ModelError("is UTF-16; save it as UTF-8", path=where)
    elif b"\x00" in data[:4096] and len(data) % 2 == 0 and any(
            _is_utf16(data, e) for e in ("utf-16-le", "utf-16-be")):
        raise ModelError("is UTF-16; save it as UTF-8", path=where)     # without a BOM
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ModelError(f"cannot read: {e}", path=where) from None


def _is_utf16(data: bytes, encoding: str) -> bool:
    """Whether ``data`` is text in UTF-16 (``encoding``): it decodes, and most of it is ASCII
    (a models file is keys, numbers and brackets)."""
    try:
        text = data.decode(encoding)
    except UnicodeDecodeError:
        return False
    return bool(text) and sum("\t" <= c < "\x80" for c in text) >= len(text) / 2


def load_models(path: str | Path) -> list[Model]:
    """Read and validate a models file.  Raises :class:`ModelError` naming the file."""
    return parse_models(read_models_text(path), str(path))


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
    here = Path(__file__).resolve().parent.parent
    source = here.parent / "data" / "models.toml"
    if source.is_file():
        return source
    from importlib.resources import files

    return Path(str(files("thesis1.data").joinpath("models.toml")))
