"""Shared fixtures of the stage tests: random multi-input systems run through every stage (the
companion stages COM … GAIN are checked on them one by one, computed without thesis1.canonical)."""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.stages import run
from tests.thesis_data import system_model


@pytest.fixture(scope="module", params=[(5, 2, 3), (6, 3, 4), (4, 1, 5)])
def case(request):
    n, m, seed = request.param
    rng = np.random.default_rng(seed)
    A, B = rng.standard_normal((n, n)), rng.standard_normal((n, m))
    poles = -np.arange(1.0, n + 1)
    return A, B, poles, run(system_model(A, B, poles))
