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
the same round's runs, so a burst of load on the shared machine moves both sides of it), then
where the text run's time goes in one process (the engine, the listing without figures, the
figures by kind).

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

from _common import MODELS, ROOT, fmt_s, machine, thesis1_command, wall  # noqa: E402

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


def measure(repeat: int = 9, baseline: str | None = None) -> dict:
    """Whole-process wall times, interleaved; the per-round ratios."""
    cmds = commands(baseline)
    times = wall({k: cmd for k, (cmd, _) in cmds.items()}, repeat,
                 cwd={k: Path(path) for k, (_, path) in cmds.items() if path},
                 env={k: child_env(path) for k, (_, path) in cmds.items()})
    rounds = range(len(times["floor"]))
    per_round = {
        "json / floor": [times["json"][k] / times["floor"][k] for k in rounds],
        "text / json": [times["text"][k] / times["json"][k] for k in rounds],
    }
    if baseline:
        per_round["baseline json / floor"] = [times["baseline json"][k] / times["floor"][k]
                                              for k in rounds]
        per_round["baseline text / json"] = [times["baseline text"][k] / times["baseline json"][k]
                                             for k in rounds]
    med = {k: statistics.median(v) for k, v in times.items()}
    return {"median": med, "times": times, "per_round": per_round,
            "ratio": {k: statistics.median(v) for k, v in per_round.items()},
            "repeat": len(times["floor"])}


def breakdown(width: int = 80) -> dict[str, float]:
    """One process: seconds of the engine, the JSON document, the listing without figures,
    and each kind of figure, for the 12 bundled runs, ``width`` columns (the listing's when
    stdout is a file: 80), after one untimed pass so that imports are not counted.  The
    texts the figures keep (a model's two pole sets share their open-loop figures) are
    forgotten before every pass: each pass draws as one ``thesis1 run`` does."""
    from thesis1 import load_models, run
    from thesis1.present.bode import bode_text
    from thesis1.present.json import dumps, json_document
    from thesis1.present.plots import forget_built, response_figure, splane_figure
    from thesis1.present.results import Kind, sections
    from thesis1.present.text import run_text

    models = load_models(MODELS)

    def engine():
        return [run(m, k + 1) for m in models for k in range(len(m.pole_sets))]

    runs = engine()
    planes = [s for r in runs for st in ("EIGEN", "COE") if st in r
              for s in sections(r[st]) if s.kind == Kind.SPLANE]
    parts = {
        "engine (12 runs)": engine,
        "JSON document": lambda: dumps(json_document(runs)),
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
    return out


def table(result: dict) -> str:
    m, r = result["median"], result["ratio"]
    spread = {k: (min(v), max(v)) for k, v in result["per_round"].items()}

    def mark(ok: bool) -> str:
        return "✓" if ok else "✗"

    rows = [
        "| whole process | median | ratio (median of rounds; min–max) | aim |",
        "|---|---:|---:|---|",
        f"| `python -c \"import numpy, orjson, tomllib\"` | {fmt_s(m['floor'])} | 1 | |",
        f"| `thesis1 run data/models.toml --format json` | {fmt_s(m['json'])} | "
        f"**{r['json / floor']:.2f}×** floor ({spread['json / floor'][0]:.2f}–"
        f"{spread['json / floor'][1]:.2f}) | ≤ {AIM_JSON_FLOOR}× "
        f"{mark(r['json / floor'] <= AIM_JSON_FLOOR)} |",
        f"| `thesis1 run data/models.toml` (text, figures) | {fmt_s(m['text'])} | "
        f"**{r['text / json']:.2f}×** json ({spread['text / json'][0]:.2f}–"
        f"{spread['text / json'][1]:.2f}) | ≤ {AIM_TEXT_JSON}× "
        f"{mark(r['text / json'] <= AIM_TEXT_JSON)} |",
        f"| for scale: `thesis1 run data/models.toml --no-plots` | "
        f"{fmt_s(m['text --no-plots'])} | {m['text --no-plots'] / m['json']:.2f}× json | |",
    ]
    if "baseline json" in m:
        rows += [
            f"| baseline: `run … --format json` | {fmt_s(m['baseline json'])} | "
            f"{r['baseline json / floor']:.2f}× floor | |",
            f"| baseline: `run …` (text) | {fmt_s(m['baseline text'])} | "
            f"{r['baseline text / json']:.2f}× its json | |",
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
