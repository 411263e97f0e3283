"""TOML → validated model objects, and the one error type of bad input.

The model layer lives in :mod:`thesis1.model` (schema, load, store); this module re-exports its
names so that ``from thesis1.models import ...`` keeps working.
"""

from .model.errors import ModelError, did_you_mean
from .model.load import (MAX_FILE_BYTES, Model, build_model, bundled_models_path,
                         decode_models, load_models, parse_models, read_models_bytes,
                         read_models_text, select_models)
from .model.schema import (ANGLE_UNITS, COMMON_KEYS, DEFAULTS, DESIRED_FORMS, DIRECT_KEYS,
                           FIELD, FIELDS, FILMS, INTER_PARAMETERS, INTER_SWITCHES,
                           MAGNITUDE_LIMIT, METHODS, OBSERVER_KEYS, POSITIVE_FIELDS,
                           ROTOR_FIELDS, ROTOR_KEYS, RUN_KEYS, SELECTIONS, SPECS_KEYS,
                           SYSTEM_KEYS, Field, Rotor, RunSettings, Specs, format_pole,
                           parse_pole, poles_from_specs, rise_time_factor)

__all__ = [
    "ModelError", "did_you_mean",
    "MAX_FILE_BYTES", "Model", "build_model", "bundled_models_path", "decode_models",
    "load_models", "parse_models", "read_models_bytes", "read_models_text", "select_models",
    "ANGLE_UNITS", "COMMON_KEYS", "DEFAULTS", "DESIRED_FORMS", "DIRECT_KEYS", "FIELD", "FIELDS",
    "FILMS", "INTER_PARAMETERS", "INTER_SWITCHES", "MAGNITUDE_LIMIT", "METHODS", "OBSERVER_KEYS",
    "POSITIVE_FIELDS", "ROTOR_FIELDS", "ROTOR_KEYS", "RUN_KEYS", "SELECTIONS", "SPECS_KEYS",
    "SYSTEM_KEYS", "Field", "Rotor", "RunSettings", "Specs", "format_pole", "parse_pole",
    "poles_from_specs", "rise_time_factor",
]
