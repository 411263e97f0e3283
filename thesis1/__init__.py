"""thesis1: THESIS1 (1988) — state-feedback pole placement for a rigid rotor on squeeze-film
bearings, by the multi-input controllable companion form — as a general Python tool.

The scripting API::

    from thesis1 import load_models, run
    models = load_models("data/models.toml")
    result = run(models[2], pole_set=2)         # Model III, second desired set
    result["GAIN"].K                            # the gain of u = K x + v
    result["COE"].max_pole_error                # how well A + B K places the poles

Names are imported lazily so that ``thesis1 --help`` loads nothing numeric.
"""

__version__ = "0.1.0"

_EXPORTS = {
    "load_models": "model", "parse_models": "model", "Model": "model", "Rotor": "model",
    "ModelError": "model", "bundled_models_path": "model",
    "run": "stages", "run_all": "stages", "Run": "stages", "Context": "stages",
    "PIPELINE": "stages", "STAGE_NAMES": "stages", "System": "system",
}

__all__ = sorted(_EXPORTS) + ["__version__"]


def __getattr__(name):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'thesis1' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f"thesis1.{module}"), name)
    globals()[name] = value
    return value
