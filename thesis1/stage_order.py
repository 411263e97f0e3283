"""THESIS1's stages by name, in its order (the main program of Appendix III), and which of them
apply to a model: plain Python, so that the app's first frame shows the stage bar without the
engine (:mod:`thesis1.stages`, which pairs each name with its function and re-exports these)
and numpy loaded."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["APPLIES", "STAGE_NAMES", "observer_requested", "stage_names"]

#: THESIS1's stages in its order; OBS (the estimator of §2.1) after GAIN.
STAGE_NAMES: tuple[str, ...] = ("ABMAT", "EIGEN", "RUN1", "COM", "TMAT", "ATRA", "SEIG", "DEIG",
                                "GAIN", "OBS", "COE", "RUN2", "FREQ", "MARGINS")


def observer_requested(model: Any) -> bool:
    """Whether the model asks for an observer (``observer_poles`` or ``observer.speed``)."""
    return (getattr(model, "observer_poles", None) is not None
            or getattr(model, "observer_speed", None) is not None)


#: The stages that run only for some models: name → the test on the model.
APPLIES: Mapping[str, Callable[[Any], bool]] = {"OBS": observer_requested}


def stage_names(model: Any) -> tuple[str, ...]:
    """The stages that apply to ``model``, in order (OBS only when it asks for an observer)."""
    return tuple(name for name in STAGE_NAMES if name not in APPLIES or APPLIES[name](model))
