"""Shared fixtures: the bundled models (the thesis's numbers are in thesis_data.py)."""

from __future__ import annotations

import pytest

from thesis_data import MODELS_TOML


@pytest.fixture(scope="session")
def models():
    from thesis1 import load_models

    return {m.name: m for m in load_models(MODELS_TOML)}
