"""The FREQ stage's keys of a ``[[model]]`` table, validated on their own (so the loader only
calls :func:`freq_settings`):

* ``freq = { from = 1.0, to = 1e4, points = 400 }`` — the log grid of ω (rad/s);
* ``unbalance = { mass_eccentricity = 1e-5, speeds = { from, to, points } }`` — a rotor's
  mass unbalance m·e (kg·m) and the speeds Ω (rad/s) of its response (default: FREQ's grid).

Plain module: no numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

from .errors import ModelError, describe, did_you_mean, shorten
from .schema import MAGNITUDE_LIMIT

__all__ = ["FreqGrid", "UnbalanceSettings", "freq_settings", "MAX_POINTS", "GRID_KEYS",
           "UNBALANCE_KEYS"]

#: The most points a grid may have (each is O(n²) work a loop on its Schur form; the JSON holds
#: them all).
MAX_POINTS = 100_000
GRID_KEYS = ("from", "to", "points")
UNBALANCE_KEYS = ("mass_eccentricity", "speeds")


@dataclass(frozen=True)
class FreqGrid:
    """A logarithmic grid: ``points`` frequencies from ``start`` to ``stop`` (rad/s)."""

    start: float
    stop: float
    points: int

    def as_dict(self) -> dict[str, Any]:
        return {"from": self.start, "to": self.stop, "points": self.points}


@dataclass(frozen=True)
class UnbalanceSettings:
    """A rotor's mass unbalance m·e (kg·m) and the speeds of its response (None: FREQ's)."""

    mass_eccentricity: float
    speeds: FreqGrid | None = None

    @property
    def speeds_table(self) -> dict[str, Any] | None:
        """``speeds`` as the file holds it (for ``Model.to_dict``)."""
        return None if self.speeds is None else self.speeds.as_dict()


def _positive(model: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ModelError(f"expected a number, got {describe(value)}", model=model, field=key)
    try:
        v = float(value)
    except OverflowError:
        v = math.inf
    if not (math.isfinite(v) and abs(v) <= MAGNITUDE_LIMIT):
        raise ModelError(f"must be finite and at most {MAGNITUDE_LIMIT:g}, got {describe(value)}",
                         model=model, field=key)
    if not v > 0:
        raise ModelError(f"must be positive, got {describe(value)}", model=model, field=key)
    return v


def _table(model: str, key: str, value: Any, allowed: tuple[str, ...]) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise ModelError(f"expected a table, got {describe(value)}", model=model, field=key)
    for k in value:
        if k not in allowed:
            raise ModelError(f"unknown key{did_you_mean(shorten(k), allowed)}",
                             model=model, field=f"{key}.{shorten(k)}")
    return value


def _grid(model: str, key: str, value: Any) -> FreqGrid:
    t = _table(model, key, value, GRID_KEYS)
    for k in GRID_KEYS:
        if k not in t:
            raise ModelError("missing (a grid needs from, to and points)", model=model,
                             field=f"{key}.{k}")
    start = _positive(model, f"{key}.from", t["from"])
    stop = _positive(model, f"{key}.to", t["to"])
    if not stop > start:
        raise ModelError(f"must be greater than from = {t['from']!r}, got {t['to']!r}",
                         model=model, field=f"{key}.to")
    p = t["points"]
    if isinstance(p, bool) or not isinstance(p, int) or not 2 <= p <= MAX_POINTS:
        raise ModelError(f"expected a whole number from 2 to {MAX_POINTS}, got "
                         f"{describe(p)}", model=model, field=f"{key}.points")
    return FreqGrid(start, stop, p)


def freq_settings(model: str, raw: Mapping[str, Any], is_rotor: bool) -> dict[str, Any]:
    """The Model keyword arguments ``freq`` and ``unbalance`` of one ``[[model]]`` table
    (those given).  Raises :class:`ModelError` naming the model and the field."""
    out: dict[str, Any] = {}
    if "freq" in raw:
        out["freq"] = _grid(model, "freq", raw["freq"])
    if "unbalance" in raw:
        if not is_rotor:
            raise ModelError("a mass unbalance needs a rotor (land_length …): a general "
                             "system has no rotating mass", model=model, field="unbalance")
        t = _table(model, "unbalance", raw["unbalance"], UNBALANCE_KEYS)
        if "mass_eccentricity" not in t:
            raise ModelError("missing (the unbalance m·e in kg·m)", model=model,
                             field="unbalance.mass_eccentricity")
        me = _positive(model, "unbalance.mass_eccentricity", t["mass_eccentricity"])
        speeds = _grid(model, "unbalance.speeds", t["speeds"]) if "speeds" in t else None
        out["unbalance"] = UnbalanceSettings(me, speeds)
    return out
