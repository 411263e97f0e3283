"""Benchmark (issue 27, the batch rows): ``thesis1 run`` against its import floor, and the text
listing against the JSON document — whole processes, interleaved, as ratios.

    python benchmarks/bench_batch_floor.py [--repeat 9]

Interleaved rounds (A B C D, A B C D, …: the commands share the machine's noise; the first round
warms the caches and is not counted) of

* floor — ``python -c "import numpy, orjson, tomllib"``: what any batch run must import;
* json  — ``thesis1 run data/models.toml --format json`` (the 12 bundled runs, one document);
* text  — ``thesis1 run data/models.toml`` (the default: the listing with its plotext figures);
* text --no-plots — for scale: the listing without its figures.

It prints the medians and the two ratios of the issue's Proof table — json / floor (aim ≤ 1.6×)
and text / json (aim ≤ 1.5×) — with the spread of the per-round ratios (each round's ratio of
the same round's runs, so a burst of load on the shared machine moves both sides of it), of
wall time and of CPU time (the child's user + system seconds: what the process did, without
its waits for a core on a loaded machine), then where the text run's time goes in one process
(the engine — to RUN2, to FREQ, all of it with MARGINS — the JSON document written as the
CLI writes it, the listing without figures, the figures by kind).

The children run with bytecode caching on (``PYTHONDONTWRITEBYTECODE`` removed from their
environment): an installed thesis1 has its ``.pyc`` files, and a run that compiles every module
of the package measures the compiler, not thesis1.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import MODELS, ROOT, fmt_s, machine, thesis1_command  # noqa: E402

AIM_JSON_FLOOR = 1.6
AIM_TEXT_JSON = 1.5


def commands(baseline: str | None = None) -> dict[str, tuple[list[str], str | None]]:
    """name → (command, PYTHONPATH).  With ``baseline`` (a checkout of an earlier commit,
    e.g. ``git archive COMMIT | tar -x -C DIR``) both versions run as ``python -m
    thesis1.cli`` from their own tree (its folder the working directory, so that it, not the
    editable install, is imported), in the same rounds."""
    def cli(root: str | None) -> list[str]:
        return [sys.executable, "-m", "thesis1.cli"] if root else thesis1_command()

    here = str(ROOT) if baseline else None
    out = {
        "floor": ([sys.executable, "-c", "import numpy, orjson, tomllib"], None),
        "json": (cli(here) + ["run", str(MODELS), "--format", "json"], here),
        "text": (cli(here) + ["run", str(MODELS)], here),
        "text --no-plots": (cli(here) + ["run", str(MODELS), "--no-plots"], here),
    }
    if baseline:
        out["baseline json"] = (cli(baseline) + ["run", str(MODELS), "--format", "json"],
                                baseline)
        out["baseline text"] = (cli(baseline) + ["run", str(MODELS)], baseline)
    return out


def child_env(pythonpath: str | None = None) -> dict[str, str]:
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    return env


def _interleaved(cmds: dict[str, tuple[list[str], str | None]], repeat: int
                 ) -> tuple[dict[str, list[float]], dict[str, list[float]]]:
    """Wall and CPU seconds (user + system, the child's own: ``RUSAGE_CHILDREN`` before and
    after it) of each command, in interleaved rounds (the first warms the caches and is not
    counted); stdout to /dev/null, as ``> out.json`` would.  CPU time is what the process
    itself did: on a shared machine its wall time also holds the waits for a core."""
    import resource
    import subprocess

    wall_s: dict[str, list[float]] = {k: [] for k in cmds}
    cpu_s: dict[str, list[float]] = {k: [] for k in cmds}
    for i in range(max(repeat, 5) + 1):
        for name, (cmd, path) in cmds.items():
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                  cwd=Path(path) if path else ROOT, env=child_env(path),
                                  check=False)
            t = time.perf_counter() - t0
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            if proc.returncode not in (0, 1):
                raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}): "
                                   f"{proc.stderr.decode(errors='replace')[-500:]}")
            if i:
                wall_s[name].append(t)
                cpu_s[name].append(after.ru_utime + after.ru_stime
                                   - before.ru_utime - before.ru_stime)
    return wall_s, cpu_s


def measure(repeat: int = 9, baseline: str | None = None) -> dict:
    """Whole-process wall and CPU times, interleaved; the per-round ratios of each."""
    wall_s, cpu_s = _interleaved(commands(baseline), repeat)

    def ratios(times: dict[str, list[float]]) -> dict[str, list[float]]:
        rounds = range(len(times["floor"]))
        pairs = {"json / floor": ("json", "floor"), "text / json": ("text", "json")}
        if baseline:
            pairs["baseline json / floor"] = ("baseline json", "floor")
            pairs["baseline text / json"] = ("baseline text", "baseline json")
            pairs["text / baseline text"] = ("text", "baseline text")
        return {k: [times[a][i] / times[b][i] for i in rounds] for k, (a, b) in pairs.items()}

    per_round, per_round_cpu = ratios(wall_s), ratios(cpu_s)
    return {"median": {k: statistics.median(v) for k, v in wall_s.items()},
            "median_cpu": {k: statistics.median(v) for k, v in cpu_s.items()},
            "times": wall_s, "cpu": cpu_s, "per_round": per_round,
            "per_round_cpu": per_round_cpu,
            "ratio": {k: statistics.median(v) for k, v in per_round.items()},
            "ratio_cpu": {k: statistics.median(v) for k, v in per_round_cpu.items()},
            "repeat": len(wall_s["floor"])}


def breakdown(width: int = 80) -> dict[str, float]:
    """One process: seconds of the engine, the JSON document, the listing without figures,
    and each kind of figure, for the 12 bundled runs, ``width`` columns (the listing's when
    stdout is a file: 80), after one untimed pass so that imports are not counted.  The
    texts the figures keep (a model's two pole sets share their open-loop figures) are
    forgotten before every pass: each pass draws as one ``thesis1 run`` does; OpenBLAS is held
    to one thread, as ``thesis1 run`` holds it for models of at most 128 states."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        return _breakdown(width)


def _breakdown(width: int) -> dict[str, float]:
    from thesis1 import load_models, run
    from thesis1.present.bode import bode_text
    from thesis1.present.json import JsonStream
    from thesis1.present.plots import response_figure, splane_figure
    try:
        from thesis1.present.plots import forget_built
    except ImportError:                 # an earlier tree (PYTHONPATH): it keeps no texts
        def forget_built() -> None:
            return None
    from thesis1.present.results import Kind, sections
    from thesis1.present.text import run_text

    models = load_models(MODELS)

    def engine(until: str | None = None):
        extra = {"until": until} if until else {}
        return [run(m, k + 1, **extra) for m in models for k in range(len(m.pole_sets))]

    runs = engine()

    def json_stream() -> None:
        with open(os.devnull, "w", encoding="utf-8") as out:     # a UTF-8 text stream, as stdout
            stream = JsonStream(out, str(MODELS))
            for r in runs:
                stream.add(r)
            stream.close()

    planes = [s for r in runs for st in ("EIGEN", "COE") if st in r
              for s in sections(r[st]) if s.kind == Kind.SPLANE]
    parts = {
        "engine (12 runs)": engine,
        "  of it ABMAT … RUN2": lambda: engine("RUN2"),
        "  of it ABMAT … FREQ": lambda: engine("FREQ"),
        "JSON document (written as `run --format json` writes it)": lambda: json_stream(),
        "listing without figures": lambda: [run_text(r, plots=False, width=width)
                                            for r in runs],
        "RUN1/RUN2 figures (24)": lambda: [response_figure(r[s], width=width, height=28)
                                           for r in runs for s in ("RUN1", "RUN2") if s in r],
        "FREQ figures (12)": lambda: [bode_text(r["FREQ"], width=width)
                                      for r in runs if "FREQ" in r],
        f"s-planes ({len(planes)})": lambda: [splane_figure(p.value, width=width, height=20)
                                              for p in planes],
        "listing with figures": lambda: [run_text(r, width=width) for r in runs],
    }
    out = {}
    for name, fn in parts.items():
        forget_built()
        fn()
        best = []
        for _ in range(3):
            forget_built()
            t0 = time.perf_counter()
            fn()
            best.append(time.perf_counter() - t0)
        out[name] = min(best)
        if name == "  of it ABMAT … FREQ":
            out["  of it MARGINS (engine − … FREQ)"] = out["engine (12 runs)"] - out[name]
    return out


def table(result: dict) -> str:
    m, mc = result["median"], result["median_cpu"]
    r, rc = result["ratio"], result["ratio_cpu"]

    def spread(key: str, cpu: bool = False) -> str:
        v = result["per_round_cpu" if cpu else "per_round"][key]
        return f"{min(v):.2f}–{max(v):.2f}"

    def mark(ok: bool) -> str:
        return "✓" if ok else "✗"

    def row(what: str, name: str, key: str | None, aim: float | None, of: str) -> str:
        if key is None:
            return f"| {what} | {fmt_s(m[name])} | 1 | {fmt_s(mc[name])} | 1 | |"
        goal = f"≤ {aim}× {mark(r[key] <= aim)} (CPU {mark(rc[key] <= aim)})" if aim else ""
        return (f"| {what} | {fmt_s(m[name])} | **{r[key]:.2f}×** {of} ({spread(key)}) | "
                f"{fmt_s(mc[name])} | **{rc[key]:.2f}×** ({spread(key, True)}) | {goal} |")

    rows = [
        ("| whole process | wall, median | wall ratio (median of rounds; min–max) | "
         "CPU, median | CPU ratio | aim |"),
        "|---|---:|---:|---:|---:|---|",
        row('`python -c "import numpy, orjson, tomllib"`', "floor", None, None, ""),
        row("`thesis1 run data/models.toml --format json`", "json", "json / floor",
            AIM_JSON_FLOOR, "floor"),
        row("`thesis1 run data/models.toml` (text, figures)", "text", "text / json",
            AIM_TEXT_JSON, "json"),
        (f"| for scale: `thesis1 run data/models.toml --no-plots` | "
         f"{fmt_s(m['text --no-plots'])} | {m['text --no-plots'] / m['json']:.2f}× json | "
         f"{fmt_s(mc['text --no-plots'])} | "
         f"{mc['text --no-plots'] / mc['json']:.2f}× json | |"),
    ]
    if "baseline json" in m:
        rows += [
            row("baseline: `run … --format json`", "baseline json", "baseline json / floor",
                None, "floor"),
            row("baseline: `run …` (text)", "baseline text", "baseline text / json", None,
                "its json"),
            row("this text run against the baseline's", "text", "text / baseline text",
                None, "baseline text"),
        ]
    return "\n".join(rows) + f"\n\n({result['repeat']} interleaved rounds)\n"


def breakdown_table(parts: dict[str, float]) -> str:
    rows = ["| in one process (best of 3) | time |", "|---|---:|"]
    rows += [f"| {k} | {fmt_s(v)} |" for k, v in parts.items()]
    return "\n".join(rows) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--no-breakdown", action="store_true")
    ap.add_argument("--baseline", metavar="DIR", help="a checkout of an earlier commit, run "
                    "in the same rounds (git archive COMMIT | tar -x -C DIR)")
    args = ap.parse_args()
    print(f"machine: {machine()}")
    try:
        print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())}\n")
    except OSError:
        print()
    print(table(measure(args.repeat, args.baseline)))
    if not args.no_breakdown:
        print(breakdown_table(breakdown()))


if __name__ == "__main__":
    main()
