"""Benchmark 8 (frequency response): FREQ's grid evaluation against few-line numpy evaluations on
one reduction and against python-control (with slycot's TB05AD when installed), and a 60-state
run at 4,000 frequencies against 200 — the FREQ rows of issue 27's table, as ratios of
interleaved runs.

Rows:

1. **FREQ grid evaluation** — ``thesis1.frequency.frequency_response`` (one Schur reduction,
   O(n²) a point, with the per-point condition estimate FREQ reports; and with
   ``condition=False``) against two few-line numpy evaluations on one reduction:
   *modal* (``eig`` once, G = (C V) diag(1/(jω − λ)) (V⁻¹ B), three lines, no accuracy
   statement) and *Schur* (``scipy.linalg.schur`` once, a plain row-by-row back substitution
   over the grid, seven lines); random stable systems of n = 4 … 100 states, m = 2 inputs,
   every state an output, 4,000 frequencies.  The route column says which evaluator thesis1's
   reduction takes: the modal form of T with its error-bound factor ρ (``Reduction.modal``),
   or the back substitution.
2. **FREQ vs slycot** — ``control.frequency_response`` on ``control.ss(A, B, I, 0)``: with
   slycot installed python-control calls TB05AD (Laub 1981: Hessenberg once, one Hessenberg
   solve a point in a Python loop); same systems and grid.
3. **A 60-state, 2-input model, ``run --no-plots``, 4,000 frequencies vs 200** — whole
   processes, interleaved (A B A B …), the same random stable system with
   ``method = "modal"`` (every stage runs; its COE does not meet the poles, which does not
   change what FREQ does), ``freq = { from = 0.01, to = 100, points = N }``.

Every call is timed in rounds that interleave the methods (A B C A B C …), so that they share
the machine's noise; the figures are medians over the rounds, as ratios (the machine is shared
and loaded), by wall time and by the thread's CPU time (``time.thread_time``: on a loaded
machine a call of a few milliseconds is often descheduled, which the wall time counts and the
CPU time does not).  BLAS runs on one thread (``threadpoolctl`` in process, ``OPENBLAS_NUM_THREADS=1``
for the processes): the engine's matrices are small, and two threads on a loaded 2-core
machine made it several times slower.  The difference column is the largest
max|G − G_solve| / max|G_solve| over the grid against a per-point ``numpy.linalg.solve``.

    python benchmarks/bench_freq.py [--repeat 7] [--points 4000] [--sizes 4,10,20,40,60,100]
                                    [--skip-run]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import MIN_REPEAT, fmt_s, machine, median, thesis1_command, wall  # noqa: E402


def random_stable(n: int, m: int = 2, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n)) / np.sqrt(n)
    A -= (np.max(np.linalg.eigvals(A).real) + 0.1) * np.eye(n)
    return A, rng.normal(size=(n, m))


def modal_few_lines(A, B, w):
    """Three lines of numpy on the eigendecomposition."""
    lam, V = np.linalg.eig(A)
    R = V[:, None, :] * np.linalg.solve(V, B).T[None, :, :]             # (n, m, n) residues
    return R @ (1.0 / (1j * w[:, None] - lam)).T                        # (n, m, N)


def schur_few_lines(A, B, w):
    """A plain back substitution over the grid on the complex Schur form."""
    import scipy.linalg

    T, U = scipy.linalg.schur(A, output="complex")
    n, m = B.shape
    X = np.empty((n, m, len(w)), complex)
    Y = (U.conj().T @ B)[:, :, None]
    for k in range(n - 1, -1, -1):
        X[k] = (Y[k] + np.einsum("l,lmN->mN", T[k, k + 1:], X[k + 1:])) / (1j * w - T[k, k])
    return np.einsum("pn,nmN->pmN", U, X)


def per_point_solve(A, B, w):
    n = A.shape[0]
    return np.stack([np.linalg.solve(1j * x * np.eye(n) - A, B) for x in w], axis=-1)


def interleaved(fns: dict, repeat: int) -> tuple[dict[str, float], dict[str, float]]:
    """Median wall time and median CPU time of this thread (``time.thread_time``: what the
    call itself costs, its page faults included, without the time the scheduler gave other
    jobs on a shared machine) of each function over ``repeat`` rounds that call them in
    turn, each round starting one further along (what runs just before a call — its freed
    memory, its cache — is not always the same function)."""
    for fn in fns.values():                                              # warm up
        fn()
    times: dict[str, list[float]] = {k: [] for k in fns}
    cpu: dict[str, list[float]] = {k: [] for k in fns}
    names = list(fns)
    for i in range(max(repeat, MIN_REPEAT)):
        for name in names[i % len(names):] + names[:i % len(names)]:   # each follows each
            fn = fns[name]
            c0 = time.thread_time()
            t0 = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t0)
            cpu[name].append(time.thread_time() - c0)
    return {k: median(v) for k, v in times.items()}, {k: median(v) for k, v in cpu.items()}


def grid_rows(sizes: list[int], points: int, repeat: int) -> list[dict]:
    from threadpoolctl import threadpool_limits

    from thesis1.frequency import frequency_response, reduce

    try:
        import control
        import slycot  # noqa: F401
        slycot_ok = True
    except ImportError:
        import control
        slycot_ok = False
    w = np.geomspace(1e-2, 1e2, points)
    out = []
    with threadpool_limits(1):
        for n in sizes:
            A, B = random_stable(n, seed=n)
            sys_ = control.ss(A, B, np.eye(n), np.zeros((n, B.shape[1])))

            def ctrl():
                r = control.frequency_response(sys_, w)
                return np.asarray(r.magnitude) * np.exp(1j * np.asarray(r.phase))

            fns = {"thesis1": lambda: frequency_response(A, B, None, w)[0],
                   "thesis1, no κ": lambda: frequency_response(A, B, None, w,
                                                                condition=False)[0],
                   "modal few-liner": lambda: modal_few_lines(A, B, w),
                   "Schur few-liner": lambda: schur_few_lines(A, B, w),
                   "control" + (" + slycot" if slycot_ok else ""): ctrl}
            t, c = interleaved(fns, repeat)
            ref = per_point_solve(A, B, w[::max(1, points // 200)])
            scale = np.abs(ref).max(axis=(0, 1))
            diff = {k: float(np.max(np.abs(fn()[:, :, ::max(1, points // 200)] - ref)
                                    .max(axis=(0, 1)) / scale)) for k, fn in fns.items()}
            modal = reduce(A, B).modal
            route = "substitution" if modal is None else f"modal, ρ = {modal.factor:.1f}"
            out.append({"n": n, "points": points, "times": t, "cpu": c, "difference": diff,
                        "route": route})
    return out


def run_rows(repeat: int, points: tuple[int, int] = (200, 4000)) -> dict:
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
    from thesis_data import system_toml

    n, m = 60, 2
    A, B = random_stable(n, m, seed=0)
    poles = np.sort_complex(np.linalg.eigvals(A) - 0.5)
    os.environ["OPENBLAS_NUM_THREADS"] = "1"                     # the processes inherit it
    with tempfile.TemporaryDirectory() as tmp:
        cmds = {}
        for p in points:
            path = Path(tmp) / f"sixty-{p}.toml"
            path.write_text(system_toml(A, B, poles, name="sixty", method="modal")
                            + f"freq = {{ from = 0.01, to = 100.0, points = {p} }}\n",
                            encoding="utf-8")
            cmds[f"{p} points"] = thesis1_command() + ["run", str(path), "--no-plots"]
        times = wall(cmds, repeat)
    med = {k: median(v) for k, v in times.items()}
    return {"times": med, "ratio": med[f"{points[1]} points"] / med[f"{points[0]} points"]}


def grid_table(rows: list[dict], clock: str = "times") -> str:
    """The table of :func:`grid_rows` by wall time (``times``) or by CPU time (``cpu``)."""
    names = list(rows[0][clock])
    ctrl = names[-1]
    lines = ["| n | thesis1's route | thesis1 (κ per point) | thesis1, no κ | modal few-liner | "
             f"Schur few-liner | {ctrl} | thesis1 ÷ faster few-liner | thesis1 ÷ Schur few-liner | "
             f"{ctrl} ÷ thesis1 | largest difference (thesis1, {ctrl}) |",
             "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        t = r[clock]
        few = min(t["modal few-liner"], t["Schur few-liner"])
        lines.append(f"| {r['n']} | {r['route']} | " + " | ".join(fmt_s(t[k]) for k in names) +
                     f" | {t['thesis1'] / few:.2f}× | {t['thesis1'] / t['Schur few-liner']:.2f}× "
                     f"| {t[ctrl] / t['thesis1']:.2f}× | {r['difference']['thesis1']:.1e}, "
                     f"{r['difference'][ctrl]:.1e} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--points", type=int, default=4000)
    ap.add_argument("--sizes", default="4,10,20,40,60,100")
    ap.add_argument("--skip-run", action="store_true", help="only the grid rows")
    args = ap.parse_args()
    repeat = max(MIN_REPEAT, args.repeat)
    print(f"machine: {machine()}")
    print(f"load average at start: {os.getloadavg()[0]:.2f}\n")
    rows = grid_rows([int(x) for x in args.sizes.split(",")], args.points, repeat)
    print(f"FREQ grid evaluation, {args.points} frequencies, m = 2, p = n (medians of "
          f"{repeat} interleaved rounds), wall time:\n")
    print(grid_table(rows))
    print("The same rounds, CPU time of the thread (without the time other jobs had the "
          "core):\n")
    print(grid_table(rows, "cpu"))
    if not args.skip_run:
        r = run_rows(repeat)
        t = r["times"]
        print(f"60-state, 2-input model, run --no-plots: 4,000 frequencies {fmt_s(t['4000 points'])}"
              f", 200 frequencies {fmt_s(t['200 points'])}: ratio {r['ratio']:.2f}× (medians of "
              f"{repeat} interleaved whole processes)")
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
