"""What the user typed on a menu row, read as model values: a number, a pole list, a set of
specifications, a TOML value, a RUN setting.  The readings stay close to the text (a token that
is not a number is passed on as typed): the model's validation says what is wrong with it.

Plain module: no Textual import.
"""

from __future__ import annotations

import math
import tomllib
from typing import Any

from ..model import Model, ModelError

__all__ = ["parse_number", "tokens", "parse_pole_list", "is_specs", "parse_specs",
           "is_pole_list", "run_value", "matrix_or_none", "poles_or_none", "speed_or_none",
           "toml_or_none"]


def matrix_or_none(model: Model, field: str, text: str) -> dict[str, Any]:
    body = text.strip()
    if not body or body.lower() == "none":
        return {field: None}
    try:
        value = tomllib.loads("value = " + body)["value"]
    except tomllib.TOMLDecodeError:
        raise ModelError(f"expected a matrix as a list of rows like [[1, 0, 0, 0]], got "
                         f"{body!r}", model=model.name, field=field) from None
    return {field: value}


def poles_or_none(model: Model, field: str, text: str) -> dict[str, Any]:
    body = text.strip()
    if not body or body.lower() == "none":
        return {field: None}
    return {field: parse_pole_list(body)}


def speed_or_none(model: Model, field: str, text: str) -> dict[str, Any]:
    body = text.strip()
    if not body or body.lower() == "none":
        return {"observer": None}
    return {"observer": {"speed": parse_number(model, "observer.speed", body)}}


def toml_or_none(model: Model, field: str, text: str) -> dict[str, Any]:
    """What was typed as a TOML value (``{ from = 1, to = 1e4, points = 400 }``, ``1e-5``, a
    bare word for a choice); empty or "none" removes the key.  The engine validates it."""
    body = text.strip()
    if not body or body.lower() == "none":
        return {field: None}
    return {field: _inline_value(model, field, body)}


def _inline_value(model: Model, field: str, body: str) -> Any:
    try:
        return tomllib.loads("value = " + body)["value"]
    except tomllib.TOMLDecodeError:
        if body.replace("_", "").isalnum():
            return body                       # a bare word: the engine checks the choice
        raise ModelError(f"expected a TOML value like {_EXAMPLES.get(field, '1.0')}, got "
                         f"{body!r}", model=model.name, field=field) from None


_EXAMPLES = {
    "states": '"nondimensional"',
    "reference_frequency": "141.4",
    "freq": "{ from = 1, to = 1e4, points = 400 }",
    "unbalance": "{ mass_eccentricity = 1e-5 }",
}


def parse_number(model: Model, field: str, text: str) -> float:
    try:
        v = float(text.strip())
    except ValueError:
        raise ModelError(f"expected a number, got {text.strip()!r}", model=model.name,
                         field=field) from None
    if not math.isfinite(v):
        raise ModelError(f"must be finite, got {text.strip()!r}", model=model.name, field=field)
    return v


def tokens(text: str) -> list[str]:
    body = text.strip()
    if body.startswith("[") and body.endswith("]"):
        body = body[1:-1]
    parts = body.replace(";", ",").split(",")
    if len(parts) == 1:
        parts = body.split()
    return [t.strip().strip("\"'") for t in parts if t.strip().strip("\"'")]


def parse_pole_list(text: str) -> list[Any]:
    """ "-1+0.5j, -1-0.5j, -1.25" → ["-1+0.5j", "-1-0.5j", -1.25]: a number where a token is
    one, else the token as typed (the engine parses it or says what is wrong with it)."""
    out: list[Any] = []
    for token in tokens(text):
        try:
            out.append(float(token))
        except ValueError:
            out.append(token)
    return out


def is_specs(text: str) -> bool:
    """Whether what was typed on a pole row is a set of specifications, not poles."""
    body = text.strip().lstrip("{").strip()
    return "=" in body and body[:1].isalpha()       # key = value: the engine names a bad key


def parse_specs(model: Model, text: str) -> dict[str, Any]:
    """ "overshoot = 0.1, settling_time = 4" (or TOML's inline-table form) → a specs table; the
    engine validates the keys and values as it does a file's."""
    body = text.strip()
    if not body.startswith("{"):
        body = "{" + body + "}"
    try:
        table = tomllib.loads("specs = " + body.replace(";", ","))["specs"]
    except tomllib.TOMLDecodeError:
        raise ModelError(f"expected specifications like overshoot = 0.1, settling_time = 4, got "
                         f"{text.strip()!r}", model=model.name, field="specs") from None
    return dict(table)


def is_pole_list(text: str) -> bool:
    """Whether what was typed on one of rows 9–12 is a whole pole list, not one number."""
    body = text.strip()
    try:
        float(body)
        return False
    except ValueError:
        pass
    return any(c in body for c in ",;[]j") or len(body.split()) > 1


def _vector(text: str) -> list[Any] | None:
    return parse_pole_list(text) or None


def run_value(key: str, text: str) -> Any:
    body = text.strip()
    if not body:
        return None
    if key in ("x0", "reference"):
        return _vector(body)
    if key == "steps":
        try:
            return int(body)
        except ValueError:
            pass
    try:
        return float(body)
    except ValueError:
        return body
