"""Snapshots (pytest-textual-snapshot) of the app on Model III: the INTER menu, a matrix stage
and a plot stage.  Regenerate with ``pytest tests/test_app_snapshots.py --snapshot-update``
after checking the new pictures by eye."""

from __future__ import annotations

import pytest

from thesis1.models import load_models

from thesis_data import MODELS_TOML

pytest.importorskip("pytest_textual_snapshot")

from thesis1.app.main import Thesis1App  # noqa: E402


def _app() -> Thesis1App:
    return Thesis1App(str(MODELS_TOML), load_models(MODELS_TOML), model_name="III")


async def _computed(pilot) -> None:
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()


def _stage(name: str):
    async def run_before(pilot) -> None:
        await _computed(pilot)
        from thesis1.stages import STAGE_NAMES

        for _ in range(STAGE_NAMES.index(name)):
            await pilot.press("n")
        await pilot.pause()
        await pilot.app.workers.wait_for_complete()
        await pilot.pause()
    return run_before


def test_menu_80x24(snap_compare):
    """The INTER menu (parameter 3 highlighted) next to ABMAT, in an 80×24 terminal."""
    async def run_before(pilot) -> None:
        await _computed(pilot)
        await pilot.press("3")
        await pilot.pause()
    assert snap_compare(_app(), terminal_size=(80, 24), run_before=run_before)


def test_gain_matrix_stage_120x40(snap_compare):
    """GAIN: the difference, K̂ and K = K̂ T under THESIS1's headings, engineering notation."""
    assert snap_compare(_app(), terminal_size=(120, 40), run_before=_stage("GAIN"))


def test_run1_plot_stage_80x24(snap_compare):
    """RUN1: the open-loop displacements and velocities, plotext, one colour per state."""
    assert snap_compare(_app(), terminal_size=(80, 24), run_before=_stage("RUN1"))
