"""COE's figure holds in floating point (issue 25 §1): it is never below how far rounding-level
changes of the stored A, B and K move the closed loop's eigenvalues.

The movement is measured here independently of thesis1: A, B and K each perturbed by one unit
roundoff u = 2⁻⁵³ in every entry (seeded random signs), A + B K formed and solved in 40-digit
mpmath, the eigenvalues paired with the exact closed loop's by least total distance (scipy), the
largest move relative to its desired pole.  COE's figure (a first-order bound, or 34-digit
perturbed evaluations past 1e-3: :mod:`thesis1.placement.sensitivity`) must be at least that
movement divided by FACTOR = 2 (random signs attain a fraction of the worst case; the factor
leaves room for the nonlinear cases, where COE measures rather than bounds).
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from thesis1.model import parse_models
from thesis1.stages import run
from tests.thesis_data import MODEL_III_ROTOR_TOML, system_model

U = 2.0 ** -53
FACTOR = 2.0
POLES = 'pole_sets = [["-1+0.5j", "-1-0.5j", -1.25, -1.5], [-2, -3, -4, -5]]\n'


def model_iii(old: str | None = None, new: str | None = None, extra: str = ""):
    rotor = MODEL_III_ROTOR_TOML
    if old is not None:
        assert old in rotor
        rotor = rotor.replace(old, new)
    return parse_models(f'[[model]]\nname = "x"\n{rotor}{POLES}{extra}')[0]


def random12():
    rng = np.random.default_rng(3)
    A = rng.standard_normal((12, 12))
    B = rng.standard_normal((12, 3))
    return system_model(A, B, -np.logspace(-2, 3, 12))


CASES = {
    "III eps 0.999999 set 1": (lambda: model_iii("eccentricity = 0.6",
                                                 "eccentricity = 0.999999"), 1),
    "III eps 0.999999 set 2": (lambda: model_iii("eccentricity = 0.6",
                                                 "eccentricity = 0.999999"), 2),
    "III eps 0.9999 set 1": (lambda: model_iii("eccentricity = 0.6", "eccentricity = 0.9999"), 1),
    "III eps 0.9999 set 2": (lambda: model_iii("eccentricity = 0.6", "eccentricity = 0.9999"), 2),
    "III k_s 1e9 set 1": (lambda: model_iii("spring_stiffness = 5.0e5",
                                            "spring_stiffness = 1e9"), 1),
    "III k_s 1e9 set 2": (lambda: model_iii("spring_stiffness = 5.0e5",
                                            "spring_stiffness = 1e9"), 2),
    "III direct set 1": (lambda: model_iii(extra='method = "direct"\n'), 1),
    "III direct set 2": (lambda: model_iii(extra='method = "direct"\n'), 2),
    "random 12x3": (random12, 1),
}


def mp_eigenvalues(A, B, K, dps: int = 40) -> np.ndarray:
    ctx = mpmath.mp.clone()
    ctx.dps = dps
    M = ctx.matrix(np.asarray(A).tolist()) + ctx.matrix(np.asarray(B).tolist()) * \
        ctx.matrix(np.asarray(K).tolist())
    return np.array([complex(z) for z in ctx.eig(M, left=False, right=False)])


def pair(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rows, cols = linear_sum_assignment(np.abs(a[:, None] - b[None, :]))
    return a[rows], b[cols]


def rounding_movement(A, B, K, desired, samples: int = 3, seed: int = 1) -> float:
    """The largest relative move of the closed loop's eigenvalues over ``samples`` random
    sign patterns of a unit roundoff in every entry of A, B and K (40 digits)."""
    rng = np.random.default_rng(seed)
    exact = mp_eigenvalues(A, B, K)
    d = np.asarray(desired, dtype=complex)
    scale = np.abs(pair(exact, d)[1])                       # each eigenvalue's desired pole
    worst = 0.0
    for _ in range(samples):
        f = [X * (1 + U * rng.choice([-1.0, 1.0], size=X.shape)) for X in (A, B, K)]
        moved = mp_eigenvalues(*f)
        e, m = pair(exact, moved)
        # e is exact in its own (sorted) order: scale by the desired pole paired with it
        s = np.abs(pair(e, d)[1])
        worst = max(worst, float(np.max(np.abs(m - e) / s)))
    assert scale.min() > 0
    return worst


@pytest.fixture(scope="module")
def runs():
    out = {}
    for name, (make, pole_set) in CASES.items():
        out[name] = run(make(), pole_set, until="COE")
    return out


@pytest.mark.parametrize("name", list(CASES))
def test_the_figure_is_at_least_what_rounding_does(name, runs):
    r = runs[name]
    assert r.error is None
    m = r.model
    coe = r["COE"]
    K = r["GAIN"].K
    moved = rounding_movement(m.system.A, m.system.B, K, coe.desired)
    assert moved > 0
    assert coe.max_pole_error >= moved / FACTOR, (coe.max_pole_error, moved)
    assert coe.max_rounding_error >= moved / FACTOR
    assert coe.max_pole_error == max(coe.max_exact_error, coe.max_rounding_error)
    # the exact miss is the 40-digit closed loop's (it was computed in 34 digits here)
    exact = mp_eigenvalues(m.system.A, m.system.B, K)
    d = np.asarray(coe.desired, dtype=complex)
    e, dd = pair(exact, d)
    assert coe.high_precision
    assert coe.max_exact_error == pytest.approx(float(np.max(np.abs(e - dd) / np.abs(dd))),
                                                rel=1e-6)
    if name.startswith(("III eps", "III k_s")):
        assert coe.status in ("failed", "warning")            # never ok (it was, 13–14 digits)
        assert coe.digits < 9
    if name.startswith("III eps 0.999999"):
        assert coe.status == "failed"


def test_the_figures_are_those_of_the_issue(runs):
    """Where rounding dominates, the exact miss is luck (its digits are the kernel's: they
    differ under OPENBLAS_CORETYPE=Prescott), so only what does not depend on them is
    asserted: ε = 0.999999 fails; Model III direct and the 12-state system warn, both figures
    in the warning; on III direct rounding dominates (the gain is numerically fragile); a
    tried method that does better is named with its figure."""
    for name in ("III eps 0.999999 set 1", "III eps 0.999999 set 2"):
        c = runs[name]["COE"]
        assert c.status == "failed" and c.max_rounding_error > 0.1
    for name in ("III direct set 1", "III direct set 2", "random 12x3"):
        c = runs[name]["COE"]
        if name.startswith("III direct"):        # rounding 5–10× the exact miss, any kernel
            assert c.max_rounding_error > c.max_exact_error and c.fragile
        else:                                    # the same order: which wins is the kernel's
            assert c.max_rounding_error > 1e-7
        assert c.status == "warning"
        (w,) = [w for w in c.warnings if w.code == "pole-error"]
        assert (w["error"], w["exact"], w["rounding"]) == (
            c.max_pole_error, c.max_exact_error, c.max_rounding_error)
        assert w["fragile"] == c.fragile and w["digits"] == c.digits
        better = sorted(((t, e) for t, e in c.alternatives if e < c.max_pole_error),
                        key=lambda a: a[1])
        assert better and list(w["better"]) == better


def test_a_well_conditioned_case_stays_at_the_rounding_level():
    """A generic 4-state, 2-input system placed by robust (well-conditioned eigenvectors): the
    rounding figure is within 100× of the measured movement, at the rounding level, and the
    exact figure within 100× of the 40-digit closed loop's miss (robust's K itself misses by
    ~1e-12 here) — no over-report."""
    rng = np.random.default_rng(11)
    A, B = rng.standard_normal((4, 4)), rng.standard_normal((4, 2))
    poles = [-1.0, -2.0, -3.0, -4.0]
    r = run(system_model(A, B, poles, method="robust"), until="COE")
    coe = r["COE"]
    moved = rounding_movement(A, B, r["GAIN"].K, poles, samples=4)
    assert coe.status == "ok" and not coe.fragile
    assert moved / FACTOR <= coe.max_rounding_error <= 100 * moved
    assert coe.max_rounding_error < 1e-14
    e, d = pair(mp_eigenvalues(A, B, r["GAIN"].K), np.asarray(poles, dtype=complex))
    true_miss = float(np.max(np.abs(e - d) / np.abs(d)))
    assert true_miss <= coe.max_exact_error * (1 + 1e-6) <= 100 * max(true_miss, U)


def test_splane_coe_compare_and_the_app_show_the_same_achieved_poles():
    """Model III direct: eig in double reported −1.00226 ± 0.50077j where the exact closed loop
    is −0.999998 + 0.5j (the digits are the kernel's): every reader shows COE's (34-digit)
    values, and none of eig's that differ from them."""
    from thesis1.analysis.compare import compare
    from thesis1.numbers import complex_text, pole_text
    from thesis1.present.plots import pole_groups
    from thesis1.present.results import Kind, sections
    from thesis1.present.text import text_report

    m = model_iii(extra='method = "direct"\n')
    r = run(m, 1)
    coe = r["COE"]
    achieved = coe.achieved
    assert coe.high_precision
    exact = mp_eigenvalues(m.system.A, m.system.B, r["GAIN"].K)
    a, b = pair(np.asarray(achieved), exact)
    assert np.max(np.abs(a - b)) < 1e-12
    shown = sections(coe)
    plane = next(s for s in shown if s.kind == Kind.SPLANE).value
    assert plane.achieved == tuple(complex(z) for z in achieved)
    groups = {g.label: g.points for g in pole_groups(plane)}              # what the app draws
    assert groups["achieved"] == tuple(complex(z) for z in achieved)
    listed = next(s for s in shown if s.heading == "EIGEN SOLUTION").value
    assert np.array_equal(listed, achieved)
    text = text_report([r], plots=False, width=400)           # one line a sentence
    coe_text = text.split("[COE]")[1].split("[RUN2]")[0]
    plane_text = coe_text.split("S-PLANE")[1]
    assert f"achieved: {pole_text(achieved)}" in plane_text
    assert f"-1+0.5j landed at {complex_text(coe.matched[0])}" in coe_text
    eig = np.linalg.eigvals(coe.A_closed)                      # eig's, shown nowhere
    far = [z for z in eig if np.min(np.abs(np.asarray(achieved) - z)) > 1e-6 * abs(z)]
    assert all(pole_text([z]) not in coe_text for z in far)
    cmp = compare(m, 1, methods=("direct",))
    (row,) = [row for row in cmp.rows if row.method == "direct"]
    assert row.achieved == tuple(complex(z) for z in achieved)
    assert row.max_pole_error == coe.max_pole_error


def mp_loop_eigenvalues(A, factors, dps: int = 40) -> np.ndarray:
    """The eigenvalues of A + F₁ F₂ … formed and solved in ``dps`` digits."""
    ctx = mpmath.mp.clone()
    ctx.dps = dps
    P = ctx.matrix(np.asarray(factors[0]).tolist())
    for F in factors[1:]:
        P = P * ctx.matrix(np.asarray(F).tolist())
    M = ctx.matrix(np.asarray(A).tolist()) + P
    return np.array([complex(z) for z in ctx.eig(M, left=False, right=False)])


def loop_movement(A, factors, desired, samples: int = 3, seed: int = 2) -> float:
    rng = np.random.default_rng(seed)
    exact = mp_loop_eigenvalues(A, factors)
    d = np.asarray(desired, dtype=complex)
    e, dd = pair(exact, d)
    worst = 0.0
    for _ in range(samples):
        f = [X * (1 + U * rng.choice([-1.0, 1.0], size=np.shape(X))) for X in [A, *factors]]
        m = mp_loop_eigenvalues(f[0], f[1:])
        ee, mm = pair(e, m)
        scale = np.abs(pair(ee, dd)[1])
        worst = max(worst, float(np.max(np.abs(mm - ee) / scale)))
    return worst


def test_obs_judges_a_minus_l_c_the_same_way(models):
    """OBS (A − L C, Model III with displacement sensors and THESIS1's single companion form:
    ‖L‖ ≈ 4e8): its figure is at least what a unit roundoff of A, L and C does (measured
    here), and the worse of the exact miss and that movement."""
    m = models["III-sensors"].with_values(desired_form="companion")
    r = run(m, until="OBS")
    assert r.error is None
    o = r["OBS"]
    A, C, L = m.system.A, m.system.C, o.L
    moved = loop_movement(A, [-L, C], o.desired)
    assert o.max_pole_error >= moved / FACTOR > 0
    assert o.max_pole_error == max(o.max_exact_error, o.max_rounding_error)
    exact = mp_loop_eigenvalues(A, [-L, C])
    e, d = pair(exact, np.asarray(o.desired, dtype=complex))
    true_miss = float(np.max(np.abs(e - d) / np.abs(d)))
    assert o.max_exact_error >= true_miss * (1 - 1e-6)
    if o.max_pole_error > 1e-9:
        (w,) = [w for w in o.warnings if "observer pole error" in w]
        assert f"misses by {o.max_exact_error:.1e}" in w
        assert f"move its eigenvalues by {o.max_rounding_error:.1e}" in w


def test_output_feedback_judges_a_plus_b_k0_c_by_its_stored_factors():
    """Output feedback (u = K₀ y, §2.2): the gain stored is K₀ (m × p); COE's figure covers a
    unit roundoff of A, B, K₀ and C (measured here on A + B K₀ C)."""
    m = parse_models(f'[[model]]\nname = "x"\n{MODEL_III_ROTOR_TOML}'
                     'C = [[1, 0, 0, 0], [0, 0, 1, 0]]\nmethod = "output"\n'
                     'poles = ["-1+0.5j", "-1-0.5j"]\n')[0]
    r = run(m, 1, until="COE")
    assert r.error is None
    coe, g = r["COE"], r["GAIN"]
    assert g.K0 is not None and g.K0.shape == (2, 2)
    A, B, C = m.system.A, m.system.B, m.system.C
    moved = loop_movement(A, [B, g.K0, C], coe.desired)
    assert coe.max_rounding_error >= moved / FACTOR > 0
    assert coe.max_pole_error == max(coe.max_exact_error, coe.max_rounding_error)
