"""Run every benchmark and write the results as markdown (benchmarks/RESULTS.md).

    pip install -e '.[bench]'           # python-control, for benchmarks 1 and 2
    python benchmarks/run_all.py        # about four minutes on 2 cores
    python benchmarks/run_all.py --quick

1. batch — ``thesis1 run`` on the eight thesis cases vs a python-control script (bench_batch.py)
2. propagation — RUN2 vs control.initial_response and solve_ivp (bench_propagation.py)
3. placement — luenberger and robust vs scipy's place_poles, n = 4 … 20 (bench_placement.py)
4. the terminal app — edit → recomputed → redrawn (bench_app.py, run as it is; and
   bench_terminal.py in tmux when tmux is there)
5. numerical honesty — the companion form's pole error against n (bench_numerics.py)
6. memory — peak RSS of long runs against their traces; the JSON encoder (bench_memory.py)
7. sweep — a 100,000-point bearing sweep vs a bare numpy script (bench_sweep.py)

Every time is a median of at least five repetitions, measured in the same run; the machine and
the library versions head the file.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import bench_batch  # noqa: E402
import bench_memory  # noqa: E402
import bench_numerics  # noqa: E402
import bench_placement  # noqa: E402
import bench_propagation  # noqa: E402
import bench_sweep  # noqa: E402
from _common import machine  # noqa: E402


def app_section(repeat: int, name: str = "bench_app.py") -> str:
    script = HERE / name
    if not script.exists():
        return f"({name} is not there)\n"
    proc = subprocess.run([sys.executable, str(script), "--repeat", str(repeat)],
                          capture_output=True, text=True, timeout=900)
    if proc.returncode:
        return f"{name} failed ({proc.returncode}):\n\n```\n{proc.stderr[-2000:]}\n```\n"
    return "```\n" + proc.stdout.strip() + "\n```\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="the minimum: five repetitions, five systems per size")
    ap.add_argument("--out", default=str(HERE / "RESULTS.md"), help="markdown file to write")
    args = ap.parse_args()
    reps, systems = (5, 5) if args.quick else (7, 10)
    t0 = time.perf_counter()
    parts = [f"# thesis1 benchmarks\n\n{datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC — "
             f"{machine()}\n"]

    print("1/7 batch …", file=sys.stderr)
    parts.append("## 1. Batch: the eight thesis cases, whole process\n\n"
                 + bench_batch.table(bench_batch.measure(reps)))
    print("2/7 propagation …", file=sys.stderr)
    parts.append("## 2. Propagation: RUN2\n\n"
                 + bench_propagation.table(bench_propagation.measure(max(reps, 25))))
    print("3/7 placement …", file=sys.stderr)
    parts.append("## 3. Placement: random controllable systems\n\n"
                 f"{systems} seeded systems per (n, m); time = median per gain; error = largest "
                 "relative pole error, median / worst.\n\n"
                 + bench_placement.table(bench_placement.measure(systems)))
    print("4/7 app …", file=sys.stderr)
    parts.append("## 4. The terminal app: edit → recomputed → redrawn (Model III)\n\n"
                 + app_section(max(reps, 5))
                 + "\nIn a real terminal (tmux 120×40, `bench_terminal.py`: keys sent, "
                 "`capture-pane` polled; the issue's aim: an edit's first change on RUN2 within "
                 "1.3× of the bare help redraw, start to first screen ≤ 1 s):\n\n"
                 + (app_section(3, "bench_terminal.py") if shutil.which("tmux")
                    else "(no tmux: not measured)\n"))
    print("5/7 numerical honesty …", file=sys.stderr)
    honesty = bench_numerics.measure(systems)
    parts.append("## 5. Numerical honesty: the companion form against n\n\n"
                 + "\n".join(bench_numerics.table(honesty, f)
                             for f in bench_numerics.FAMILIES))
    print("6/7 memory …", file=sys.stderr)
    encode, size = bench_memory.encode_time(reps)
    parts.append("## 6. Memory: peak RSS against the traces held\n\n"
                 + bench_memory.table(bench_memory.measure())
                 + f"\nThe JSON document of data/models.toml ({size / 1e6:.1f} MB) is encoded "
                   f"by orjson in {encode * 1e3:.1f} ms (median of {reps}).\n")
    print("7/7 sweep …", file=sys.stderr)
    parts.append("## 7. Sweep: 100,000 clearances, whole process\n\n"
                 + bench_sweep.table(bench_sweep.measure(reps)))
    parts.append(f"\n(all of it in {time.perf_counter() - t0:.0f} s)\n")
    text = "\n".join(parts)
    Path(args.out).write_text(text, encoding="utf-8")
    print(text)
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
