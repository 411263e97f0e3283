"""What a python-control user would write instead of ``thesis1 run``: the eight thesis cases.

For Models I–IV of Table 4.1.1 (read from data/models.toml) and both desired pole sets of
§4.1.1, this script builds A and B (eq. 3.2 rotated by eq. 3.12, then eq. 4.2), computes the
open-loop eigenvalues and free response (RUN1: 31 samples, dt = 0.01 s), places the poles with
``control.place`` and simulates the closed loop with ``control.initial_response`` (RUN2: 5001
samples, dt = 0.1 s), and prints everything as one JSON document — the same work and the same
kind of output as ``thesis1 run data/models.toml --format json --model I … --model IV``.

It does not import thesis1: it is the independent reference of benchmark 1 (batch).

    python benchmarks/reference_control.py [data/models.toml] > out.json
"""

from __future__ import annotations

import json
import math
import sys
import tomllib
from pathlib import Path

import control
import numpy as np

THESIS_MODELS = ("I", "II", "III", "IV")


def rotor_matrices(p: dict) -> tuple[np.ndarray, np.ndarray]:
    """A, B of eq. 4.2 from the INTER parameters 1–8 (π film, eq. 3.2/3.4, rotated by eq. 3.12)."""
    e, phi = p["eccentricity"], p["attitude_angle"]
    if p.get("angle_unit", "deg") == "deg":
        phi = math.radians(phi)
    e2 = e * e
    s = p["viscosity"] * p["land_length"] ** 3 * p["radius"] / (2 * p["clearance"] ** 3)
    crr = s * math.pi * (1 + 2 * e2) / (1 - e2) ** 2.5
    crs = s * 4 * e / (1 - e2) ** 2
    css = s * math.pi / (1 - e2) ** 1.5
    c, sn = math.cos(phi), math.sin(phi)
    cxx = crr * c * c + css * sn * sn - 2 * crs * c * sn
    cxy = crs * c * c - crs * sn * sn + (crr - css) * c * sn
    cyy = css * c * c + crr * sn * sn + 2 * crs * c * sn
    k, M = p["spring_stiffness"], p["mass"]
    A = np.array([[0, 1, 0, 0],
                  [-k / M, -cxx / M, 0, -cxy / M],
                  [0, 0, 0, 1],
                  [0, -cxy / M, -k / M, -cyy / M]], dtype=float)
    B = np.array([[0, 0], [1 / M, 0], [0, 0], [0, 1 / M]], dtype=float)
    return A, B, phi


def pole(v) -> complex:
    return complex(v.replace(" ", "")) if isinstance(v, str) else complex(v)


def cx(values) -> list[list[float]]:
    return [[float(z.real), float(z.imag)] for z in np.asarray(values, dtype=complex)]


def main(path: str) -> int:
    doc = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    runs = []
    for p in doc["model"]:
        if p["name"] not in THESIS_MODELS:
            continue
        A, B, phi = rotor_matrices(p)
        c = p["clearance"]
        open_loop = control.ss(A, B, np.eye(4), np.zeros((4, 2)))
        t1 = np.arange(31) * 0.01
        r1 = control.initial_response(open_loop, T=t1, X0=[c * math.sin(phi), 0,
                                                            c * math.cos(phi), 0])
        for i, poles in enumerate(p["pole_sets"], 1):
            poles = np.array([pole(v) for v in poles])
            K = control.place(A, B, poles)                   # u = -K x
            Acl = A - B @ K
            closed = control.ss(Acl, B, np.eye(4), np.zeros((4, 2)))
            t2 = np.arange(5001) * 0.1
            r2 = control.initial_response(closed, T=t2, X0=[c * math.cos(phi), 0,
                                                            c * math.sin(phi), 0])
            x2 = np.asarray(r2.states).T
            runs.append({
                "model": p["name"], "pole_set": i,
                "A": A.tolist(), "B": B.tolist(),
                "open_loop_eigenvalues": cx(np.linalg.eigvals(A)),
                "run1": {"t": t1.tolist(), "x": np.asarray(r1.states).T.tolist()},
                "K": (-K).tolist(),
                "closed_loop_eigenvalues": cx(np.linalg.eigvals(Acl)),
                "run2": {"t": t2.tolist(), "x": x2.tolist(), "u": (x2 @ -K.T).tolist()},
            })
    sys.stdout.write(json.dumps({"runs": runs}) + "\n")
    return 0


if __name__ == "__main__":
    here = Path(__file__).resolve().parent.parent
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else str(here / "data" / "models.toml")))
