"""The runs chapter 4's figures draw (``thesis1 figures``): Models I–IV with their first pole
set, and Model III with its second — checked and run here, so that the figures
(:func:`thesis1.present.figures.chapter4_figures`) are handed runs and only draw them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

from ..model.errors import ModelError
from ..stages import Run, run

__all__ = ["CHAPTER4_MODELS", "FigureError", "Chapter4Runs", "chapter4_runs"]

#: The models chapter 4 draws, by their names in the models file.
CHAPTER4_MODELS = ("I", "II", "III", "IV")


class FigureError(ModelError):
    """Bad input for the figures: the models file cannot give chapter 4's figures (a model
    missing, not a rotor, model III without a second pole set)."""


@dataclass(frozen=True)
class Chapter4Runs:
    """``first``: Models I, II, III, IV with pole set 1, in that order; ``second``: Model III
    with pole set 2."""

    first: tuple[Run, ...]
    second: Run


def _model(models: Sequence[Any], name: str, source: str) -> Any:
    for m in models:
        if m.name == name:
            return m
    have = ", ".join(m.name for m in models) or "none"
    raise FigureError(f"chapter 4's figures need models {', '.join(CHAPTER4_MODELS[:-1])} "
                      f"and {CHAPTER4_MODELS[-1]}; "
                      f"there is no model {name} (the file has {have})", path=source)


def _check_rotor(model, source: str) -> None:
    if not model.is_rotor:
        raise FigureError("chapter 4's figures need a rotor (states x, x', y, y'), not a "
                          "general system", path=source, model=model.name)
    if model.rotor.states != "physical":
        raise FigureError("chapter 4's figures are in the physical states (m, m/s): give "
                          "this model states = \"physical\"", path=source, model=model.name)


def chapter4_runs(models: Sequence[Any], source: str = "the models file") -> Chapter4Runs:
    """The models named I, II, III and IV of ``models`` run through THESIS1's stages (III
    with both pole sets).  :class:`FigureError` (bad input) when one is missing, is not a
    rotor, or III has no second pole set — before anything runs."""
    chosen = [_model(models, name, source) for name in CHAPTER4_MODELS]
    for m in chosen:
        _check_rotor(m, source)
    third = chosen[2]
    if len(third.pole_sets) < 2:
        raise FigureError(f"Figs. 4.1.12–4.1.13 need a second pole set; there is "
                          f"{len(third.pole_sets)}", path=source, model=third.name,
                          field="pole_sets")
    return Chapter4Runs(first=tuple(run(m, 1) for m in chosen), second=run(third, 2))
