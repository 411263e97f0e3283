"""Benchmark 1 (batch): ``thesis1 run`` on the eight thesis cases against python-control.

Whole-process wall time of

    thesis1 run data/models.toml --format json --model I --model II --model III --model IV

(Models I–IV of Table 4.1.1 × both pole sets of §4.1.1: ABMAT … RUN2, 5001 RUN2 samples each,
one JSON document) against ``benchmarks/reference_control.py``, the python-control script
doing the same work (A, B; open-loop eigenvalues and RUN1; ``control.place``;
``control.initial_response`` for RUN2; one JSON document).  Also ``thesis1 --help``, and what
the interpreter and the imports alone cost, to show where the time goes.

Then the 96-state robust case (issue 17, item 3): ``thesis1 run`` with ``method = "robust"``
on a 96-state, 4-input system (random A/√n, B, poles spread over −0.5 … −3, seed 96): the
whole process's wall time, the iterations Tits–Yang was given and why (its notes), and COE's
digits — a minute at most, the digits stated.

    python benchmarks/bench_batch.py [--repeat 7] [--robust-only]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import (MIN_REPEAT, MODELS, ROOT, THESIS_CASES, fmt_s, machine, median,  # noqa: E402
                     thesis1_command, wall)

AIM_RATIO = 0.25          # issue 8: ≤ 0.25× a python-control script
AIM_HELP = 0.1


def measure(repeat: int = 7) -> dict:
    thesis1 = thesis1_command()
    models = [a for name in THESIS_CASES for a in ("--model", name)]
    commands = {
        "thesis1": thesis1 + ["run", str(MODELS), "--format", "json", *models],
        "control": [sys.executable, str(ROOT / "benchmarks" / "reference_control.py"),
                    str(MODELS)],
        "help": thesis1 + ["--help"],
        "python": [sys.executable, "-c", "pass"],
        "numpy+scipy.linalg": [sys.executable, "-c", "import numpy, scipy.linalg"],
        "import control": [sys.executable, "-c", "import control"],
    }
    with tempfile.TemporaryDirectory() as tmp:
        times = wall(commands, repeat, Path(tmp))
        doc = json.loads((Path(tmp) / "thesis1.out").read_text())
        ref = json.loads((Path(tmp) / "control.out").read_text())
    assert len(doc["runs"]) == 8 and all(r["ok"] for r in doc["runs"]), "thesis1 runs failed"
    assert len(ref["runs"]) == 8
    med = {k: median(v) for k, v in times.items()}
    return {"median": med, "times": times, "ratio": med["thesis1"] / med["control"],
            "repeat": len(times["thesis1"])}


def table(result: dict) -> str:
    m = result["median"]
    ratio = result["ratio"]
    rows = [
        "| batch, 8 thesis cases (whole process) | median | ratio | aim |",
        "|---|---:|---:|---|",
        f"| `thesis1 run … --format json` (Models I–IV × 2 pole sets) | {fmt_s(m['thesis1'])} | "
        f"**{ratio:.2f}×** | ≤ {AIM_RATIO}× {'✓' if ratio <= AIM_RATIO else '✗'} |",
        f"| python-control script (place + initial_response) | {fmt_s(m['control'])} | 1 | |",
        f"| `thesis1 --help` | {fmt_s(m['help'])} | | < {AIM_HELP} s "
        f"{'✓' if m['help'] < AIM_HELP else '✗'} |",
        f"| for scale: `python -c pass` | {fmt_s(m['python'])} | | |",
        f"| for scale: `import numpy, scipy.linalg` | {fmt_s(m['numpy+scipy.linalg'])} | | |",
        f"| for scale: `import control` | {fmt_s(m['import control'])} | | |",
    ]
    return "\n".join(rows) + f"\n\n(medians of {result['repeat']} runs each, interleaved)\n"


def robust_case(n: int = 96, m: int = 4, seed: int = 96) -> dict:
    """One ``thesis1 run`` of robust on an n-state, m-input random system: wall time, notes,
    COE's verdict."""
    import subprocess
    import time

    import numpy as np

    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n)) / np.sqrt(n)
    B = rng.normal(size=(n, m))
    poles = -np.linspace(0.5, 3.0, n)
    rows = lambda M: "[" + ", ".join("[" + ", ".join(repr(float(v)) for v in r) + "]"
                                     for r in M) + "]"
    toml = (f'[[model]]\nname = "robust{n}"\nA = {rows(A)}\nB = {rows(B)}\n'
            f'poles = [{", ".join(repr(float(p)) for p in poles)}]\nmethod = "robust"\n'
            f'run1 = {{ steps = 10 }}\nrun2 = {{ steps = 10 }}\n')
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "robust.toml"
        f.write_text(toml)
        import resource

        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        res = subprocess.run(thesis1_command() + ["run", str(f), "--format", "json"],
                             capture_output=True, timeout=1800)
        seconds = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    run = json.loads(res.stdout)["runs"][0]
    coe = run["stages"].get("COE", {})
    return {"n": n, "m": m, "seconds": seconds, "cpu": cpu, "exit": res.returncode,
            "warnings": run["warnings"], "gain": {k: v for k, v in run["stages"]["GAIN"].items()
                                                  if k in ("method", "notes")},
            "max_pole_error": coe.get("max_pole_error"), "digits": coe.get("digits"),
            "status": coe.get("status")}


def slug_time(length: int = 600_000) -> tuple[float, float]:
    """Seconds to cut a ``length``-character model name to its file stem: thesis1's slug, and
    the earlier one-character-at-a-time cut on a tenth of the name (it is quadratic)."""
    import re
    import time
    import unicodedata

    from thesis1.present.names import slug

    def earlier(text: str) -> str:
        s = re.sub(r"[^\w.-]+", "-", unicodedata.normalize("NFC", text)).strip("-.")
        while len(s.encode("utf-8")) > 120:
            s = s[:-1]
        return s.rstrip("-.") or "model"

    t0 = time.perf_counter()
    slug("a" * length)
    t1 = time.perf_counter()
    earlier("a" * (length // 10))
    return t1 - t0, time.perf_counter() - t1


def robust_table(r: dict) -> str:
    notes = "; ".join(r["gain"].get("notes", []) or r["warnings"])
    return ("| case | wall time (whole process) | CPU time | exit | COE max relative pole error "
            "| digits | notes |\n|---|---:|---:|---:|---:|---:|---|\n"
            f"| robust, n = {r['n']}, m = {r['m']} | {r['seconds']:.1f} s | {r['cpu']:.1f} s | "
            f"{r['exit']} | "
            f"{r['max_pole_error']:.2e} | {r['digits']} | {notes} |\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--robust-only", action="store_true")
    args = ap.parse_args()
    print(f"machine: {machine()}\n")
    if not args.robust_only:
        print(table(measure(max(MIN_REPEAT, args.repeat))))
    print(robust_table(robust_case()))
    new, old = slug_time()
    print(f"A 600,000-character model name cut to its stem: {new * 1e3:.0f} ms (the earlier "
          f"cut took {old:.2f} s on 60,000 characters, quadratic).")


if __name__ == "__main__":
    main()
