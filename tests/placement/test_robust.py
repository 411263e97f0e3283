"""robust keeps its word: the iteration count measured on the problem, one BLAS thread, notes
that never claim what COE checks, a cooperative stop between iterations."""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.placement import robust
from thesis1.placement.robust import PlacementStopped, robust_gain, stop_when


def _system(n: int = 12, m: int = 3, seed: int = 4):
    rng = np.random.default_rng(seed)
    poles = -np.arange(1.0, n + 1)
    return rng.normal(size=(n, n)), rng.normal(size=(n, m)), poles


class _Clock:
    """A clock that says each call to place_poles took ``per_call`` seconds."""

    def __init__(self, per_call: float):
        self.per_call, self.now = per_call, 0.0

    def __call__(self) -> float:
        self.now += self.per_call            # called before and after the timed iteration
        return self.now


def _calls(monkeypatch):
    """Record maxiter of every place_poles call and the BLAS threads it ran with."""
    from scipy.signal import place_poles
    from threadpoolctl import threadpool_info

    calls = []

    def spy(*a, **kw):
        calls.append((kw["maxiter"], [p["num_threads"] for p in threadpool_info()
                                      if p["user_api"] == "blas"]))
        return place_poles(*a, **kw)

    import scipy.signal

    monkeypatch.setattr(scipy.signal, "place_poles", spy)
    return calls


def test_the_iterations_are_what_fits_the_budget_at_the_measured_speed(monkeypatch):
    calls = _calls(monkeypatch)
    A, B, poles = _system()
    K, notes = robust_gain(A, B, poles, rtol=1e-14, budget=10.0, clock=_Clock(2.0))
    assert [c[0] for c in calls] == [1, 5]            # 10 s / 2 s an iteration
    assert notes[0] == ("YT given 5 of 30 iterations: one took 2 s on this n = 12 problem, "
                        "10 s allowed; det V (eigenvector conditioning) is less optimised")
    assert K.shape == (3, 12) and np.isfinite(K).all()


def test_a_fast_problem_gets_every_iteration(monkeypatch):
    calls = _calls(monkeypatch)
    A, B, poles = _system()
    _, notes = robust_gain(A, B, poles, rtol=1e-14, clock=_Clock(0.07))
    assert [c[0] for c in calls] == [1, 30]
    assert not any("given" in n for n in notes)


def test_blas_runs_on_one_thread(monkeypatch):
    calls = _calls(monkeypatch)
    A, B, poles = _system()
    robust_gain(A, B, poles)
    assert calls and all(threads and set(threads) == {1} for _, threads in calls)


def test_the_notes_never_say_the_poles_are_placed():
    A, B, poles = _system(n=20, m=2)
    _, notes = robust_gain(A, B, poles, budget=0.0)
    assert notes and not any("placed" in n for n in notes)


def test_should_stop_gives_up_between_iterations(monkeypatch):
    calls = _calls(monkeypatch)
    A, B, poles = _system()
    with pytest.raises(PlacementStopped, match="stopped after 1 Tits–Yang iteration"):
        robust_gain(A, B, poles, rtol=1e-14, should_stop=lambda: True)
    with stop_when(lambda: True), pytest.raises(PlacementStopped):
        robust_gain(A, B, poles, rtol=1e-14)
    assert [c[0] for c in calls] == [1, 1]
    robust_gain(A, B, poles, rtol=1e-14, clock=_Clock(0.07))     # outside: not stopped
    assert robust._should_stop.get() is None


def test_blas_runs_on_one_thread_in_a_fresh_process():
    """scipy's own OpenBLAS, loaded for the first time by robust, is limited too (a library
    loaded after threadpoolctl set its limit keeps every thread: 4.1 s instead of 0.40 s an
    iteration at n = 64 on 2 cores)."""
    import os
    import subprocess
    import sys

    code = ("import numpy as np\n"
            "from threadpoolctl import threadpool_info\n"
            "from thesis1.placement import robust\n"
            "assert 'scipy.signal' not in __import__('sys').modules\n"
            "seen = []\n"
            "real = robust._place\n"
            "def spy(*a, **kw):\n"
            "    seen.append(sorted({p['num_threads'] for p in threadpool_info()"
            " if p['user_api'] == 'blas'}))\n"
            "    return real(*a, **kw)\n"
            "robust._place = spy\n"
            "rng = np.random.default_rng(1)\n"
            "robust.robust_gain(rng.normal(size=(8, 8)), rng.normal(size=(8, 2)),"
            " -np.arange(1.0, 9))\n"
            "print(seen)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ, "OPENBLAS_NUM_THREADS": "2"}, timeout=120)
    assert out.returncode == 0, out.stderr
    seen = eval(out.stdout)
    assert seen and all(threads == [1] for threads in seen)
