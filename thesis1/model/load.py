"""A models file → validated :class:`~thesis1.model.model.Model` objects: the orchestration.

:func:`load_models` reads the file (:mod:`thesis1.model.read`), parses the TOML and builds each
``[[model]]`` table (:func:`~thesis1.model.model.build_model`), names unique; every problem is
one :class:`~thesis1.model.errors.ModelError` line naming the file, the model and the field.
:func:`select_models` picks models by name; :func:`bundled_models_path` finds data/models.toml.
"""

from __future__ import annotations

import re
import sys
import tomllib
from pathlib import Path
from typing import Sequence

from .errors import ModelError, did_you_mean, shorten
from .model import Model, build_model, with_system
from .read import read_models_text
from .schema import MAGNITUDE_LIMIT

__all__ = ["parse_models", "load_models", "complete_models", "select_models",
           "bundled_models_path"]


def parse_models(text: str, path: str | None = None, systems: bool = True) -> list[Model]:
    """Validate a TOML document of ``[[model]]`` tables (a leading UTF-8 BOM is skipped);
    ``systems=False``: without what needs the numbers (:func:`build_model`)."""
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
    except ValueError:                 # int() refuses more than sys.get_int_max_str_digits()
        m = re.search(r"\d{%d,}" % (sys.get_int_max_str_digits() + 1), text)
        line = text.count("\n", 0, m.start()) + 1 if m else None
        digits = f"of {len(m.group())} digits " if m else ""
        raise ModelError(f"an integer {digits}is out of range (a number must be at most "
                         f"{MAGNITUDE_LIMIT:g} in magnitude)", path=path, line=line) from None
    unknown = [k for k in doc if k != "model"]
    if unknown:
        raise ModelError(f"unknown top-level key{did_you_mean(unknown[0], ['model'])} (models go "
                         f"in [[model]] tables)", path=path, field=shorten(unknown[0]))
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
            model = build_model(raw, i, systems)
        except ModelError as e:
            raise e.located(path) from None
        if model.name in seen:
            raise ModelError("duplicate model name", path=path, model=model.name, field="name")
        seen.add(model.name)
        models.append(model)
    return models


def load_models(path: str | Path, systems: bool = True) -> list[Model]:
    """Read and validate a models file.  Raises :class:`ModelError` naming the file.
    ``systems=False``: without what needs the numbers (:func:`build_model`)."""
    return parse_models(read_models_text(path), str(path), systems)


def complete_models(models: Sequence[Model], path: str | None = None) -> list[Model]:
    """The rest of the check of ``load_models(path, systems=False)``'s models: each one's System
    built and checked (:func:`with_system`), in file order — so the first problem raised is the
    one :func:`load_models` raises for that file (its fields and names have passed: what is
    left to fail is the first model's check that needs the numbers)."""
    for model in models:
        try:
            with_system(model)
        except ModelError as e:
            raise e.located(path) from None
    return list(models)


def select_models(models: Sequence[Model], names: Sequence[str] | None,
                  path: str | None = None) -> list[Model]:
    """The models named (all when ``names`` is empty), or an error naming the missing one."""
    if not names:
        return list(models)
    by_name = {m.name: m for m in models}
    out = []
    for name in names:
        if name not in by_name:
            raise ModelError(f"no model named {shorten(repr(name))} (models: "
                             f"{_names_text(list(by_name))}){did_you_mean(name, list(by_name))}",
                             path=path, field="--model")
        out.append(by_name[name])
    return out


#: A message lists at most this many model names.
_LISTED = 10


def _names_text(names: Sequence[str]) -> str:
    """The model names of a file as a message lists them: the first :data:`_LISTED`, each
    shortened, and how many more."""
    text = ", ".join(shorten(n) for n in names[:_LISTED])
    return text + (f", … ({len(names) - _LISTED} more)" if len(names) > _LISTED else "")


def bundled_models_path() -> Path:
    """data/models.toml: in the source tree, or where ``pip install`` put it."""
    here = Path(__file__).resolve().parent.parent
    source = here.parent / "data" / "models.toml"
    if source.is_file():
        return source
    from importlib.resources import files

    return Path(str(files("thesis1.data").joinpath("models.toml")))
