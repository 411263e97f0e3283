"""Benchmark 8 (frequency response): FREQ's grid against python-control's frequency_response.

The open loop of Model III (n = 4, m = 2, every state an output) and random stable systems of
n = 20 and n = 60 (m = 2, p = n), on logarithmic grids of 431 and 4,000 frequencies, by

* ``thesis1.stages.freq.frequency_response`` — one batched ``numpy.linalg.inv`` of the stacked
  (N, n, n) jωI − A, which gives the per-point condition numbers κ₁ FREQ reports (what the
  stage runs), and with ``condition=False`` one batched ``numpy.linalg.solve``;
* ``control.frequency_response`` on ``control.ss(A, B, I, 0)`` — what a user would call;
* a per-point loop of ``numpy.linalg.solve`` (the naive version).

Times are medians of in-process calls, as ratios to thesis1's time (the machine is shared and
loaded: the ratios, measured in the same run, are what to read).  The difference is
max |G − G_thesis1| / max |G_thesis1| per frequency, the largest over the grid.

    python benchmarks/bench_freq.py [--repeat 9]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import MIN_REPEAT, MODELS, fmt_s, machine, median, timed  # noqa: E402


def model_iii():
    from thesis1.model import load_models
    from thesis1.stages import run

    model = next(m for m in load_models(MODELS) if m.name == "III")
    r = run(model, 1)
    return r["ABMAT"].A, r["ABMAT"].B, r["FREQ"].omega


def random_stable(n: int, m: int = 2, seed: int = 0):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n)) / np.sqrt(n)
    A -= (np.max(np.linalg.eigvals(A).real) + 0.1) * np.eye(n)
    return A, rng.normal(size=(n, m))


def measure(repeat: int = 9) -> dict:
    import control

    from thesis1.stages.freq import frequency_response

    A3, B3, w3 = model_iii()
    cases = [("Model III, n = 4", A3, B3, w3),
             ("Model III, n = 4", A3, B3, np.geomspace(w3[0], w3[-1], 4000))]
    for n in (20, 60):
        A, B = random_stable(n)
        cases.append((f"random, n = {n}", A, B, np.geomspace(1e-2, 1e2, 431)))
        cases.append((f"random, n = {n}", A, B, np.geomspace(1e-2, 1e2, 4000)))
    out = []
    for label, A, B, w in cases:
        n = A.shape[0]
        sys_ = control.ss(A, B, np.eye(n), np.zeros((n, B.shape[1])))

        def ours():
            return frequency_response(A, B, None, w)[0]

        def ours_no_cond():
            return frequency_response(A, B, None, w, condition=False)[0]

        def ctrl():
            r = control.frequency_response(sys_, w)
            return np.asarray(r.magnitude) * np.exp(1j * np.asarray(r.phase))

        def loop():
            eye = np.eye(n)
            return np.stack([np.linalg.solve(1j * x * eye - A, B) for x in w], axis=-1)

        G = ours()
        scale = np.abs(G).max(axis=(0, 1))
        rows = []
        for name, fn in (("thesis1 frequency_response (batched inv, κ₁ per ω)", ours),
                         ("thesis1, condition=False (batched solve)", ours_no_cond),
                         ("control.frequency_response", ctrl),
                         ("numpy.linalg.solve, one call per ω", loop)):
            times = timed(fn, repeat)
            diff = float(np.max(np.abs(fn() - G).max(axis=(0, 1)) / scale))
            rows.append({"name": name, "median": median(times), "difference": diff})
        base = rows[0]["median"]
        for r in rows:
            r["ratio"] = r["median"] / base
        out.append({"case": label, "points": len(w), "rows": rows})
    return {"cases": out, "repeat": max(repeat, MIN_REPEAT)}


def table(result: dict) -> str:
    lines = ["| system, grid | method | median | × thesis1's | largest relative difference |",
             "|---|---|---:|---:|---:|"]
    for c in result["cases"]:
        for r in c["rows"]:
            diff = "—" if r is c["rows"][0] else f"{r['difference']:.1e}"
            lines.append(f"| {c['case']}, {c['points']} ω | {r['name']} | "
                         f"{fmt_s(r['median'])} | {r['ratio']:.2f}× | {diff} |")
    speed = [next(r for r in c["rows"] if r["name"] == "control.frequency_response")["ratio"]
             for c in result["cases"]]
    lines.append("")
    lines.append(f"control.frequency_response takes {min(speed):.1f}–{max(speed):.1f}× "
                 f"thesis1's time (with the condition numbers FREQ reports; medians of "
                 f"{result['repeat']} calls, a shared and loaded machine).")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=9)
    args = ap.parse_args()
    result = measure(max(MIN_REPEAT, args.repeat))
    print(f"machine: {machine()}\n")
    print(table(result))


if __name__ == "__main__":
    main()
