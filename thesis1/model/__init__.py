"""The model layer, and the one place its names are imported from: TOML ↔ validated models.

* :mod:`~thesis1.model.schema` — every key of a ``[[model]]`` table declared once (name, kind,
  default, unit, INTER number and label, range), the value types (:class:`Rotor`,
  :class:`RunSettings`, :class:`Specs`) and the pole syntax; the named choices
  (:data:`METHODS`, :data:`DESIRED_FORMS`, …) come from :mod:`thesis1.choices`;
* :mod:`~thesis1.model.load` — a models file read, parsed and validated (:func:`load_models`),
  one :class:`ModelError` line per problem (:mod:`~thesis1.model.errors`), from
  :mod:`~thesis1.model.read` (the bytes: size, special files, encodings),
  :mod:`~thesis1.model.model` (the :class:`Model`, and :func:`build_model` from a table) and
  :mod:`~thesis1.model.validate` (the validators); each model's
  :class:`~thesis1.system.System` built once — or, with ``systems=False``, the fields alone
  checked without numpy and the System built later by :func:`with_system` (the app's start,
  whose full check of the file runs in another process);
* :mod:`~thesis1.model.store` — saving edited models back into their file, layout kept, never
  cut (:func:`save_models`, :func:`updated_text`; loaded on first use, it needs tomlkit), by
  :mod:`~thesis1.model.merge` (the three-way merge) and :mod:`~thesis1.model.toml_edit`.

``from thesis1.model import load_models, Model, ModelError, METHODS`` — there is no other path.
"""

from .errors import ModelError, did_you_mean, nearest
from .load import (bundled_models_path, complete_models, load_models, parse_models,
                   select_models)
from .model import Model, build_model, with_system
from .read import MAX_FILE_BYTES, decode_models, read_models_bytes, read_models_text
from .schema import (ANGLE_UNITS, COMMON_KEYS, CONVENTIONS, DEFAULTS, DESIRED_FORMS,
                     DIRECT_KEYS, DIRECT_OBJECTIVES, FIELD, FIELDS, FILMS, INTER_PARAMETERS,
                     INTER_SWITCHES, MAGNITUDE_LIMIT, METHODS, OBSERVER_KEYS, POSITIVE_FIELDS,
                     ROTOR_FIELDS, ROTOR_KEYS, RUN_KEYS, SELECTIONS, SPECS_KEYS, SYSTEM_KEYS,
                     Field, Rotor, RunSettings, Specs, format_pole, method_not_applicable,
                     parse_pole, poles_from_specs, rise_time_factor)

#: The saving functions, imported from :mod:`~thesis1.model.store` when first asked for.
_STORE = ("updated_text", "save_models", "new_document")

__all__ = [
    "ModelError", "did_you_mean", "nearest",
    "MAX_FILE_BYTES", "Model", "build_model", "bundled_models_path", "complete_models",
    "decode_models",
    "load_models", "parse_models", "read_models_bytes", "read_models_text", "select_models",
    "with_system",
    "ANGLE_UNITS", "COMMON_KEYS", "CONVENTIONS", "DEFAULTS", "DESIRED_FORMS", "DIRECT_KEYS",
    "DIRECT_OBJECTIVES", "FIELD", "FIELDS", "FILMS", "INTER_PARAMETERS", "INTER_SWITCHES",
    "MAGNITUDE_LIMIT", "METHODS", "OBSERVER_KEYS", "POSITIVE_FIELDS", "ROTOR_FIELDS",
    "ROTOR_KEYS", "RUN_KEYS", "SELECTIONS", "SPECS_KEYS", "SYSTEM_KEYS", "Field", "Rotor",
    "RunSettings", "Specs", "format_pole", "method_not_applicable", "parse_pole",
    "poles_from_specs", "rise_time_factor", *_STORE,
]


def __getattr__(name: str):
    if name in _STORE:
        from . import store

        return getattr(store, name)
    raise AttributeError(f"module 'thesis1.model' has no attribute {name!r}")
