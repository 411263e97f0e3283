"""Benchmark 6 (memory): peak RSS of ``thesis1 run`` against the size of the traces it holds.

The issue's case: the double integrator (n = 2, m = 1) with ``run2 = { steps = N }`` for
N = 10⁵, 10⁶, 10⁷, run as a whole process

    thesis1 run big.toml --format json > /dev/null          (the JSON document on stdout)
    thesis1 run big.toml --out DIR > /dev/null              (text, plus the set: JSON, CSVs)

The raw arrays are RUN2's t, x and u as float64: (N + 1) · (1 + n + m) · 8 bytes (RUN1's 200
steps are negligible).  The peak resident set of each process (``wait4``'s ru_maxrss) is set
against them, after subtracting the same process on a 10-step model (the interpreter, numpy,
orjson and thesis1 loaded): aim (peak − base) / raw ≤ 2.  Also the time orjson takes to
encode the document of data/models.toml.

Then many models (issue 17, item 4): peak RSS and wall time of ``thesis1 run`` on files of
10, 1,000, 10,000 and 40,000 small models (n = 2, one RUN1 and one RUN2 step each), as JSON
to /dev/null and with ``--out DIR``: runs are written as they finish, so the peak stays at the
fixed cost whatever the number of models.  ``--old DIR`` also measures another checkout (the
code before streaming) in the same run, for a ratio.

    python benchmarks/bench_memory.py [--max-steps 10000000] [--models 10,1000,10000,40000]
                                      [--old /path/to/checkout]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import machine, thesis1_command  # noqa: E402

AIM = 2.0
N, M = 2, 1


def model(steps: int) -> str:
    return ('[[model]]\nname = "big"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n'
            f'poles = [-1, -2]\ngraphical_output = false\nrun2 = {{ steps = {steps} }}\n')


#: Run argv[1:] and print its peak RSS in KiB.  A child inherits the high-water mark of the
#: process it was forked from (Linux keeps it across exec), so the command is started from this
#: small interpreter, not from the benchmark (which may have imported numpy and more).
_WRAPPER = """
import os, subprocess, sys
with open(os.devnull, "wb") as null:
    p = subprocess.Popen(sys.argv[1:], stdout=null, stderr=subprocess.PIPE)
    err = p.stderr.read()
    _, status, usage = os.wait4(p.pid, 0)
sys.stderr.buffer.write(err)
print(os.waitstatus_to_exitcode(status), usage.ru_maxrss)
"""


def peak_rss(cmd: list[str]) -> int:
    """The peak resident set (bytes) of ``cmd`` run to its end, stdout to /dev/null."""
    res = subprocess.run([sys.executable, "-S", "-c", _WRAPPER, *cmd], capture_output=True,
                         text=True)
    code, maxrss = map(int, res.stdout.split())
    if code not in (0, 1):
        raise RuntimeError(f"{' '.join(cmd)} failed ({code}): {res.stderr[-500:]}")
    return maxrss * 1024 if sys.platform != "darwin" else maxrss


def measure(max_steps: int = 10_000_000) -> list[dict]:
    thesis1 = thesis1_command()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        small = tmp / "small.toml"
        small.write_text(model(10))
        base = {"json": peak_rss(thesis1 + ["run", str(small), "--format", "json"]),
                "out": peak_rss(thesis1 + ["run", str(small), "--out", str(tmp / "o0")])}
        steps = 100_000
        while steps <= max_steps:
            f = tmp / f"big{steps}.toml"
            f.write_text(model(steps))
            raw = (steps + 1) * (1 + N + M) * 8
            for kind, extra in (("json", ["--format", "json"]),
                                ("out", ["--out", str(tmp / f"o{steps}")])):
                peak = peak_rss(thesis1 + ["run", str(f), *extra])
                rows.append({"steps": steps, "kind": kind, "raw": raw, "peak": peak,
                             "base": base[kind], "ratio": (peak - base[kind]) / raw})
            steps *= 10
    return rows


def small_models(count: int) -> str:
    return "".join(f'[[model]]\nname = "m{i}"\nA = [[0, 1], [-2, -3]]\nB = [[0], [1]]\n'
                   f'poles = [-1, -2]\nrun1 = {{ steps = 1 }}\nrun2 = {{ steps = 1 }}\n'
                   for i in range(count))


def measure_models(counts: list[int], old: str | None = None, out_up_to: int = 10_000
                   ) -> list[dict]:
    """Peak RSS and wall time of ``thesis1 run`` on ``count`` small models, for each count."""
    import os
    import time

    commands = {"new": thesis1_command()}
    if old is not None:
        commands["old"] = [sys.executable, "-c", "import sys; sys.path.insert(0, sys.argv.pop(1))"
                           "; from thesis1.cli import main; sys.exit(main())", old]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for count in counts:
            f = tmp / f"m{count}.toml"
            f.write_text(small_models(count))
            for who, cmd in commands.items():
                kinds = [("json", ["--format", "json"])]
                if count <= out_up_to:
                    kinds.append(("out", ["--format", "json", "--out", str(tmp / f"o{count}")]))
                for kind, extra in kinds:
                    if who == "old" and count > 10_000:
                        continue                       # minutes and gigabytes (issue 17)
                    start = time.monotonic()
                    peak = peak_rss(cmd + ["run", str(f), *extra])
                    rows.append({"models": count, "who": who, "kind": kind, "peak": peak,
                                 "seconds": time.monotonic() - start})
                    if kind == "out":
                        import shutil

                        shutil.rmtree(tmp / f"o{count}", ignore_errors=True)
            os.unlink(f)
    return rows


def models_table(rows: list[dict]) -> str:
    out = ["| models | code | command | peak RSS | wall time |", "|---:|---|---|---:|---:|"]
    for r in rows:
        what = "`--format json > /dev/null`" if r["kind"] == "json" else \
            "`--format json --out DIR`"
        out.append(f"| {r['models']:,} | {r['who']} | {what} | {_mb(r['peak'])} | "
                   f"{r['seconds']:.1f} s |")
    return "\n".join(out) + "\n"


def encode_time(repeat: int = 7) -> tuple[float, int]:
    """Median time (s) orjson takes to encode the JSON document of data/models.toml (every
    model and pole set), and its size in bytes — in this process, the runs computed once."""
    from _common import MODELS, median, timed
    from thesis1 import load_models, run_all
    from thesis1.present.json import dumps_bytes, json_document

    doc = json_document(run_all(load_models(MODELS)), str(MODELS))
    return median(timed(lambda: dumps_bytes(doc), repeat)), len(dumps_bytes(doc))


def _mb(b: float) -> str:
    return f"{b / 2**20:,.0f} MB" if b >= 2**20 else f"{b / 2**20:.1f} MB"


def table(rows: list[dict]) -> str:
    out = ["| RUN2 steps | command | raw t, x, u | peak RSS | base | (peak − base) / raw | aim |",
           "|---:|---|---:|---:|---:|---:|---|"]
    for r in rows:
        what = "`--format json > /dev/null`" if r["kind"] == "json" else "`--out DIR` (text)"
        ok = "✓" if r["ratio"] <= AIM else "✗"
        out.append(f"| {r['steps']:,} | {what} | {_mb(r['raw'])} | {_mb(r['peak'])} | "
                   f"{_mb(r['base'])} | **{r['ratio']:.2f}×** | ≤ {AIM:g}× {ok} |")
    out.append("")
    out.append("(double integrator, n = 2, m = 1; base = the same command on 10 steps: the "
               "interpreter, numpy, orjson and thesis1 loaded)")
    return "\n".join(out) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-steps", type=int, default=10_000_000)
    ap.add_argument("--models", default="10,1000,10000,40000")
    ap.add_argument("--old", default=None, help="another checkout to measure beside this one")
    ap.add_argument("--only-models", action="store_true")
    args = ap.parse_args()
    counts = [int(c) for c in args.models.split(",") if c]
    if args.only_models:
        print(machine())
        print()
        print(models_table(measure_models(counts, args.old)))
        return 0
    rows = measure(args.max_steps)
    t, size = encode_time()
    print(machine())
    print()
    print(table(rows))
    print(f"The JSON document of data/models.toml ({size / 1e6:.1f} MB) is encoded in "
          f"{t * 1e3:.1f} ms (median of 7).")
    print()
    print(models_table(measure_models(counts, args.old)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
