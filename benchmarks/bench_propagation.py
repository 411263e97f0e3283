"""Benchmark 2 (propagation): RUN2's 5001 samples against python-control and scipy.

The closed loop of Model III with the first pole set (dt = 0.1 s, 5000 steps, x0 = (c cos φ,
0, c sin φ, 0), the K of ``thesis1 run``) propagated by

* ``thesis1.simulate.propagate`` — Φ = e^{A dt} once, then blocks of precomputed powers;
* ``control.initial_response`` on ``control.ss(A + B K, B, I, 0)`` with the same time grid;
* ``scipy.integrate.solve_ivp`` — DOP853 at rtol = 1e-12 (an accurate reference), and RK45 at
  its default tolerances (what one gets without choosing).

Times are medians of in-process calls; the difference is max |x − x_thesis1| / max |x_thesis1|
over all samples and states.

    python benchmarks/bench_propagation.py [--repeat 25]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import MIN_REPEAT, MODELS, fmt_s, machine, median, timed  # noqa: E402

AIM_SPEEDUP = 10.0
AIM_DIFFERENCE = 1e-9


def closed_loop():
    from thesis1.model import load_models
    from thesis1.stages import run

    model = next(m for m in load_models(MODELS) if m.name == "III")
    r = run(model, 1)
    resp = r["RUN2"]
    return r["COE"].A_closed, r["ABMAT"].B, resp.x0, resp.dt, resp.steps, resp.x


def measure(repeat: int = 25) -> dict:
    import control
    from scipy.integrate import solve_ivp

    from thesis1.simulate import propagate

    Acl, B, x0, dt, steps, x_run = closed_loop()
    t = np.arange(steps + 1) * dt
    n = Acl.shape[0]
    sys_cl = control.ss(Acl, B, np.eye(n), np.zeros((n, B.shape[1])))
    scale = float(np.max(np.abs(x0)))

    def ours():
        return propagate(Acl, x0, dt, steps).x

    def python_control():
        return np.asarray(control.initial_response(sys_cl, T=t, X0=x0).states).T

    def dop853():
        sol = solve_ivp(lambda _t, x: Acl @ x, (0.0, t[-1]), x0, t_eval=t, method="DOP853",
                        rtol=1e-12, atol=1e-12 * scale)
        return sol.y.T

    def rk45():
        return solve_ivp(lambda _t, x: Acl @ x, (0.0, t[-1]), x0, t_eval=t).y.T

    x_ours = ours()
    assert np.array_equal(x_ours, x_run)            # the very trajectory of `thesis1 run`
    ref = float(np.max(np.abs(x_ours)))
    rows = []
    for name, fn, reps in (("thesis1.simulate.propagate", ours, repeat),
                           ("control.initial_response", python_control, repeat),
                           ("solve_ivp DOP853, rtol 1e-12", dop853, MIN_REPEAT),
                           ("solve_ivp RK45, default tolerances", rk45, MIN_REPEAT)):
        times = timed(fn, reps)
        x = fn()
        rows.append({"name": name, "median": median(times), "repeat": len(times),
                     "difference": float(np.max(np.abs(x - x_ours))) / ref})
    base = rows[0]["median"]
    for r in rows:
        r["ratio"] = r["median"] / base
    return {"rows": rows, "samples": steps + 1}


def table(result: dict) -> str:
    rows = result["rows"]
    ic = next(r for r in rows if r["name"] == "control.initial_response")
    speedup = ic["ratio"]
    out = [f"| RUN2, Model III, {result['samples']} samples | median | × thesis1's time | "
           f"largest relative difference from thesis1 |",
           "|---|---:|---:|---:|"]
    for r in rows:
        diff = "—" if r is rows[0] else f"{r['difference']:.1e}"
        out.append(f"| {r['name']} | {fmt_s(r['median'])} | {r['ratio']:.1f}× | {diff} |")
    ok = speedup >= AIM_SPEEDUP and ic["difference"] <= AIM_DIFFERENCE
    out.append("")
    out.append(f"thesis1 is **{speedup:.0f}× faster** than `control.initial_response` "
               f"(aim ≥ {AIM_SPEEDUP:g}×) and agrees with it to {ic['difference']:.1e} "
               f"(aim ≤ {AIM_DIFFERENCE:g}) {'✓' if ok else '✗'} "
               f"(medians of {rows[0]['repeat']} calls; solve_ivp {rows[2]['repeat']}).")
    return "\n".join(out) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=25)
    args = ap.parse_args()
    result = measure(max(MIN_REPEAT, args.repeat))
    print(f"machine: {machine()}\n")
    print(table(result))


if __name__ == "__main__":
    main()
