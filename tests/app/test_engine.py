"""The app's engine process (thesis1.app.engine, issue 23 §4): a run crosses to a child of
the forkserver and back whole; the app's process never forks itself; cancel ends a child at
once."""

from __future__ import annotations

import os
import time
import types
from pathlib import Path

import numpy as np
import pytest

from thesis1 import run

from thesis1.app.engine import EngineJob, engine_context, prepare

from tests.pilot_helpers import terminated


def _parent(pid: int) -> int:
    return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1])


def test_a_run_comes_back_from_the_engine_process_whole(models):
    prepare()
    assert engine_context().get_start_method() in ("forkserver", "spawn")
    job = EngineJob(models["III"], 2)
    kind, result = job.wait(lambda: False)
    assert kind == "ok"
    assert isinstance(result.context.results, types.MappingProxyType)
    here = run(models["III"], 2)
    assert list(result.stages) == list(here.stages)
    # the same gain (another process may round differently: its BLAS threads are its own)
    np.testing.assert_allclose(result["GAIN"].K, here["GAIN"].K, rtol=1e-9, atol=0)
    assert result.model == models["III"] and result.pole_set == 2


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
def test_the_child_is_not_a_fork_of_this_process_and_cancel_ends_it():
    prepare()
    job = EngineJob(30.0, func=time.sleep)          # a child that would sleep 30 s
    try:
        pid = job.pid
        assert pid is not None and _parent(pid) != os.getpid()   # the forkserver's child
        job.cancel()
        assert not job.process.is_alive()           # cancel returns once the child is gone
        assert terminated(job.process.exitcode)     # killed: a 30 s sleep would have exited 0
    finally:
        job.cancel()


def test_an_exception_in_the_child_comes_back_as_one_line():
    prepare()
    job = EngineJob("not a number", func=float)
    assert job.wait(lambda: False) == ("error",
                                       "ValueError: could not convert string to float: "
                                       "'not a number'")
