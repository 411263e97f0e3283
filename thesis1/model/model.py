"""The :class:`Model`: one validated model, and :func:`build_model`, which makes one from a
``[[model]]`` table.

A *model* is what THESIS1's INTER menu collects, generalised: either a rotor on squeeze-film
bearings (INTER parameters 1–8, from which ABMAT builds A and B) or a general system given by its
matrices A, B (and optionally C).  Either way it carries one or more desired pole sets (INTER
parameters 9–12, generalised to any conjugate-closed list, or given as step-response
specifications) and the three output switches (INTER 13–15).

:func:`build_model` checks everything a user can get wrong, before anything is run, with the
validators of :mod:`thesis1.model.validate`; the keys, their defaults, units and ranges are those
of :mod:`thesis1.model.schema`.  Validation builds the model's :class:`~thesis1.system.System`
once (``Model.system``; :func:`with_system` when the fields were checked first, without numpy);
the stages use that same object.  ``Model.to_dict`` is the way back to
TOML-ready data.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import Any, Mapping

from . import validate as check
from .errors import ModelError
from .freq import FreqGrid, UnbalanceSettings, freq_settings
from .schema import LQR_KEYS
from .schema import (ANGLE_UNITS, CHECKS, COMMON_KEYS, DEFAULTS, DESIRED_FORMS, DIRECT_KEYS,
                     EXCLUSIVE, FIELD, FIELDS, FILMS, METHODS, ROTOR_FIELDS, ROTOR_KEYS,
                     SELECTIONS, SYSTEM_KEYS, Rotor, RunSettings, Specs, format_pole,
                     poles_from_specs)

__all__ = ["Model", "build_model", "with_system"]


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
    lqr_Q: tuple | None = None                    # method lqr: as written (rows, or a diagonal)
    lqr_R: tuple | None = None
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


def build_model(raw: Mapping[str, Any], index: int, systems: bool = True) -> Model:
    """Validate one ``[[model]]`` table.  Raises :class:`ModelError` without the file name.

    ``systems=False`` leaves out what needs the numbers (:func:`~thesis1.model.validate.
    check_system`, and numpy with it): the model's fields are checked, ``system`` stays None
    until :func:`with_system`.  Only for a file whose every check is known to pass."""
    label = f"#{index + 1}"
    if not isinstance(raw, Mapping):
        raise ModelError(f"expected a table, got {check.describe(raw)}", model=label)
    name = raw.get("name")
    if name is None:
        # a misspelt key is the likelier mistake: "nmae: unknown key (did you mean 'name'?)"
        check.check_keys(check.Where(label), raw, COMMON_KEYS + ROTOR_KEYS + SYSTEM_KEYS)
        raise ModelError("missing (every model needs a name)", model=label, field="name")
    if not isinstance(name, str) or not name.strip():
        raise ModelError(f"expected a non-empty string, got {check.describe(name)}",
                         model=label, field="name")
    where = check.Where(name)

    is_rotor = any(k in raw for k in ROTOR_KEYS)
    is_system = any(k in raw for k in SYSTEM_KEYS)
    if is_rotor and is_system:
        key = next(k for k in SYSTEM_KEYS if k in raw)
        raise where.error(key, "a model is either a rotor (land_length …) or a system (A, B), "
                               "not both")
    allowed = COMMON_KEYS + (SYSTEM_KEYS if is_system else ROTOR_KEYS)
    check.check_keys(where, raw, COMMON_KEYS + ROTOR_KEYS + SYSTEM_KEYS)
    check.check_keys(where, raw, allowed)

    rotor = A = B = C = None
    if is_system:
        for key in SYSTEM_KEYS:
            if key not in raw:
                raise where.error(key, "missing (a general system needs both A and B)")
        A = check.matrix(where, "A", raw["A"])
        n = len(A)
        if len(A[0]) != n:
            raise where.error("A", f"must be square, got {n}×{len(A[0])}")
        B = check.matrix(where, "B", raw["B"], rows=n)
        m = len(B[0])
    else:
        missing = [k for k in ROTOR_FIELDS if k not in raw]
        if missing:
            if len(missing) == len(ROTOR_FIELDS):
                raise where.error(None, "no system: give the rotor parameters (land_length, "
                                        "radius, …) or the matrices A and B")
            raise where.error(missing[0], "missing (a rotor needs INTER parameters 1–8: "
                                          + ", ".join(ROTOR_FIELDS) + ")")
        values = {k: check.number(where, k, raw[k]) for k in ROTOR_FIELDS}
        # The ranges, one kind at a time (positive, then non-negative, then [0, 1)).
        for rule in CHECKS:
            for k in ROTOR_FIELDS:
                if FIELD[k].check == rule:
                    check.in_range(where, k, values[k], raw[k], rule)
        rotor = Rotor(**values,
                      angle_unit=check.choice(where, "angle_unit",
                                              raw.get("angle_unit", DEFAULTS["angle_unit"]),
                                              ANGLE_UNITS),
                      film=check.choice(where, "film", raw.get("film", DEFAULTS["film"]),
                                        FILMS),
                      **check.scaling(where, raw, values))
        n, m = 4, 2
    if "C" in raw:
        C = check.matrix(where, "C", raw["C"], cols=n)
    outputs = len(C) if C is not None else 0

    if "poles" in raw and "pole_sets" in raw:
        raise where.error("pole_sets", "give either poles or pole_sets, not both")
    specs = None
    if "specs" in raw:
        other = next((k for k in ("poles", "pole_sets") if k in raw), None)
        if other is not None:
            raise where.error("specs", f"give either {other} or specs, not both")
        specs = check.specs(where, raw["specs"], n)
        pole_sets = (poles_from_specs(specs, n),)
    elif "poles" in raw:
        pole_sets = (check.pole_list(where, "poles", raw["poles"]),)
    elif "pole_sets" in raw:
        sets = raw["pole_sets"]
        if not isinstance(sets, (list, tuple)) or not sets or not all(
                isinstance(s, (list, tuple)) for s in sets):
            raise where.error("pole_sets", f"expected a list of pole lists, got "
                                           f"{check.describe(sets)}")
        pole_sets = tuple(check.pole_list(where, f"pole_sets[{i}]", s)
                          for i, s in enumerate(sets))
    else:
        raise where.error("poles", "missing (give the desired poles: poles = [...] or "
                                   "pole_sets = [[...], ...])")

    kwargs: dict[str, Any] = {"specs": specs}
    if "description" in raw:
        if not isinstance(raw["description"], str):
            raise where.error("description", f"expected a string, got "
                                             f"{check.describe(raw['description'])}")
        kwargs["description"] = raw["description"]
    if "selection" in raw:
        kwargs["selection"] = check.choice(where, "selection", raw["selection"], SELECTIONS)
    if "method" in raw:
        kwargs["method"] = check.choice(where, "method", raw["method"], METHODS)
    if "desired_form" in raw:
        kwargs["desired_form"] = check.choice(where, "desired_form", raw["desired_form"],
                                              DESIRED_FORMS)
    if "convention" in raw:
        kwargs["convention"] = check.choice(where, "convention", raw["convention"],
                                            FIELD["convention"].choices)
    for key in ("numerical_output", "graphical_output", "plotter_output"):
        if key in raw:
            kwargs[key] = check.boolean(where, key, raw[key])
    for key in ("run1", "run2"):
        if key in raw:
            kwargs[key] = check.run_settings(where, key, raw[key], n, outputs)
    if "direct" in raw:
        d = check.table(where, "direct", raw["direct"], DIRECT_KEYS)
        if "q" in d:
            q = check.vector(where, "direct.q", d["q"], m)
            if not any(q):
                raise where.error("direct.q", "must not be all zeros")
            kwargs["direct_q"] = q
        if "objective" in d:
            kwargs["direct_objective"] = check.choice(where, "direct.objective",
                                                      d["objective"],
                                                      FIELD["direct"].sub("objective").choices)
    if "lqr" in raw:
        t = check.table(where, "lqr", raw["lqr"], LQR_KEYS)
        for key, size in (("Q", n), ("R", m)):
            if key in t:
                kwargs[f"lqr_{key}"] = check.weights(where, f"lqr.{key}", t[key], size)
    if "observer_poles" in raw or "observer" in raw:
        kwargs["observer_poles"], kwargs["observer_speed"] = check.observer(where, raw, n,
                                                                            outputs)

    kwargs.update(freq_settings(name, raw, rotor is not None))
    model = Model(name=name, pole_sets=pole_sets, rotor=rotor, A=A, B=B, C=C, **kwargs)
    return with_system(model) if systems else model


def with_system(model: Model) -> Model:
    """``model`` with its System (built and checked by :func:`~thesis1.model.validate.
    check_system`, as validation does) when it has none yet: the second half of
    ``build_model(…, systems=False)``.  The same object is returned."""
    with _SYSTEM_LOCK:                  # two workers asking for it: built once
        if model.system is None:
            object.__setattr__(model, "system",
                               check.check_system(check.Where(model.name), model))
    return model


_SYSTEM_LOCK = threading.Lock()


