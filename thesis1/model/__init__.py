"""The model layer: TOML ↔ validated :class:`Model` objects.

* :mod:`~thesis1.model.schema` — every key of a ``[[model]]`` table declared once (name, kind,
  default, unit, INTER number and label, range), the value types (:class:`Rotor`,
  :class:`RunSettings`, :class:`Specs`) and the pole syntax;
* :mod:`~thesis1.model.load` — reading and validating a models file (:func:`load_models`), one
  :class:`ModelError` line per problem; each model's :class:`~thesis1.system.System` built once;
* :mod:`~thesis1.model.store` — saving edited models back into their file, layout kept.

``thesis1.models`` and ``thesis1.store`` re-export these names.
"""

from .errors import ModelError, did_you_mean
from .load import (MAX_FILE_BYTES, Model, build_model, bundled_models_path, decode_models,
                   load_models, parse_models, read_models_bytes, read_models_text,
                   select_models)
from .schema import (DEFAULTS, DESIRED_FORMS, FIELD, FIELDS, INTER_PARAMETERS, INTER_SWITCHES,
                     MAGNITUDE_LIMIT, METHODS, Field, Rotor, RunSettings, Specs, format_pole,
                     parse_pole, poles_from_specs, rise_time_factor)

__all__ = ["ModelError", "did_you_mean", "Model", "Rotor", "RunSettings", "Specs", "Field",
           "FIELDS", "FIELD", "DEFAULTS", "METHODS", "DESIRED_FORMS", "INTER_PARAMETERS",
           "INTER_SWITCHES", "MAGNITUDE_LIMIT", "MAX_FILE_BYTES", "build_model", "parse_models",
           "load_models", "read_models_bytes", "read_models_text", "decode_models",
           "select_models", "bundled_models_path", "format_pole", "parse_pole",
           "poles_from_specs", "rise_time_factor"]
