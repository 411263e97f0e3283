"""Benchmark 3 (placement): luenberger and robust against scipy's place_poles.

Seeded random controllable systems — A and B with independent N(0, 1) entries, n = 4 … 20,
m = 1 … 4, ten systems per (n, m) — and n random distinct stable poles (real parts in
[−3, −0.5], about half of them in complex pairs with imaginary parts in [0.2, 2]).  For each
method: the median time of one gain, and the largest relative pole error
max |λ_i(A + B K) − p_i| / |p_i| (eigenvalues paired with the poles by least total distance,
recomputed here with numpy and scipy, not by thesis1), median and worst over the ten systems.

* ``luenberger`` — :func:`thesis1.placement.luenberger.luenberger_gain`, THESIS1's companion form
  (the engine's stages COM … GAIN, exactly what ``thesis1 run`` does);
* ``blocks`` — the same with ``desired_form = "blocks"`` (one companion block per
  controllability index);
* ``robust`` — :func:`thesis1.placement.robust.robust_gain` (Tits–Yang through scipy);
* ``scipy`` — ``scipy.signal.place_poles`` called directly (K = −gain_matrix).

    python benchmarks/bench_placement.py [--systems 10]
    python benchmarks/bench_placement.py --single-input     # issue 27 §4

``--single-input``: at m = 1 and n = 30, 45, 60, :func:`thesis1.placement.place` (luenberger
and robust: the gain, the closed loop's eigenvalues paired with the poles, κ(V)) against
``scipy.signal.place_poles`` alone, interleaved (thesis1, scipy, thesis1, …): the ratio of the
medians.  Before issue 27 §4 the pairing (a pure-Python bottleneck search) made it ~3×.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import fmt_s, machine  # noqa: E402

SIZES = tuple(range(4, 21, 2))
INPUTS = (1, 2, 3, 4)
METHODS = ("luenberger", "blocks", "robust", "scipy")


def random_poles(rng: np.random.Generator, n: int) -> np.ndarray:
    """n distinct stable poles, about half in complex-conjugate pairs."""
    poles: list[complex] = []
    while len(poles) < n:
        re = -rng.uniform(0.5, 3.0)
        if n - len(poles) >= 2 and rng.random() < 0.5:
            im = rng.uniform(0.2, 2.0)
            poles += [complex(re, im), complex(re, -im)]
        else:
            poles.append(complex(re, 0.0))
    return np.array(poles)


def random_system(rng: np.random.Generator, n: int, m: int):
    return rng.normal(size=(n, n)), rng.normal(size=(n, m)), random_poles(rng, n)


def pole_error(A, B, K, poles) -> float:
    """max |λ − p| / |p| with the eigenvalues of A + B K paired to the poles (least distance)."""
    from scipy.optimize import linear_sum_assignment

    if K is None or not np.all(np.isfinite(K)):
        return np.inf
    eig = np.linalg.eigvals(A + B @ K)
    cost = np.abs(poles[:, None] - eig[None, :])
    rows, cols = linear_sum_assignment(cost)
    return float(np.max(cost[rows, cols] / np.abs(poles[rows])))


def gain(method: str, A, B, poles):
    """K of u = K x by one method, or None when it gives up."""
    if method in ("luenberger", "blocks"):
        from thesis1.placement import PlacementError
        from thesis1.placement.luenberger import luenberger_gain

        try:
            K, placed, _ = luenberger_gain(A, B, poles,
                                           form="blocks" if method == "blocks" else "companion")
        except PlacementError:
            return None
        return K if len(placed) == len(poles) else None     # "partially controllable"
    if method == "robust":
        from thesis1.placement import PlacementError
        from thesis1.placement.robust import robust_gain

        try:
            return robust_gain(A, B, poles)[0]
        except PlacementError:
            return None
    from scipy.signal import place_poles

    try:
        return -place_poles(A, B, poles).gain_matrix
    except ValueError:
        return None


def measure(systems: int = 10, seed: int = 20260105) -> list[dict]:
    rng = np.random.default_rng(seed)
    rows = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for n in SIZES:
            for m in INPUTS:
                cases = [random_system(rng, n, m) for _ in range(systems)]
                row = {"n": n, "m": m}
                for method in METHODS:
                    gain(method, *cases[0])                     # warm up (imports)
                    times, errors = [], []
                    for A, B, poles in cases:
                        t0 = time.perf_counter()
                        K = gain(method, A, B, poles)
                        times.append(time.perf_counter() - t0)
                        errors.append(pole_error(A, B, K, poles))
                    row[method] = {"time": float(np.median(times)),
                                   "median": float(np.median(errors)),
                                   "worst": float(np.max(errors))}
                rows.append(row)
    return rows


def _e(x: float) -> str:
    return "fail" if not np.isfinite(x) else (f"{x:.0e}" if x < 0.1 else f"{x:.1f}")


def table(rows: list[dict], sizes=SIZES) -> str:
    head = ("| n | m | " + " | ".join(f"{k} time" for k in METHODS) + " | "
            + " | ".join(f"{k} error median / worst" for k in METHODS) + " |")
    out = [head, "|" + "---:|" * (2 + 2 * len(METHODS))]
    for r in rows:
        if r["n"] not in sizes:
            continue
        cells = [str(r["n"]), str(r["m"])]
        cells += [fmt_s(r[k]["time"]) for k in METHODS]
        cells += [f"{_e(r[k]['median'])} / {_e(r[k]['worst'])}" for k in METHODS]
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def single_input(sizes=(30, 45, 60), systems: int = 5, rounds: int = 5,
                 seed: int = 20261223) -> str:
    """The --single-input table: thesis1's place (with its check) / scipy's place_poles."""
    from scipy.signal import place_poles

    from thesis1.placement import PlacementError, place

    rng = np.random.default_rng(seed)
    out = ["| n | luenberger / scipy | robust / scipy |", "|---:|---:|---:|"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for n in sizes:
            cases = [random_system(rng, n, 1) for _ in range(systems)]
            runs = {"luenberger": [], "robust": [], "scipy": []}

            def once(name):
                t0 = time.perf_counter()
                for A, B, poles in cases:
                    try:
                        if name == "scipy":
                            place_poles(A, B, poles)
                        else:
                            place(name, A, B, poles)
                    except (PlacementError, ValueError):
                        pass
                return time.perf_counter() - t0

            for name in runs:
                once(name)                                   # warm up (imports, caches)
            for _ in range(rounds):
                for name in runs:
                    runs[name].append(once(name))
            med = {k: float(np.median(v)) for k, v in runs.items()}
            out.append(f"| {n} | {med['luenberger'] / med['scipy']:.2f} | "
                       f"{med['robust'] / med['scipy']:.2f} |")
    return "\n".join(out) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--systems", type=int, default=10, help="systems per (n, m), ≥ 5")
    ap.add_argument("--single-input", action="store_true",
                    help="only the m = 1, n = 30–60 ratios against scipy (issue 27 §4)")
    args = ap.parse_args()
    if args.single_input:
        print(f"machine: {machine()}\n")
        print(single_input())
        return
    rows = measure(max(5, args.systems))
    print(f"machine: {machine()}\n")
    print(table(rows))


if __name__ == "__main__":
    main()
