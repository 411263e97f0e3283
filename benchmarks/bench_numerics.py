"""Numerical honesty: how the companion form's pole error grows with n, and what helps.

THESIS1's method (§2.4: P of eq. 2.55, T of eq. 2.63, K = K̂ T of eq. 2.76) is run on seeded
random controllable systems, n = 4 … 20, two inputs, in four variants:

* ``powers`` — the plain construction: the controllability indices from rank tests on the
  powers A^j b_i (``crate_search(..., rank_test="powers")``);
* ``staircase`` — the indices from the orthogonal staircase (A applied to the orthonormal new
  directions; thesis1's default since this measurement);
* ``balanced`` — staircase, on D⁻¹ A D, D⁻¹ B with D from ``scipy.linalg.matrix_balance``
  (K = K_b D⁻¹);
* ``scaled P`` — staircase, with the columns of P scaled to unit length before inverting it
  (P⁻¹ = (P S)⁻¹ S⁻¹ … the rows e_i are unchanged in exact arithmetic);

and ``scipy`` (``place_poles``, Tits–Yang) for reference.  Two families: ``gauss`` (A, B with
N(0, 1) entries) and ``stiff`` (eigenvalues −0.01 … −1000, log-spaced, random eigenvectors).
The figure is the largest relative pole error (median and worst of the systems); "unc." counts
the controllable systems the variant called partially controllable (wrong indices).

    python benchmarks/bench_numerics.py [--systems 10]
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import machine  # noqa: E402
from bench_placement import pole_error, random_poles  # noqa: E402

SIZES = tuple(range(4, 21, 2))
VARIANTS = ("powers", "staircase", "balanced", "scaled P", "scipy")
FAMILIES = ("gauss", "stiff")


def companion_gain(A, B, poles, rank_test: str = "staircase", scale_P: bool = False):
    """K of u = K x by eq. 2.55–2.76; None when the crate search finds n̄ < n."""
    from thesis1 import canonical

    n = A.shape[0]
    indices = canonical.crate_search(A, B, "rows", rank_test=rank_test).indices
    if sum(indices) < n:
        return None
    P = canonical.selected_controllability_matrix(A, B, indices)
    if scale_P:
        s = np.linalg.norm(P, axis=0)
        P_inv = np.linalg.inv(P / s) / s[:, None]
    else:
        P_inv = np.linalg.inv(P)
    used = [p for p in indices if p]
    e = P_inv[[k - 1 for k in canonical.companion_rows(indices)], :]
    chains = []
    for ei, p in zip(e, used):
        row = ei
        for _ in range(p):
            chains.append(row)
            row = row @ A
    T = np.array(chains)
    A_hat = np.linalg.solve(T.T, (T @ A).T).T
    B_hat = T @ B
    rows = [k - 1 for k in canonical.companion_rows(indices)]
    desired = canonical.companion_matrix(poles)
    inputs = [i for i, p in enumerate(indices) if p]
    K_hat = np.zeros((B.shape[1], n))
    K_hat[inputs] = np.linalg.solve(B_hat[rows][:, inputs], desired[rows] - A_hat[rows])
    return K_hat @ T


def variant_gain(variant: str, A, B, poles):
    from scipy.linalg import matrix_balance
    from scipy.signal import place_poles

    if variant == "scipy":
        return -place_poles(A, B, poles).gain_matrix
    if variant == "powers":
        return companion_gain(A, B, poles, rank_test="powers")
    if variant == "staircase":
        return companion_gain(A, B, poles)
    if variant == "scaled P":
        return companion_gain(A, B, poles, scale_P=True)
    A_b, D = matrix_balance(A, permute=False)            # A_b = D⁻¹ A D
    d = np.diag(D)
    K_b = companion_gain(A_b, B / d[:, None], poles)
    return None if K_b is None else K_b / d[None, :]


def system(rng, family: str, n: int, m: int):
    if family == "stiff":
        V = rng.normal(size=(n, n))
        A = V @ np.diag(-np.logspace(-2, 3, n)) @ np.linalg.inv(V)
    else:
        A = rng.normal(size=(n, n))
    return A, rng.normal(size=(n, m)), random_poles(rng, n)


def measure(systems: int = 10, m: int = 2, seed: int = 1988) -> dict:
    rng = np.random.default_rng(seed)
    out: dict = {}
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        for family in FAMILIES:
            for n in SIZES:
                cases = [system(rng, family, n, m) for _ in range(systems)]
                for v in VARIANTS:
                    errors, wrong = [], 0
                    for A, B, poles in cases:
                        try:
                            K = variant_gain(v, A, B, poles)
                        except (np.linalg.LinAlgError, ValueError):
                            K = None
                        wrong += K is None and v != "scipy"
                        errors.append(pole_error(A, B, K, poles))
                    out[family, n, v] = (float(np.median(errors)), float(np.max(errors)), wrong)
    return {"results": out, "systems": systems, "m": m}


def _e(x: float) -> str:
    return "—" if not np.isfinite(x) else (f"{x:.1f}" if 0.1 <= x < 100 else f"{x:.0e}")


def table(result: dict, family: str) -> str:
    res = result["results"]
    out = ["| n | " + " | ".join(VARIANTS) + " |", "|---:|" + "---:|" * len(VARIANTS)]
    for n in SIZES:
        cells = []
        for v in VARIANTS:
            med, worst, wrong = res[family, n, v]
            cell = f"{_e(med)} / {_e(worst)}"
            if wrong:
                cell += f" ({wrong} unc.)"
            cells.append(cell)
        out.append(f"| {n} | " + " | ".join(cells) + " |")
    return (f"{family}, m = {result['m']}, {result['systems']} systems per n — largest "
            f"relative pole error, median / worst:\n\n" + "\n".join(out) + "\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--systems", type=int, default=10)
    args = ap.parse_args()
    result = measure(max(5, args.systems))
    print(f"machine: {machine()}\n")
    for family in FAMILIES:
        print(table(result, family))


if __name__ == "__main__":
    main()
