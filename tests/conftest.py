"""Shared fixtures: the bundled models (the thesis's numbers are in thesis_data.py).

BLAS runs on one thread in the test processes and in the processes they start (unless the
environment names another count), set here before numpy is first imported: the tests' matrices
are small and pytest-xdist already runs one worker per core, so a second OpenBLAS thread in a
worker only spins waiting for a core the other worker holds (the independent responses of
test_compare, 7,200 ``expm`` of a 4×4 matrix: 0.4 s of CPU on one thread, 3–8 s on two, on
the 2-core machine).  The test that checks thesis1's own limit raises the count first.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import pytest  # noqa: E402

from tests.thesis_data import MODELS_TOML  # noqa: E402


@pytest.fixture(scope="session")
def models():
    from thesis1 import load_models

    return {m.name: m for m in load_models(MODELS_TOML)}
