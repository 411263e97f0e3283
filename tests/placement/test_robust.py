"""robust keeps its word: an iteration count fixed by the problem, one BLAS thread, notes
that never claim what COE checks, a cooperative stop between iterations."""

from __future__ import annotations

import numpy as np
import pytest

from thesis1.present.findings import finding_text
from thesis1.placement import robust
from thesis1.placement.robust import PlacementStopped, robust_gain, stop_when


def _system(n: int = 12, m: int = 3, seed: int = 4):
    rng = np.random.default_rng(seed)
    poles = -np.arange(1.0, n + 1)
    return rng.normal(size=(n, n)), rng.normal(size=(n, m)), poles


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


def test_the_iterations_are_a_count_fixed_by_the_problem(monkeypatch):
    """⌊1,500,000 / n³⌋ iterations, at least 1, at most maxiter: every one of the 30 at
    n = 12, the budget said in the note when it cuts them short."""
    from thesis1.placement.robust import ITERATION_WORK, iteration_count

    assert ITERATION_WORK == 1_500_000
    assert [iteration_count(n) for n in (4, 12, 36, 37, 40, 64, 96)] == [30, 30, 30, 29, 23,
                                                                         5, 1]
    assert iteration_count(64, maxiter=3) == 3 and iteration_count(12, maxiter=1) == 1
    calls = _calls(monkeypatch)
    A, B, poles = _system()
    K, notes = robust_gain(A, B, poles, rtol=1e-14)
    assert [c[0] for c in calls] == [1, 30]
    assert "robust-iterations-capped" not in [n.code for n in notes]   # all 30 were given
    assert K.shape == (3, 12) and np.isfinite(K).all()
    monkeypatch.setattr(robust, "ITERATION_WORK", 5 * 12 ** 3)
    calls.clear()
    _, notes = robust_gain(A, B, poles, rtol=1e-14)
    assert [c[0] for c in calls] == [1, 5]
    assert (notes[0].code, dict(notes[0].values)) == ("robust-iterations-capped", {
        "method": "YT", "count": 5, "maxiter": 30, "work": 8640, "n": 12})


def test_progress_is_told_the_iterations(monkeypatch):
    _calls(monkeypatch)
    A, B, poles = _system()
    heard = []
    robust_gain(A, B, poles, rtol=1e-14, progress=lambda done, total: heard.append((done, total)))
    assert heard == [(1, 30), (30, 30)]
    heard.clear()
    with robust.progress_to(lambda d, t: heard.append((d, t))):
        robust_gain(A, B, poles, rtol=1e-14)
    assert heard == [(1, 30), (30, 30)] and robust._progress.get() is None


def test_one_file_one_answer_whatever_the_clock(monkeypatch):
    """Issue 25 §2: robust on a 40-state system, twice — once with every clock of the process
    made slow (each reading 100 s after the last: the old 10 s budget would have allowed one
    iteration) — gives the same K, bit for bit.  maxiter = 3 keeps the test to seconds (an
    iteration at n = 40 takes ~1 s here); the count is still the problem's, min(3, ⌊1.5e6/40³⌋)."""
    import time

    rng = np.random.default_rng(40)
    A, B = rng.normal(size=(40, 40)), rng.normal(size=(40, 3))
    poles = -np.linspace(1.0, 8.0, 40)
    calls = _calls(monkeypatch)
    K1, notes1 = robust_gain(A, B, poles, maxiter=3)
    slow = {"now": 0.0}

    def crawl() -> float:
        slow["now"] += 100.0
        return slow["now"]

    for name in ("perf_counter", "monotonic", "time", "process_time"):
        monkeypatch.setattr(time, name, crawl)
    K2, notes2 = robust_gain(A, B, poles, maxiter=3)
    assert [c[0] for c in calls] == [1, 3, 1, 3]                 # not converged after one
    assert K1.shape == (3, 40) and K1.tobytes() == K2.tobytes() and notes1 == notes2


def test_blas_runs_on_one_thread(monkeypatch):
    from threadpoolctl import threadpool_limits

    calls = _calls(monkeypatch)
    A, B, poles = _system()
    with threadpool_limits(limits=2, user_api="blas"):       # the tests' own count is one
        robust_gain(A, B, poles)
    assert calls and all(threads and set(threads) == {1} for _, threads in calls)


def test_the_notes_never_say_the_poles_are_placed():
    A, B, poles = _system(n=20, m=2)
    _, notes = robust_gain(A, B, poles, maxiter=2)
    assert notes and {n.code for n in notes} <= {"robust-iterations-capped", "scipy-warning"}
    assert not any("placed" in finding_text(n) for n in notes)


def test_a_full_rank_b_is_solved_without_iterating():
    """B of rank n: scipy solves B K = Λ − A directly and reports nb_iter = NaN (the note used
    int(NaN): a ValueError out of the run, found by the TOML fuzz test); the note says no
    iteration was needed, and u = K x places the poles (u = K x: closed loop A + B K)."""
    A = np.zeros((2, 2))
    B = np.array([[0.0, 1.0], [1.0, 0.0]])
    K, notes = robust_gain(A, B, [-1.0, -2.0])
    assert [(n.code, n["iterations"]) for n in notes] == [("robust-converged", None)]
    assert np.sort(np.linalg.eigvals(A + B @ K).real) == pytest.approx([-2.0, -1.0], rel=1e-12)


def test_should_stop_gives_up_between_iterations(monkeypatch):
    calls = _calls(monkeypatch)
    A, B, poles = _system()
    with pytest.raises(PlacementStopped, match="stopped after 1 Tits–Yang iteration"):
        robust_gain(A, B, poles, rtol=1e-14, should_stop=lambda: True)
    with stop_when(lambda: True), pytest.raises(PlacementStopped):
        robust_gain(A, B, poles, rtol=1e-14)
    assert [c[0] for c in calls] == [1, 1]
    robust_gain(A, B, poles, rtol=1e-14)                            # outside: not stopped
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


def test_a_refusal_of_scipy_is_a_placement_error_with_its_reason():
    """scipy refuses poles it cannot place (a singular step inside Tits–Yang): one
    PlacementError with scipy's own line as ``reason`` (it raised a TypeError before: the
    value was named like PlacementError's own ``message``)."""
    from thesis1.placement.errors import PlacementError

    A = np.zeros((2, 2))
    B = np.array([[1.0], [0.0]])                       # (A, B) not controllable
    with pytest.raises(PlacementError) as e:
        robust_gain(A, B, [-1.0, -2.0])
    assert e.value.code == "robust-scipy-failed"
    assert str(e.value) == f"robust: scipy.signal.place_poles: {e.value.values['reason']}"
