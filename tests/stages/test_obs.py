"""OBS, the estimator of §2.1: L by duality through the companion form of (Aᵀ, Cᵀ), checked against
scipy's place_poles, the separation principle on the 2n loop, partial observability, and RUN2
with the observer against an independent propagation (scipy's expm in the (x, x̂) coordinates)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize
import scipy.signal

from thesis1.model import parse_models
from thesis1.stages import STAGE_NAMES, run, stage_names
from thesis1.present.results import sections, stage_summary, to_json
from thesis1.present.stage_sections import obs_verdict


from tests.thesis_data import MODEL_III_ROTOR_TOML

ROTOR = MODEL_III_ROTOR_TOML + """\
C = [[1, 0, 0, 0], [0, 0, 1, 0]]
poles = ["-1+0.5j", "-1-0.5j", -1.25, -1.5]
"""
CONTROLLER = [-1 + 0.5j, -1 - 0.5j, -1.25, -1.5]


def rotor(extra: str):
    return parse_models(f'[[model]]\nname = "rotor"\n{ROTOR}{extra}\n')[0]


def toml_matrix(M) -> str:
    return "[" + ", ".join("[" + ", ".join(repr(float(v)) for v in row) + "]"
                           for row in np.atleast_2d(M)) + "]"


def toml_poles(poles) -> str:
    out = []
    for p in poles:
        p = complex(p)
        out.append(repr(p.real) if p.imag == 0 else f'"{p.real!r}{p.imag:+.17g}j"')
    return "[" + ", ".join(out) + "]"


def system(A, B, C, poles, observer_poles, extra=""):
    text = (f'[[model]]\nname = "s"\nA = {toml_matrix(A)}\nB = {toml_matrix(B)}\n'
            f'C = {toml_matrix(C)}\npoles = {toml_poles(poles)}\n'
            f'observer_poles = {toml_poles(observer_poles)}\n{extra}\n')
    return parse_models(text)[0]


def worst_relative(actual, desired) -> float:
    """The largest |λ − d| / |d| over the best one-to-one pairing (brute force on sorted
    candidates: each desired pole takes the nearest unused eigenvalue, tried in every order
    would be n!; n ≤ 8 here, so a greedy pairing by increasing distance is checked instead
    against the count)."""
    actual = list(np.asarray(actual, dtype=complex))
    desired = np.asarray(desired, dtype=complex)
    assert len(actual) == len(desired)
    pairs = sorted(((abs(a - d) / abs(d), i, j) for i, d in enumerate(desired)
                    for j, a in enumerate(actual)))
    used_i, used_j, worst = set(), set(), 0.0
    for e, i, j in pairs:
        if i in used_i or j in used_j:
            continue
        used_i.add(i)
        used_j.add(j)
        worst = max(worst, e)
    return worst


def combined(A, B, C, K, L):
    """The loop with u = K x̂: [[A, B K], [L C, A + B K − L C]] (written out here, not the
    engine's)."""
    return np.vstack([np.hstack([A, B @ K]), np.hstack([L @ C, A + B @ K - L @ C])])


# -- the rotor ---------------------------------------------------------------------------------

def test_bundled_model_iii_with_displacement_sensors(models):
    m = models["III-sensors"]
    assert m.C == ((1, 0, 0, 0), (0, 0, 1, 0))
    r = run(m)
    assert r.ok and r.error is None and "OBS" in r
    A, B, C = r.system.A, r.system.B, np.array(m.C, dtype=float)
    K, L = r["GAIN"].K, r["OBS"].L
    assert L.shape == (4, 2)
    observer = [-20 + 141j, -20 - 141j, -25 + 141j, -25 - 141j]
    assert worst_relative(np.linalg.eigvals(A - L @ C), observer) < 1e-9
    # the 2n loop itself (no change of coordinates): the union of the two sets
    M = combined(A, B, C, K, L)
    np.testing.assert_array_equal(M, r["OBS"].combined)
    assert worst_relative(np.linalg.eigvals(M), CONTROLLER + observer) < 1e-9
    assert worst_relative(r["OBS"].combined_eigenvalues, CONTROLLER + observer) < 1e-9
    assert r["OBS"].status == "ok"


def test_rotor_speed_5_in_thesis1s_companion_form():
    """observer = { speed = 5 }: the controller's poles × 5.  In THESIS1's single companion
    form the (x, x̂) matrix has eigenvalue condition numbers ~1e7, so its eigenvalues agree
    with the union only to ~1e-6; in (x, e) — similar to it by S = [[I, 0], [I, −I]] — the
    matrix is block triangular and they keep 1e-9."""
    m = rotor("observer = { speed = 5 }")
    r = run(m)
    o = r["OBS"]
    A, B, C = r.system.A, r.system.B, np.array(m.C, dtype=float)
    K, L = r["GAIN"].K, o.L
    observer = [5 * p for p in CONTROLLER]
    assert worst_relative(np.linalg.eigvals(A - L @ C), observer) < 1e-9
    M = combined(A, B, C, K, L)
    n = 4
    S = np.block([[np.eye(n), np.zeros((n, n))], [np.eye(n), -np.eye(n)]])
    blocks = np.block([[A + B @ K, -B @ K], [np.zeros((n, n)), A - L @ C]])
    assert np.abs(S @ M @ S - blocks).max() <= 1e-15 * np.abs(M).max()
    assert worst_relative(np.linalg.eigvals(blocks), CONTROLLER + observer) < 1e-9
    assert worst_relative(o.combined_eigenvalues, CONTROLLER + observer) < 1e-9
    direct = worst_relative(np.linalg.eigvals(M), CONTROLLER + observer)
    assert 1e-9 < direct < 1e-4                        # the ill-conditioning, as reported
    (warning,) = [w for w in r.warnings if w.code == "combined-ill-conditioned"]
    assert (warning.stage, warning["direct"], warning["residual"]) == (
        "OBS", o.direct_error, o.block_residual)
    assert warning["digits"] == math.floor(-math.log10(o.combined_max_error))
    assert o.direct_error == pytest.approx(direct, rel=0.5)
    assert o.status == "ok" and r.ok


# -- against scipy -----------------------------------------------------------------------------

@pytest.mark.parametrize("seed", range(8))
def test_single_output_L_is_scipys_on_the_dual(seed):
    """p = 1: L is unique.  scipy's place_poles(Aᵀ, Cᵀ, poles) returns F with eig(Aᵀ − Cᵀ F)
    = poles, i.e. eig(A − Fᵀ C): L = Fᵀ."""
    rng = np.random.default_rng(seed)
    n = 3 + seed % 2
    A = rng.standard_normal((n, n))
    B = rng.standard_normal((n, 1))
    C = rng.standard_normal((1, n))
    poles = -np.arange(1.0, n + 1)
    observer = -np.arange(2.0, n + 2) * 1.5
    r = run(system(A, B, C, poles, observer))
    assert r.ok, r.warnings
    F = scipy.signal.place_poles(A.T, C.T, observer).gain_matrix
    np.testing.assert_allclose(r["OBS"].L, F.T, rtol=1e-7, atol=1e-9 * np.abs(F).max())
    assert worst_relative(np.linalg.eigvals(A - r["OBS"].L @ C), observer) < 1e-9


def random_case(seed: int, sizes: tuple[int, int]):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(sizes[0], sizes[1] + 1))
    m = int(rng.integers(1, min(3, n) + 1))
    p = int(rng.integers(1, min(3, n) + 1))
    A = rng.standard_normal((n, n))
    B = rng.standard_normal((n, m))
    C = rng.standard_normal((p, n))
    ctrl = list(-np.linspace(1.0, 2.0, n))
    obs = [complex(-3, 1), complex(-3, -1)] + list(-np.linspace(4.0, 6.0, n - 2))
    return A, B, C, ctrl, obs


@pytest.mark.parametrize("seed", range(20))
def test_random_mimo_systems_place_the_observer_and_separate(seed):
    """n = 3, 4 with one companion block per index: every pole to 1e-9, L and the 2n loop."""
    A, B, C, ctrl, obs = random_case(100 + seed, (3, 4))
    r = run(system(A, B, C, ctrl, obs, 'desired_form = "blocks"'))
    o = r["OBS"]
    L, K = o.L, r["GAIN"].K
    assert L.shape == (len(A), len(C))
    assert worst_relative(np.linalg.eigvals(A - L @ C), obs) < 1e-9
    # scipy's L (another L when p > 1) gives the same observer poles: both are right
    F = scipy.signal.place_poles(A.T, C.T, np.array(obs)).gain_matrix
    assert worst_relative(np.linalg.eigvals(A - F.T @ C), obs) < 1e-6
    M = combined(A, B, C, K, L)
    assert worst_relative(np.linalg.eigvals(M), ctrl + obs) < 1e-9
    assert worst_relative(o.combined_eigenvalues, ctrl + obs) < 1e-9
    assert o.status == "ok" and r.ok


@pytest.mark.parametrize("form", ["companion", "blocks"])
@pytest.mark.parametrize("seed", range(10))
def test_larger_random_systems_say_when_digits_are_lost(seed, form):
    """n = 5 … 7: the companion form may lose digits; then OBS says so with the figure — at
    least the exact A − L C's miss (40-digit mpmath here) and at least half what a unit
    roundoff of A, L and C does (measured here: issue 25 §1) — and never reports a miss as a
    match."""
    A, B, C, ctrl, obs = random_case(200 + seed, (5, 7))
    r = run(system(A, B, C, ctrl, obs, f'desired_form = "{form}"'))
    o = r["OBS"]
    exact, moved = _mp_miss_and_movement(A, -o.L, C, obs)
    assert o.max_pole_error >= exact * (1 - 1e-6)
    assert o.max_pole_error >= moved / 2
    assert o.max_pole_error == max(o.max_exact_error, o.max_rounding_error)
    if o.max_pole_error > 1e-9:
        assert o.status in ("warning", "failed")
        assert any(w.code == "observer-pole-error" and w["error"] == o.max_pole_error
                   and (w["exact"], w["rounding"]) == (o.max_exact_error, o.max_rounding_error)
                   for w in r.warnings)
    if exact > 1e-9:
        assert o.status != "ok"
    direct = worst_relative(np.linalg.eigvals(combined(A, B, C, r["GAIN"].K, o.L)),
                            np.concatenate([np.linalg.eigvals(A + B @ r["GAIN"].K),
                                            np.linalg.eigvals(A - o.L @ C)]))
    if o.direct_error > 1e-9:
        assert any(w.code == "combined-ill-conditioned" and w["direct"] == o.direct_error
                   for w in r.warnings)
    assert direct <= max(1e-9, 10 * o.direct_error)


def _mp_miss_and_movement(A, F, C, desired, samples: int = 2) -> tuple[float, float]:
    """The exact A + F C's largest relative miss of ``desired`` and the largest relative move of
    its eigenvalues under a unit roundoff (2⁻⁵³, random signs) of A, F and C, in 40 digits."""
    import mpmath

    ctx = mpmath.mp.clone()
    ctx.dps = 40

    def eig(A, F, C):
        M = ctx.matrix(A.tolist()) + ctx.matrix(F.tolist()) * ctx.matrix(C.tolist())
        return np.array([complex(z) for z in ctx.eig(M, left=False, right=False)])

    d = np.asarray(desired, dtype=complex)
    e = eig(A, F, C)
    miss = worst_relative(e, d)
    rng = np.random.default_rng(5)
    moved = 0.0
    for _ in range(samples):
        p = [X * (1 + 2.0 ** -53 * rng.choice([-1.0, 1.0], size=X.shape)) for X in (A, F, C)]
        m = eig(*p)
        rows, cols = scipy.optimize.linear_sum_assignment(np.abs(e[:, None] - m[None, :]))
        r2, c2 = scipy.optimize.linear_sum_assignment(np.abs(e[rows][:, None] - d[None, :]))
        scale = np.abs(d[c2])
        moved = max(moved, float(np.max(np.abs(m[cols][r2] - e[rows][r2]) / scale)))
    return miss, moved


# -- partial observability ---------------------------------------------------------------------

def unobservable_system(hidden: float, seed: int = 3):
    """(A, C) = (V diag(-1, -2, hidden) Vᵀ, [1, 1, 0] Vᵀ): the mode ``hidden`` is not seen."""
    rng = np.random.default_rng(seed)
    V, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    A = V @ np.diag([-1.0, -2.0, hidden]) @ V.T
    B = V @ np.array([[1.0], [1.0], [1.0]])
    C = np.array([[1.0, 1.0, 0.0]]) @ V.T
    return A, B, C


def pbh_unobservable(A, C, lam) -> bool:
    """Popov–Belevitch–Hautus: λ is unobservable iff [λI − A; C] loses rank."""
    s = np.linalg.svd(np.vstack([lam * np.eye(len(A)) - A, C]), compute_uv=False)
    return s[-1] < 1e-10 * s[0]


def test_an_unobservable_mode_is_named_and_met():
    A, B, C = unobservable_system(-3.0)
    assert pbh_unobservable(A, C, -3.0) and not pbh_unobservable(A, C, -1.0)
    r = run(system(A, B, C, [-1.5, -2.5, -3.5], [-5, -6, -3]))
    o = r["OBS"]
    assert o.rank == 2 and not o.observable and o.indices == (2,)
    np.testing.assert_allclose(o.unobservable, [-3.0], rtol=1e-12)
    heads = [s.heading for s in sections(o)]
    assert "PARTIALLY OBSERVABLE" in heads and "UNOBSERVABLE EIGENVALUES" in heads
    text = next(s.value for s in sections(o) if s.heading == "PARTIALLY OBSERVABLE")
    assert text.startswith("only 2 of 3 states are observable from y = C x")
    (met,) = [f for f in o.notes if f.code == "met-by-unobservable"]
    np.testing.assert_allclose(met["poles"], [-3.0], rtol=1e-12)
    assert worst_relative(np.linalg.eigvals(A - o.L @ C), [-5, -6, -3]) < 1e-9
    assert o.status == "ok" and r.ok
    digits = int(np.floor(-np.log10(o.max_pole_error))) if o.max_pole_error > 0 else 16
    assert obs_verdict(o) == (f"observer eigenvalues match the desired ones ({min(digits, 16)} "
                         f"digits); the unobservable eigenvalues -3 stay")
    assert to_json(r["OBS"])["unobservable_eigenvalues"] == [[pytest.approx(-3.0), 0.0]]


def test_an_observer_pole_no_L_can_reach_fails_the_run():
    A, B, C = unobservable_system(-3.0)
    r = run(system(A, B, C, [-1.5, -2.5, -3.5], [-5, -6, -7]))
    o = r["OBS"]
    assert o.status == "failed" and not r.ok
    assert o.unreachable == (-5 + 0j,)            # the pole nearest the hidden -3 is lost
    assert worst_relative(np.linalg.eigvals(A - o.L @ C), [-6, -7, -3]) < 1e-9
    assert obs_verdict(o).startswith("observer eigenvalues do NOT match the desired ones: ")
    assert "-5 landed at -3 (error 4.0e-01) — cannot be reached: (A, C) is not observable " \
           "there" in obs_verdict(o)
    (w,) = [w for w in r.warnings if w.code == "partially-observable"]
    assert (w.stage, w["poles"], w["rank"], w["n"]) == ("OBS", (-5 + 0j,), 2, 3)
    np.testing.assert_allclose(w["unobservable"], [-3.0], rtol=1e-12)


def test_an_unstable_unobservable_mode_is_not_detectable():
    A, B, C = unobservable_system(0.5)
    r = run(system(A, B, C, [-1.5, -2.5, -3.5], [-5, -6, 0.5]))
    o = r["OBS"]
    assert o.undetectable == (pytest.approx(0.5),) and o.status == "failed" and not r.ok
    assert obs_verdict(o) == ("the estimation error cannot decay: the unobservable eigenvalue 0.5 "
                         "(Re ≥ 0) cannot be moved by any L ((A, C) is not detectable)")
    (w,) = [w for w in r.warnings if w.code == "unmovable-unstable"]
    assert (w.stage, w.severity, w["kind"]) == ("OBS", "failed", "unobservable")
    np.testing.assert_allclose(w["eigenvalues"], [0.5], rtol=1e-12)


# -- RUN2 with the observer --------------------------------------------------------------------

def test_run2_propagates_x_and_x_hat_from_x_hat_0_exactly(models):
    r = run(models["III-sensors"])
    resp, o = r["RUN2"], r["OBS"]
    n = 4
    assert np.all(resp.x_hat[0] == 0) and np.all(resp.x[0] == resp.x0)
    # an independent propagation: scipy's expm of the (x, x̂) matrix at each time
    z0 = np.concatenate([resp.x0, np.zeros(n)])
    for k in (1, 5, 25, 100, 1000, 5000):
        z = scipy.linalg.expm(o.combined * resp.t[k]) @ z0
        scale = np.abs(resp.x[:k + 1]).max()
        np.testing.assert_allclose(resp.x[k], z[:n], rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(resp.x_hat[k], z[n:], rtol=0, atol=1e-9 * scale)
    # u = K x̂ (the state is not measured)
    np.testing.assert_allclose(resp.u, resp.x_hat @ r["GAIN"].K.T, rtol=1e-12, atol=0)
    # the estimation error decays: from ‖x0‖ to nothing
    e = np.linalg.norm(resp.estimation_error, axis=1)
    assert e[0] == pytest.approx(np.linalg.norm(resp.x0), rel=1e-15)
    assert e[-1] < 1e-12 * e.max()
    est = resp.measures.estimate_settling
    assert 0 < est < 0.5 and np.all(e[resp.t > est + 0.002] <= 0.02 * e.max())


def test_run2_with_observer_and_a_reference_against_lsim():
    """The double integrator with an observer, started away from x̂ = 0 and tracking r = 1:
    scipy's lsim of the same loop written out as a state-space system."""
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    C = np.array([[1.0, 0.0]])
    model = system(A, B, C, [-1, -2], [-4, -5],
                   "run2 = { dt = 0.01, steps = 600, x0 = [0.5, 0], reference = 1.0 }")
    r = run(model)
    resp = r["RUN2"]
    K, L, kr = r["GAIN"].K, r["OBS"].L, r["COE"].k_r
    M = combined(A, B, C, K, L)
    Bz = np.vstack([B @ kr, B @ kr])
    sys = scipy.signal.StateSpace(M, Bz, np.hstack([C, np.zeros((1, 2))]), np.zeros((1, 1)))
    _, y, z = scipy.signal.lsim(sys, np.ones_like(resp.t), resp.t, X0=[0.5, 0, 0, 0])
    np.testing.assert_allclose(resp.y[:, 0], y, atol=1e-8)
    np.testing.assert_allclose(resp.x_hat, z[:, 2:], atol=1e-8)
    assert resp.measures.signals[0].final == pytest.approx(1.0, rel=1e-12)


# -- OBS only when asked for; JSON -------------------------------------------------------------

def test_obs_is_skipped_without_an_observer(models):
    r = run(models["III"])
    assert "OBS" not in r and r.skipped == ("OBS",)
    assert "OBS" not in r.stage_names and "OBS" in STAGE_NAMES
    assert stage_names(models["III"]) == r.stage_names
    assert stage_names(models["III-sensors"]) == STAGE_NAMES
    assert STAGE_NAMES.index("OBS") == STAGE_NAMES.index("GAIN") + 1
    assert stage_summary(r, "OBS") == "OBS: not run (the model asks for no observer)"
    assert r["RUN2"].estimation_error is None and r["RUN2"].x_hat is None


def test_json_holds_L_and_both_eigenvalue_lists(models):
    from thesis1.present.json import run_to_json

    doc = json.loads(json.dumps(run_to_json(run(models["III-sensors"])), default=_plain))
    obs = doc["stages"]["OBS"]
    L = np.array(obs["L"])
    assert L.shape == (4, 2)
    assert len(obs["eigenvalues"]) == 4 and len(obs["combined_eigenvalues"]) == 8
    eig = [complex(*z) for z in obs["eigenvalues"]]
    assert worst_relative(eig, [-20 + 141j, -20 - 141j, -25 + 141j, -25 - 141j]) < 1e-9
    both = [complex(*z) for z in obs["combined_eigenvalues"]]
    assert worst_relative(both, CONTROLLER + [-20 + 141j, -20 - 141j, -25 + 141j,
                                              -25 - 141j]) < 1e-9
    run2 = doc["stages"]["RUN2"]
    assert len(run2["x_hat"]) == len(run2["t"]) and run2["x_hat"][0] == [0, 0, 0, 0]
    assert [s["label"] for s in run2["measures"]["signals"]] == ["x", "x'", "y", "y'"]
    json_doc = json.loads(json.dumps(run_to_json(run(models["III"])), default=_plain))
    assert "OBS" not in json_doc["stages"]


def _plain(o):
    return o.tolist() if isinstance(o, np.ndarray) else float(o)


def test_text_report_shows_obs_between_gain_and_coe(models):
    from thesis1.present.text import run_text

    text = run_text(run(models["III-sensors"]), plots=False)
    i, j, k = text.index(" [GAIN]"), text.index(" [OBS]"), text.index(" [COE]")
    assert i < j < k
    for heading in ("OBSERVABILITY MATRIX (C',A'C',..(C1',C2')", "T-MATRIX OF (A',C')",
                    "OBSERVER GAIN MATRIX L = -(KHAT*T)'", "WHICH ARE SAME AS DESIRED "
                    "OBSERVER POLES ?", "WHICH ARE THOSE OF A+BK AND A-LC ?",
                    "ESTIMATION ERROR X-XHAT (XHAT(0) = 0)", "STEP MEASURES"):
        assert f"***  {heading}  ***" in text
    assert " [OBS]" not in run_text(run(models["III"]), plots=False)
