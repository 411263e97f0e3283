"""Benchmark 6 (sweep): a 100,000-point bearing sweep against a bare numpy script.

Whole-process wall time of

    thesis1 sweep data/models.toml --model III --param clearance --from 6.3e-5 --to 9e-4 \\
        --steps 100000 --format json > out.json

against this file run as ``python benchmarks/bench_sweep.py --reference FILE MODEL FROM TO N``:
the bare numpy script that reads the model's INTER parameters 1–8 from the TOML, builds the
stacked A of eq. 4.2 for the N clearances (eq. 3.2 damping rotated by eq. 3.12) and takes its
eigenvalues with one ``numpy.linalg.eigvals`` on (N, 4, 4) — nothing more: no validation, no
branch tracking, no damping ratios, no output.  thesis1 also validates every value, tracks the
branches, computes ζ and writes the JSON document (about 30 MB).  The aim is ≤ 5× (issue 8.7;
the sweep took ~42 s, ~100×, before it was vectorised).

Before timing, the eigenvalues of thesis1's document are checked against the reference's, row
by row (as sets, every 97th row), so both compute the same thing.

    python benchmarks/bench_sweep.py [--repeat 7] [--steps 100000]
"""

from __future__ import annotations

import sys

AIM_RATIO = 5.0
FROM, TO = 6.3e-5, 9e-4


def reference(path: str, name: str, start: float, stop: float, steps: int):
    """The bare numpy script: the stacked A of eq. 4.2 for ``steps`` clearances, eigvals."""
    import math
    import tomllib

    import numpy as np

    with open(path, "rb") as f:
        m = next(t for t in tomllib.load(f)["model"] if t["name"] == name)
    c = np.linspace(start, stop, steps)
    e = m["eccentricity"]
    phi = m["attitude_angle"] if m.get("angle_unit") == "rad" else math.radians(
        m["attitude_angle"])
    scale = m["viscosity"] * m["land_length"] ** 3 * m["radius"] / (2 * c ** 3)   # eq. 3.2
    crr = scale * math.pi * (1 + 2 * e * e) / (1 - e * e) ** 2.5
    css = scale * math.pi / (1 - e * e) ** 1.5
    crs = scale * 4 * e / (1 - e * e) ** 2
    co, si = math.cos(phi), math.sin(phi)                                        # eq. 3.12
    cxx = crr * co * co + css * si * si - 2 * crs * co * si
    cxy = crs * co * co - crs * si * si + (crr - css) * co * si
    cyy = css * co * co + crr * si * si + 2 * crs * co * si
    k, M = m["spring_stiffness"], m["mass"]
    A = np.zeros((steps, 4, 4))                                                  # eq. 4.2
    A[:, 0, 1] = A[:, 2, 3] = 1.0
    A[:, 1, 0] = A[:, 3, 2] = -k / M
    A[:, 1, 1], A[:, 1, 3], A[:, 3, 1], A[:, 3, 3] = -cxx / M, -cxy / M, -cxy / M, -cyy / M
    return c, np.linalg.eigvals(A)


def _check(doc: dict, path: str, steps: int) -> float:
    """The largest relative difference between thesis1's eigenvalues and the reference's
    (each row compared as a sorted set), every 97th row."""
    import numpy as np

    c, lam = reference(path, "III", FROM, TO, steps)
    sweep = doc["sweep"]
    assert sweep["completed"] == steps and not sweep["interrupted"], "thesis1's sweep incomplete"
    values = np.array(sweep["values"])
    assert np.allclose(values, c, rtol=1e-15, atol=0), "the clearances differ"
    ev = np.array(sweep["eigenvalues"])
    ours = ev[..., 0] + 1j * ev[..., 1]
    worst = 0.0
    for i in range(0, steps, 97):
        a, b = np.sort_complex(ours[i]), np.sort_complex(lam[i])
        worst = max(worst, float(np.max(np.abs(a - b)) / np.max(np.abs(b))))
    return worst


def measure(repeat: int = 7, steps: int = 100_000) -> dict:
    import json
    import tempfile
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from _common import MODELS, median, thesis1_command, wall

    args = [str(MODELS), "III", str(FROM), str(TO), str(steps)]
    commands = {
        "thesis1": thesis1_command() + ["sweep", str(MODELS), "--model", "III", "--param",
                                        "clearance", "--from", str(FROM), "--to", str(TO),
                                        "--steps", str(steps), "--format", "json"],
        "numpy": [sys.executable, str(Path(__file__).resolve()), "--reference", *args],
        "import numpy": [sys.executable, "-c", "import numpy"],
    }
    with tempfile.TemporaryDirectory() as tmp:
        times = wall(commands, repeat, Path(tmp))
        out = Path(tmp) / "thesis1.out"
        size = out.stat().st_size
        difference = _check(json.loads(out.read_text()), str(MODELS), steps)
    med = {k: median(v) for k, v in times.items()}
    return {"median": med, "times": times, "ratio": med["thesis1"] / med["numpy"],
            "repeat": len(times["thesis1"]), "steps": steps, "bytes": size,
            "difference": difference}


def table(result: dict) -> str:
    sys.path.insert(0, __file__.rsplit("/", 1)[0])
    from _common import fmt_s

    m, ratio, n = result["median"], result["ratio"], result["steps"]
    rows = [
        f"| sweep, {n:,} clearances (whole process) | median | ratio | aim |",
        "|---|---:|---:|---|",
        f"| `thesis1 sweep … --steps {n} --format json` ({result['bytes'] / 1e6:.0f} MB) | "
        f"{fmt_s(m['thesis1'])} | **{ratio:.2f}×** | ≤ {AIM_RATIO:g}× "
        f"{'✓' if ratio <= AIM_RATIO else '✗'} |",
        f"| bare numpy: stacked A, `eigvals` on ({n}, 4, 4) | {fmt_s(m['numpy'])} | 1 | |",
        f"| for scale: `import numpy` | {fmt_s(m['import numpy'])} | | |",
    ]
    return ("\n".join(rows) + f"\n\n(medians of {result['repeat']} runs each, interleaved; "
            f"thesis1's eigenvalues agree with the script's to {result['difference']:.1e})\n")


def main() -> None:
    import argparse

    if sys.argv[1:2] == ["--reference"]:
        path, name, start, stop, steps = sys.argv[2:7]
        c, lam = reference(path, name, float(start), float(stop), int(steps))
        print(len(c), lam[-1])
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--steps", type=int, default=100_000)
    args = ap.parse_args()
    sys.path.insert(0, __file__.rsplit("/", 1)[0])
    from _common import MIN_REPEAT, machine

    result = measure(max(MIN_REPEAT, args.repeat), args.steps)
    print(f"machine: {machine()}\n")
    print(table(result))


if __name__ == "__main__":
    main()
